#include "tracker/log/log_reader.hpp"

#include <libdeflate.h>
#include <sys/mman.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <memory_resource>
#include <mutex>
#include <new>
#include <stop_token>
#include <system_error>
#include <thread>
#include <tuple>
#include <type_traits>
#include <utility>

#include "tracker/log/log_parser.hpp"

namespace riftlab::tracker::log {

namespace {

constexpr std::size_t kMaxInflatedBytes = std::size_t{1} << 31;   // 2 GiB: refuse gzip bombs
constexpr std::size_t kInflateBlockBytes = std::size_t{1} << 18;  // 256 KiB: parsed while still in the cache
constexpr std::size_t kReadBlockBytes = std::size_t{1} << 20;  // smaller plain files: read and parsed 1 MiB at a time

bool isGzip(std::string_view bytes) {
    return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
           static_cast<unsigned char>(bytes[1]) == 0x8b;
}

// The gzip size field (the last member's size mod 2^32): only a hint for reserving.
std::size_t gzipSizeHint(std::string_view in) {
    if (in.size() < 18) return 0;
    const auto* b = reinterpret_cast<const unsigned char*>(in.data() + in.size() - 4);
    const std::size_t isize =
        std::size_t{b[0]} | std::size_t{b[1]} << 8 | std::size_t{b[2]} << 16 | std::size_t{b[3]} << 24;
    // The trailer is the file's own claim: a damaged or hostile 300-byte file may claim a gigabyte, and buffers are
    // sized from this. Deflate cannot expand more than 1032:1, so a larger claim is a lie; it gives no hint then
    // (the buffers grow as the text comes).
    return isize <= in.size() * 1032 ? isize : 0;
}

// Feeds the parser and keeps its first error; after one, the rest of the text is only consumed (a gzip or read
// error later in the file is reported first, as when the whole file was inflated before parsing).
struct ParseSink {
    ImuLogParser& parser;
    std::optional<Error> error;
    void operator()(std::string_view block) {
        if (error) return;
        if (auto r = parser.feed(block); !r) error = r.error();
    }
};

}  // namespace

Expected<void> inflateGzipBlocks(std::string_view in, const std::string& name,
                                 const std::function<void(std::string_view)>& sink) {
    z_stream zs{};
    if (inflateInit2(&zs, 15 + 32) != Z_OK) return makeError(ErrorCode::kInternal, name + ": zlib init failed");
    std::string block(kInflateBlockBytes, '\0');
    std::size_t in_pos = 0;
    std::size_t total = 0;
    bool first = true;
    for (;;) {
        if (!first && total >= kMaxInflatedBytes) {
            inflateEnd(&zs);
            return makeError(ErrorCode::kParse, name + ": gzip content larger than 2 GiB; refusing to read it");
        }
        first = false;
        const std::size_t in_chunk = std::min<std::size_t>(in.size() - in_pos, 1u << 30);
        const std::size_t out_chunk = std::min(block.size(), kMaxInflatedBytes - total);
        zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + in_pos));
        zs.avail_in = static_cast<uInt>(in_chunk);
        zs.next_out = reinterpret_cast<Bytef*>(block.data());
        zs.avail_out = static_cast<uInt>(out_chunk);
        const int ret = inflate(&zs, Z_NO_FLUSH);
        in_pos += in_chunk - zs.avail_in;
        const std::size_t produced = out_chunk - zs.avail_out;
        total += produced;
        if (produced > 0) sink(std::string_view(block.data(), produced));
        if (ret == Z_STREAM_END) {
            // Concatenated gzip members are legal: continue when another member follows.
            if (isGzip(in.substr(in_pos))) {
                inflateReset(&zs);
                continue;
            }
            break;
        }
        if (ret == Z_NEED_DICT || ret == Z_DATA_ERROR || ret == Z_MEM_ERROR || ret == Z_STREAM_ERROR) {
            const std::string msg = zs.msg ? zs.msg : "corrupt data";
            inflateEnd(&zs);
            return makeError(ErrorCode::kParse, name + ": corrupt gzip data (" + msg + ")");
        }
        if (in_pos >= in.size() && zs.avail_out != 0) {
            inflateEnd(&zs);
            return makeError(ErrorCode::kParse, name + ": truncated gzip file (the compressed stream ends early; " +
                                                    std::to_string(total) + " bytes decompressed)");
        }
    }
    inflateEnd(&zs);
    return {};
}

