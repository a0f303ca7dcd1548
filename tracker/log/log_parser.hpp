// The pure core of the IMU log reader: text in, columns out (no IO, no inflating, no threads). Text may arrive in
// blocks of any size, lines cut across blocks included, so a caller can inflate or read a block and parse it while it
// is still in cache. One fast path serves both formats (riftlab CSV and BROAD): a data line's numbers are read with
// std::from_chars straight from the block; any line it does not accept as it stands (comments, empty lines, spaces
// the fast path does not expect, errors) goes through the full line reader, which gives the exact result or message.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <memory_resource>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "tracker/log/imu_log.hpp"

namespace riftlab::tracker::log {

namespace detail {
std::string baseName(const std::string& path);  // without folders and the extensions .gz, .csv, .txt
}  // namespace detail

class ImuLogParser {
public:
    // What the parser fills: columns (finish()) or LogRecords (finishRecords(), readImuLog's form, built directly).
    enum class Output { kColumns, kRecords };

    // name: used in messages (FILE:LINE: ...) and, without folders and extensions, as ImuLogColumns::name.
    explicit ImuLogParser(std::string name, Output output = Output::kColumns);

    // Expected size of the whole text, bytes (0: unknown); lets the columns be reserved once.
    void expectTextBytes(std::size_t bytes) { expected_bytes_ = bytes; }

    // Called with the records' array reserved from expectTextBytes, before it is filled (the IO layer's memory
    // advice; Output::kRecords).
    void adviseReservedMemory(void (*advice)(void* p, std::size_t bytes)) { advice_ = advice; }

    // Output::kColumns: the columns reserved from expectTextBytes are placed in one block of the bytes they need,
    // from `block` (the IO layer's hugePageBlock); without it, on the heap.
    void useMemoryBlocks(std::shared_ptr<std::pmr::memory_resource> (*block)(std::size_t bytes)) { block_ = block; }

    // Parses every complete line of `text`; the cut line at its end is completed by the next call. After an error
    // the parser is spent: the error is what the whole read reports.
    Expected<void> feed(std::string_view text);

    // End of the text: reads an unterminated last line, then returns the log (finish: Output::kColumns,
    // finishRecords: Output::kRecords).
    Expected<ImuLogColumns> finish();
    Expected<ImuLog> finishRecords();

    long lineCount() const { return line_no_; }

    // Reading a text in two parts at once (the IO layer runs them on two threads; the parser itself has none).
    // After a feed that ended at a line end with the header read (readyForTail()), tail() is a parser for the text
    // that follows, with this parser's header. Its feedTail(text) (text ending in '\n', fed in order) takes only the
    // data lines the fast path takes as they stand and blank lines; false at the first other line. Then
    // feedAfter(tail, tail_clean, tail_text), once this parser has read everything before tail_text, gives what
    // feed(tail_text) gives: it appends the tail's samples when the tail read all of tail_text (tail_clean) and its
    // first time does not go back from this parser's last one, and otherwise reads tail_text itself (so any error,
    // comment or header-like line of the tail is read, and reported, as by one parser reading the whole text).
    bool readyForTail() const { return have_header_ && carry_.empty() && !failed_; }
    ImuLogParser tail() const;
    bool feedTail(std::string_view text);
    Expected<void> feedAfter(ImuLogParser&& tail, bool tail_clean, std::string_view tail_text);

    // Rows in place (Output::kColumns): placeRows(), before tail(), sizes the reserved columns to their capacity and
    // from then on writes row i at index i instead of appending (false, nothing changed: no reserved columns). The
    // tail() of a placed parser writes into this parser's columns, from the row given to its startRow() (before its
    // first feedTail: this parser's rows so far plus an upper bound of the data lines before the tail text,
    // maxDataLines), so feedAfter joins without copying; a tail that would pass the capacity is not clean. finish()
    // trims the columns to the rows written.
    bool placeRows();
    void startRow(std::size_t row) { row_ = first_row_ = row; }
    std::size_t rows() const {
        return output_ == Output::kRecords ? records_.size() : placed_ ? row_ : log_.t_s.size();
    }
    static std::size_t maxDataLines(std::string_view text);  // lines not empty and not starting with '#'

private:
    enum class Step { kNext, kStop };
    Expected<Step> slowLine(std::string_view raw, bool terminated);
    Expected<void> completeLines(const char* begin, const char* end);  // [begin, end) ends with '\n'
    void bulkLines(const char*& p, const char* end);
    bool fastLine(const char* p, const char* end, const char*& next);
    Expected<void> header(const std::vector<std::string_view>& fields);
    bool rowAcceptable(const double* v) const;
    bool plainRowAcceptable(const double* v) const;
    void emit(const double* v);
    void emitRecord(const double* v);
    Expected<void> end();
    void reserve(std::size_t line_bytes);
    template <class Put>
    void emitWith(const double* v, ImuLogColumns& l, Put put);
    void unplace();
    template <class F, class... More>
    void forEachColumn(ImuLogColumns& l, F&& f, More&... more);

    std::string name_;
    Output output_;
    ImuLogColumns log_;               // metadata always; the samples with Output::kColumns
    std::vector<LogRecord> records_;  // the samples with Output::kRecords
    std::string carry_;               // the start of a line cut at the end of the previous block
    std::size_t expected_bytes_ = 0;
    void (*advice_)(void*, std::size_t) = nullptr;
    std::shared_ptr<std::pmr::memory_resource> (*block_)(std::size_t) = nullptr;
    bool reserved_ = false;
    long line_no_ = 0;
    bool unit_set_ = false;
    bool frame_set_ = false;
    bool have_header_ = false;
    bool broad_ = false;
    bool riftlab_writer_ = false;
    bool failed_ = false;
    bool bulk_ = false;     // every field a known column (set by the header); off after kBulkMissLimit misses
    long bulk_misses_ = 0;  // lines the bulk path met and left to fastLine
    static constexpr long kBulkMissLimit = 64;
    double prev_t_;
    std::array<int, 21> col_field_{};  // field index of each known column, -1 when absent
    std::vector<int> field_col_;       // column id of each field, -1 for ignored columns
    std::vector<std::string> header_names_;
    std::vector<std::string_view> fields_;
    std::array<double, 21> v_{};
    bool placed_ = false;           // rows written at row_ into *out_ (placeRows)
    bool overflow_ = false;         // a placed tail met the capacity
    ImuLogColumns* out_ = nullptr;  // the placed columns: log_, or the parser's that made this tail
    std::size_t row_ = 0;           // next row written (placed)
    std::size_t first_row_ = 0;     // a tail's first row
    std::size_t cap_rows_ = 0;      // the placed columns' size
    double first_t_ = 0.0;          // a placed tail's first time
};

}  // namespace riftlab::tracker::log
