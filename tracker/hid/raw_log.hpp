// Raw DK1 input reports on disk (riftlab record --raw; replayed by --source raw:FILE). Text, one report a line:
//   # riftlab-dk1-raw 1
//   host_t_s,session,hex bytes      e.g. 0.012100,0,010100ab12...
// host_t_s: arrival time on the recording host's clock, s since the device opened; session: connection number
// (bumped by each reconnect, so a replay restarts the timestamp unwrapping there).
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "tracker/dk1/dk1_stream.hpp"
#include "tracker/hid/dk1_device.hpp"

namespace riftlab::tracker::hid {

class RawReportWriter {
public:
    static Expected<std::unique_ptr<RawReportWriter>> open(const std::string& path);
    // The same into an open descriptor (app/common/atomic_file.hpp's StreamOutput; the writer works on a dup() of it).
    static Expected<std::unique_ptr<RawReportWriter>> open(int fd, const std::string& name);
    ~RawReportWriter();
    Expected<void> write(const RawReport& r);
    Expected<void> close();  // flushes; errors on a full disk

private:
    static Expected<std::unique_ptr<RawReportWriter>> start(std::FILE* f, const std::string& path);
    RawReportWriter(std::FILE* f, std::string path) : f_(f), path_(std::move(path)) {}
    std::FILE* f_;
    std::string path_;
};

// Reads a raw report file. Errors name the file and line. A truncated last line (killed recorder) is dropped.
// A file with no reports is an error. Times must be within 0 to kMaxRawHostTimeS, sessions 0 to kMaxRawSession.
Expected<std::vector<RawReport>> readRawReports(const std::string& path);
// The same over a file's content in memory (`path` only names it in messages): what readRawReports and the fuzz
// target call.
Expected<std::vector<RawReport>> parseRawReports(std::string_view content, const std::string& path);

// One report as a line of the file, without the newline: "%.9f,%d,<hex>" (what RawReportWriter writes).
std::string formatRawReport(const RawReport& r);

// The sensor samples of a recording, decoded as a replay delivers them: one Dk1StreamDecoder over the reports in
// file order, with a new decoder session wherever the session number changes. A report byte for byte the same as
// the one before it in its session is skipped and counted (a DK1 report carries its own timestamp and sample
// count, so it is the same report captured twice), not left to the decoder to read as overlapping samples.
struct DecodedRawReports {
    std::vector<dk1::Dk1Sample> samples;
    dk1::StreamCounters counters;
    std::int64_t duplicate_reports = 0;
};
DecodedRawReports decodeRawReports(const std::vector<RawReport>& reports, const dk1::StreamParams& params = {});

inline constexpr double kMaxRawHostTimeS = 1e9;  // s since the device opened (31 years)
inline constexpr long kMaxRawSession = 1000000;  // reconnects in one recording

}  // namespace riftlab::tracker::hid