namespace {

constexpr std::size_t kHugePage = std::size_t{1} << 21;

// Advice for the 2 MiB-aligned part of a buffer (the records' array, on the heap).
void adviseHugePages(void* p, std::size_t bytes) {
    const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHugePage - 1);
    if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// Mappings of 2 MiB pages, 2 MiB-aligned. Up to kCachedMappings freed ones are kept (their pages resident) for the
// next blocks: a reader taking a file after another then fills pages already there, without page faults, as the C
// library's heap does for buffers it keeps.
class MappingCache {
public:
    static constexpr std::size_t kCachedMappings = 2;
    static constexpr std::size_t kCachedBytes = std::size_t{14} << 20;

    std::pair<char*, std::size_t> take(std::size_t size) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            // The smallest cached mapping that holds `size` and is at most twice it.
            std::size_t best = free_.size();
            for (std::size_t i = 0; i < free_.size(); ++i) {
                const std::size_t s = free_[i].second;
                if (s >= size && s <= 2 * size && (best == free_.size() || s < free_[best].second)) best = i;
            }
            if (best < free_.size()) {
                const auto m = free_[best];
                free_.erase(free_.begin() + static_cast<std::ptrdiff_t>(best));
                cached_bytes_ -= m.second;
                return m;
            }
        }
        // Mapped 2 MiB larger, then cut to a 2 MiB-aligned start: every page of the block can be a 2 MiB page.
        void* p = mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) return {nullptr, 0};
        const auto raw = reinterpret_cast<std::uintptr_t>(p);
        const auto start = (raw + kHugePage - 1) & ~(kHugePage - 1);
        if (start > raw) munmap(p, start - raw);
        if (raw + kHugePage > start) munmap(reinterpret_cast<void*>(start + size), raw + kHugePage - start);
        char* base = reinterpret_cast<char*>(start);
        (void)madvise(base, size, MADV_HUGEPAGE);
        return {base, size};
    }

    void give(char* base, std::size_t size) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (size <= kCachedBytes) {
                while (!free_.empty() && (free_.size() >= kCachedMappings || cached_bytes_ + size > kCachedBytes)) {
                    munmap(free_.front().first, free_.front().second);  // the oldest goes back to the system
                    cached_bytes_ -= free_.front().second;
                    free_.erase(free_.begin());
                }
                free_.emplace_back(base, size);
                cached_bytes_ += size;
                return;
            }
        }
        munmap(base, size);
    }

private:
    std::mutex mutex_;
    std::vector<std::pair<char*, std::size_t>> free_;
    std::size_t cached_bytes_ = 0;
};

MappingCache& mappingCache() {
    static MappingCache* cache = new MappingCache;  // never destroyed: blocks may outlive static destruction order
    return *cache;
}

class HugePageBlock final : public std::pmr::memory_resource {
public:
    explicit HugePageBlock(std::size_t bytes) {
        const std::size_t size = (bytes + kHugePage - 1) & ~(kHugePage - 1);
        if (size == 0) return;
        std::tie(base_, size_) = mappingCache().take(size);
    }
    ~HugePageBlock() override {
        if (base_) mappingCache().give(base_, size_);
    }
    HugePageBlock(const HugePageBlock&) = delete;
    HugePageBlock& operator=(const HugePageBlock&) = delete;

private:
    void* do_allocate(std::size_t bytes, std::size_t align) override {
        const std::size_t at = (used_ + align - 1) & ~(align - 1);
        if (base_ && at <= size_ && bytes <= size_ - at) {
            used_ = at + bytes;
            return base_ + at;
        }
        return std::pmr::new_delete_resource()->allocate(bytes, align);
    }
    void do_deallocate(void* p, std::size_t bytes, std::size_t align) override {
        if (base_ && p >= base_ && p < base_ + size_) return;  // given back with the block
        std::pmr::new_delete_resource()->deallocate(p, bytes, align);
    }
    bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }

    char* base_ = nullptr;
    std::size_t size_ = 0;
    std::size_t used_ = 0;
};

}  // namespace

