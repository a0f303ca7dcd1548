#include "tracker/hid/raw_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

namespace riftlab::tracker::hid {

namespace {
constexpr const char* kMagic = "# riftlab-dk1-raw 1";

int hexValue(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}
}  // namespace

Expected<std::unique_ptr<RawReportWriter>> RawReportWriter::open(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return makeError(ErrorCode::kIo, "cannot write " + path + ": " + std::strerror(errno));
    return start(f, path);
}

Expected<std::unique_ptr<RawReportWriter>> RawReportWriter::open(int fd, const std::string& name) {
    const int own = fd >= 0 ? ::fcntl(fd, F_DUPFD_CLOEXEC, 0) : -1;
    std::FILE* f = own >= 0 ? ::fdopen(own, "w") : nullptr;
    if (!f) {
        const std::string why = std::strerror(errno);
        if (own >= 0) ::close(own);
        return makeError(ErrorCode::kIo, "cannot write " + name + ": " + why);
    }
    return start(f, name);
}

Expected<std::unique_ptr<RawReportWriter>> RawReportWriter::start(std::FILE* f, const std::string& path) {
    if (std::fprintf(f, "%s\n# host_t_s,session,hex\n", kMagic) < 0 || std::fflush(f) != 0) {
        const std::string why = std::strerror(errno);
        std::fclose(f);
        return makeError(ErrorCode::kIo, "write failed on " + path + ": " + why);
    }
    return std::unique_ptr<RawReportWriter>(new RawReportWriter(f, path));
}

RawReportWriter::~RawReportWriter() {
    if (f_) std::fclose(f_);
}

std::string formatRawReport(const RawReport& r) {
    static const char* digits = "0123456789abcdef";
    char head[64];
    const int n = std::snprintf(head, sizeof head, "%.9f,%d,", r.host_t_s, r.session);
    std::string line(head, n > 0 ? static_cast<std::size_t>(n) : 0);
    for (std::size_t i = 0; i < r.length && i < r.bytes.size(); ++i) {
        line += digits[r.bytes[i] >> 4];
        line += digits[r.bytes[i] & 0xF];
    }
    return line;
}

Expected<void> RawReportWriter::write(const RawReport& r) {
    if (!f_) return makeError(ErrorCode::kIo, path_ + ": already closed");
    const std::string line = formatRawReport(r) + "\n";
    if (std::fwrite(line.data(), 1, line.size(), f_) != line.size()) {
        return makeError(ErrorCode::kIo, "write failed on " + path_ + ": " + std::strerror(errno));
    }
    return {};
}

Expected<void> RawReportWriter::close() {
    if (!f_) return {};
    const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
    std::fclose(f_);
    f_ = nullptr;
    if (!ok) return makeError(ErrorCode::kIo, "write failed on " + path_ + ": " + std::strerror(errno));
    return {};
}

Expected<std::vector<RawReport>> readRawReports(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(ErrorCode::kNotFound, "cannot read " + path + ": " + std::strerror(errno));
    std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return makeError(ErrorCode::kIo, "read failed on " + path + ": " + std::strerror(errno));
    return parseRawReports(content, path);
}

Expected<std::vector<RawReport>> parseRawReports(std::string_view content, const std::string& path) {
    std::vector<RawReport> out;
    std::size_t pos = 0;
    int line_no = 0;
    bool magic_seen = false;
    while (pos < content.size()) {
        const std::size_t end = content.find('\n', pos);
        const bool complete = end != std::string::npos;
        std::string line(content.substr(pos, complete ? end - pos : std::string::npos));
        pos = complete ? end + 1 : content.size();
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        auto fail = [&](const std::string& why) {
            return makeError(ErrorCode::kParse, path + ":" + std::to_string(line_no) + ": " + why);
        };
        if (line_no == 1) {
            // A byte-order mark that another program wrote before the first line, as the log reader takes it.
            if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
            if (line != kMagic) return fail("not a riftlab raw report file (expected '" + std::string(kMagic) + "')");
            magic_seen = true;
            continue;
        }
        if (line.empty() || line[0] == '#') continue;
        if (!complete) break;  // truncated last line: the recorder was killed mid-write
        const std::size_t c1 = line.find(',');
        const std::size_t c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
        if (c2 == std::string::npos) return fail("expected host_t_s,session,hex");
        RawReport r;
        char* e = nullptr;
        const std::string t = line.substr(0, c1);
        r.host_t_s = std::strtod(t.c_str(), &e);
        if (e == t.c_str() || *e != 0 || !std::isfinite(r.host_t_s)) return fail("bad time '" + t + "'");
        if (r.host_t_s < 0.0 || r.host_t_s > kMaxRawHostTimeS) {
            return fail("time '" + t + "' outside 0 to " + std::to_string(static_cast<long>(kMaxRawHostTimeS)) + " s");
        }
        const std::string s = line.substr(c1 + 1, c2 - c1 - 1);
        const long session = std::strtol(s.c_str(), &e, 10);
        if (e == s.c_str() || *e != 0 || session < 0 || session > kMaxRawSession) {
            return fail("bad session '" + s + "' (0 to " + std::to_string(kMaxRawSession) + ")");
        }
        r.session = static_cast<int>(session);
        const std::string hex = line.substr(c2 + 1);
        if (hex.size() % 2 != 0 || hex.empty() || hex.size() > 128) return fail("report must be 1 to 64 hex bytes");
        for (std::size_t i = 0; i < hex.size() / 2; ++i) {
            const int hi = hexValue(hex[2 * i]), lo = hexValue(hex[2 * i + 1]);
            if (hi < 0 || lo < 0) return fail("bad hex digit in the report");
            r.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
        }
        r.length = static_cast<std::uint8_t>(hex.size() / 2);
        if (!out.empty() && r.host_t_s < out.back().host_t_s) return fail("time goes backwards");
        out.push_back(r);
    }
    if (!magic_seen) return makeError(ErrorCode::kParse, path + ": empty file");
    if (out.empty()) return makeError(ErrorCode::kParse, path + ": no reports (only the header)");
    return out;
}

DecodedRawReports decodeRawReports(const std::vector<RawReport>& reports, const dk1::StreamParams& params) {
    DecodedRawReports d;
    dk1::Dk1StreamDecoder dec(params);
    int session = reports.empty() ? 0 : reports.front().session;
    const RawReport* prev = nullptr;
    for (const RawReport& r : reports) {
        if (r.session != session) {
            dec.beginSession();
            session = r.session;
        } else if (prev && prev->length == r.length &&
                   std::equal(r.bytes.begin(), r.bytes.begin() + r.length, prev->bytes.begin())) {
            ++d.duplicate_reports;
            continue;
        }
        prev = &r;
        dec.addReport(std::span<const std::uint8_t>(r.bytes.data(), r.length), r.host_t_s, d.samples);
    }
    d.counters = dec.counters();
    return d;
}

}  // namespace riftlab::tracker::hid