std::shared_ptr<std::pmr::memory_resource> hugePageBlock(std::size_t bytes) {
    return std::make_shared<HugePageBlock>(bytes);
}

namespace {

// The size of the gzip content, streamed through a 256 KiB block and never stored: kParse over 2 GiB (the reader's
// limit) or on corrupt data, before anything is allocated for the text.
Expected<std::size_t> inflatedGzipSize(std::string_view in, const std::string& name) {
    std::size_t total = 0;
    if (auto r = inflateGzipBlocks(in, name, [&](std::string_view b) { total += b.size(); }); !r) return r.error();
    return total;
}

// libdeflate inflates whole members (about 2.5 times zlib's speed on the BROAD files). It is used only where it
// gives what zlib gives: members without a header CRC (zlib checks it, libdeflate skips it), content within 2 GiB.
// Anything else (corrupt, truncated, oversized, FHCRC) returns false and is read again through zlib, whose errors the
// reader reports word for word.
bool inflateLibdeflate(std::string_view in, InflatedText& out) {
    struct Free {
        void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
    };
    std::unique_ptr<libdeflate_decompressor, Free> d(libdeflate_alloc_decompressor());
    if (!d) return false;
    std::size_t cap = std::max<std::size_t>(gzipSizeHint(in), 1 << 16);
    if (cap > kMaxInflatedBytes) return false;
    auto fresh = [&out](std::size_t bytes) {
        out.memory = hugePageBlock(bytes);
        out.data = static_cast<char*>(out.memory->allocate(bytes, 64));
    };
    fresh(cap);
    out.size = 0;
    std::size_t pos = 0;
    for (;;) {
        const std::string_view member = in.substr(pos);
        if (member.size() < 10 || (static_cast<unsigned char>(member[3]) & 0x02) != 0) return false;  // FHCRC
        std::size_t in_used = 0, out_used = 0;
        const auto r = libdeflate_gzip_decompress_ex(d.get(), member.data(), member.size(), out.data + out.size,
                                                     cap - out.size, &in_used, &out_used);
        // The buffer is never grown (a gzip bomb would grow it to 2 GiB and then copy it): text larger
        // than the trailer's claim (a lie, or a file of several members) goes through zlib, whose size is counted
        // before anything is allocated for it.
        if (r == LIBDEFLATE_INSUFFICIENT_SPACE) return false;
        if (r != LIBDEFLATE_SUCCESS) return false;
        out.size += out_used;
        pos += in_used;
        // Concatenated gzip members are legal: continue when another member follows (trailing bytes are ignored).
        if (!isGzip(in.substr(pos))) return true;
    }
}

template <class Result>
Expected<Result> finishAs(ImuLogParser& parser) {
    if constexpr (std::is_same_v<Result, ImuLog>)
        return parser.finishRecords();
    else
        return parser.finish();
}

// The index just past the first '\n' at or after `pos` (npos: none).
std::size_t lineEndFrom(std::string_view text, std::size_t pos) {
    const std::size_t nl = text.find('\n', pos);
    return nl == std::string_view::npos ? nl : nl + 1;
}

// Feeds a whole text in memory to `parser`. From split_min_bytes on, in two parts at once: the lines up to about an
// eighth of the text (at most 64 KiB: the header and comments on top) first, then the rest split at the line end
// nearest after its middle (a line ends at every '\n': the formats have no quoting), the first part read by `parser`
// on this thread while the second is read by parser.tail() on another. feedAfter joins them, or, where the second
// part holds anything but plain data lines (an error, a comment) or its time goes back at the split, reads it again
// on this thread after the first: the results and the first error are those of one feed(text).
Expected<void> feedWhole(ImuLogParser& parser, std::string_view text, std::size_t split_min_bytes) {
    if (text.size() < split_min_bytes) return parser.feed(text);
    const std::size_t head = lineEndFrom(text, std::min<std::size_t>(text.size() / 8, std::size_t{1} << 16));
    if (head == std::string_view::npos) return parser.feed(text);
    if (auto r = parser.feed(text.substr(0, head)); !r) return r;
    const std::size_t split = lineEndFrom(text, head + (text.size() - head) / 2);
    if (!parser.readyForTail() || split == std::string_view::npos) return parser.feed(text.substr(head));
    const std::size_t tail_end = text.rfind('\n') + 1;  // the unterminated last line goes to `parser` at the end
    const std::string_view tail_text = text.substr(split, tail_end - split);
    // Columns: the rows written in place, the tail's from the first row after the first part's (no join copy).
    const bool placed = parser.placeRows();
    const std::size_t rows_at_head = parser.rows();
    const std::string_view first_text = text.substr(head, split - head);
    ImuLogParser tail = parser.tail();
    if (!placed) tail.expectTextBytes(tail_text.size());
    bool tail_clean = false;
    {
        std::jthread worker;
        try {
            worker =
                std::jthread([&tail, &tail_clean, tail_text, placed, rows_at_head, first_text](std::stop_token stop) {
                    try {
                        if (placed) tail.startRow(rows_at_head + ImuLogParser::maxDataLines(first_text));
                        // In blocks, so that an error in the first part stops the second soon.
                        constexpr std::size_t kBlock = std::size_t{1} << 18;
                        bool clean = true;
                        for (std::size_t at = 0; clean && at < tail_text.size();) {
                            if (stop.stop_requested()) return;
                            const std::size_t to = std::min(lineEndFrom(tail_text, at + kBlock), tail_text.size());
                            clean = tail.feedTail(tail_text.substr(at, to - at));
                            at = to;
                        }
                        tail_clean = clean;
                    } catch (...) {
                        tail_clean = false;  // read again on the calling thread, which then meets the same failure
                    }
                });
        } catch (const std::system_error&) {
            return parser.feed(text.substr(head));  // no thread to be had: one part
        }
        if (auto r = parser.feed(first_text); !r) {
            worker.request_stop();
            return r;  // the first error in file order (the jthread stops and joins here)
        }
        worker.join();  // not the destructor's join, which would ask the tail to stop first
    }
    if (auto r = parser.feedAfter(std::move(tail), tail_clean, tail_text); !r) return r;
    return parser.feed(text.substr(tail_end));
}

template <class Result>
Expected<Result> readFromMemory(std::string_view bytes, const std::string& name,
                                std::size_t split_min_bytes = kSplitParseMinBytes) {
    constexpr auto kOutput =
        std::is_same_v<Result, ImuLog> ? ImuLogParser::Output::kRecords : ImuLogParser::Output::kColumns;
    ImuLogParser parser(name, kOutput);
    parser.adviseReservedMemory(adviseHugePages);
    parser.useMemoryBlocks(hugePageBlock);
    if (!isGzip(bytes)) {
        parser.expectTextBytes(bytes.size());
        if (auto r = feedWhole(parser, bytes, split_min_bytes); !r) return r.error();
        return finishAs<Result>(parser);
    }
    {
        InflatedText text;
        if (inflateLibdeflate(bytes, text)) {
            parser.expectTextBytes(text.size);
            if (auto r = feedWhole(parser, text.view(), split_min_bytes); !r) return r.error();
            text = {};  // the text's pages back before the log is handed on
            return finishAs<Result>(parser);
        }
    }
    // The inflated size, streamed and counted (within 2 GiB) before the parser reserves anything for it.
    Expected<std::size_t> inflated = inflatedGzipSize(bytes, name);
    if (!inflated) return inflated.error();
    parser.expectTextBytes(*inflated);
    ParseSink sink{parser, std::nullopt};
    if (auto r = inflateGzipBlocks(bytes, name, std::ref(sink)); !r) return r.error();
    if (sink.error) return *sink.error;
    return finishAs<Result>(parser);
}

template <class Result>
Expected<Result> readFromFile(const std::string& path, std::size_t split_min_bytes) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCode::kNotFound, path + ": cannot open the file (does it exist and is it readable?)");
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) return makeError(ErrorCode::kIo, path + ": cannot read the file size");
    if (static_cast<std::size_t>(size) >= kMaxInflatedBytes) {
        return makeError(ErrorCode::kParse, path + ": file larger than 2 GiB; refusing to read it");
    }
    in.seekg(0, std::ios::beg);
    const auto total = static_cast<std::size_t>(size);
    // The first two bytes tell gzip (read whole, then inflated) from plain text (read and parsed a block at a time
    // below the split threshold and 1 MiB).
    char head[2] = {0, 0};
    const std::size_t have = std::min<std::size_t>(total, 2);
    if (have > 0 && !in.read(head, static_cast<std::streamsize>(have))) {
        return makeError(ErrorCode::kIo, path + ": read failed");
    }
    // gzip files, and plain files large enough to be parsed in two parts, are read whole.
    if (isGzip(std::string_view(head, have)) || total >= std::max(split_min_bytes, kReadBlockBytes)) {
        const auto block = hugePageBlock(total);
        char* whole = static_cast<char*>(block->allocate(total, 64));
        std::memcpy(whole, head, have);
        if (total > have && !in.read(whole + have, static_cast<std::streamsize>(total - have))) {
            return makeError(ErrorCode::kIo, path + ": read failed");
        }
        return readFromMemory<Result>(std::string_view(whole, total), path, split_min_bytes);
    }
    std::string bytes(head, have);
    bytes.resize(std::min(total, kReadBlockBytes));
    if (total > have && !in.read(bytes.data() + have, static_cast<std::streamsize>(bytes.size() - have))) {
        return makeError(ErrorCode::kIo, path + ": read failed");
    }
    constexpr auto kOutput =
        std::is_same_v<Result, ImuLog> ? ImuLogParser::Output::kRecords : ImuLogParser::Output::kColumns;
    ImuLogParser parser(path, kOutput);
    parser.adviseReservedMemory(adviseHugePages);
    parser.useMemoryBlocks(hugePageBlock);
    parser.expectTextBytes(total);
    ParseSink sink{parser, std::nullopt};
    sink(bytes);
    for (std::size_t done = bytes.size(); done < total; done += bytes.size()) {
        bytes.resize(std::min(total - done, kReadBlockBytes));
        if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) {
            return makeError(ErrorCode::kIo, path + ": read failed");
        }
        sink(bytes);
    }
    if (sink.error) return *sink.error;
    return finishAs<Result>(parser);
}

}  // namespace

namespace {
// Out of memory is an error naming the file, not std::bad_alloc escaping.
template <class Result, class Read>
Expected<Result> orOutOfMemory(const std::string& name, Read read) {
    try {
        return read();
    } catch (const std::bad_alloc&) {
        return makeError(ErrorCode::kIo, name + ": not enough memory to read it");
    }
}
}  // namespace

Expected<ImuLogColumns> readImuLogColumnsFromMemory(std::string_view bytes, const std::string& name,
                                                    std::size_t split_parse_min_bytes) {
    return orOutOfMemory<ImuLogColumns>(
        name, [&] { return readFromMemory<ImuLogColumns>(bytes, name, split_parse_min_bytes); });
}

Expected<ImuLog> readImuLogFromMemory(std::string_view bytes, const std::string& name,
                                      std::size_t split_parse_min_bytes) {
    return orOutOfMemory<ImuLog>(name, [&] { return readFromMemory<ImuLog>(bytes, name, split_parse_min_bytes); });
}

Expected<ImuLogColumns> readImuLogColumns(const std::string& path, std::size_t split_parse_min_bytes) {
    return orOutOfMemory<ImuLogColumns>(path, [&] { return readFromFile<ImuLogColumns>(path, split_parse_min_bytes); });
}

Expected<ImuLog> readImuLog(const std::string& path, std::size_t split_parse_min_bytes) {
    return orOutOfMemory<ImuLog>(path, [&] { return readFromFile<ImuLog>(path, split_parse_min_bytes); });
}

Expected<InflatedText> inflateGzip(std::string_view gzip, const std::string& name) {
    InflatedText text;
    if (inflateLibdeflate(gzip, text)) return text;
    Expected<std::size_t> inflated = inflatedGzipSize(gzip, name);  // counted before allocating
    if (!inflated) return inflated.error();
    text.memory = hugePageBlock(std::max<std::size_t>(*inflated, 1));
    text.data = static_cast<char*>(text.memory->allocate(std::max<std::size_t>(*inflated, 1), 64));
    text.size = 0;
    if (auto r = inflateGzipBlocks(gzip, name,
                                   [&](std::string_view b) {
                                       const std::size_t n = std::min(b.size(), *inflated - text.size);
                                       std::memcpy(text.data + text.size, b.data(), n);
                                       text.size += n;
                                   });
        !r) {
        return r.error();
    }
    return text;
}
}  // namespace riftlab::tracker::log
