// `riftlab recover NAME.partial`: a recording that a killed `record` or `sim` left (app/common/atomic_file.hpp,
// StreamOutput) made into a valid log: the text up to its last complete line, checked with the reader of its kind
// (a riftlab log or a raw report file), written to NAME (or --out) through the output primitive; the partial is
// removed once NAME is written. Says how much it holds. An existing NAME is never replaced; a partial still being
// written (locked) is refused.
#include "app/commands/recover.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "app/common/atomic_file.hpp"
#include "app/common/exit_codes.hpp"
#include "tracker/hid/raw_log.hpp"
#include "tracker/log/log_reader.hpp"

namespace riftlab::app {

namespace {

constexpr std::uintmax_t kMaxPartialBytes = std::uintmax_t{1} << 31;  // the reader's limit

// NAME of NAME.partial or NAME.partial.N, "" when the name is neither.
std::string targetOf(const std::string& partial) {
    std::string p = partial;
    const std::size_t dot = p.rfind('.');
    if (dot != std::string::npos && dot + 1 < p.size() &&
        p.find_first_not_of("0123456789", dot + 1) == std::string::npos) {
        p = p.substr(0, dot);
    }
    constexpr std::string_view kSuffix = ".partial";
    if (p.size() <= kSuffix.size() || p.compare(p.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0) return "";
    return p.substr(0, p.size() - kSuffix.size());
}

int fail(const std::string& message, int code = kExitFailure) {
    std::cerr << "riftlab recover: " << message << "\n";
    return code;
}

}  // namespace

int runRecover(const RecoverOptions& o) {
    const std::string out = o.out.empty() ? targetOf(o.partial) : o.out;
    if (out.empty()) {
        return fail(o.partial + ": not a NAME.partial or NAME.partial.N name: give --out FILE for the log", kExitUsage);
    }
    if (auto ok = checkInputFile(o.partial, "partial recording", kMaxPartialBytes); !ok)
        return fail(ok.error().message);
    // A writer holds its partial (and NAME.partial) locked while it runs.
    const int fd = ::open(o.partial.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return fail(o.partial + ": cannot open it: " + std::strerror(errno));
    const std::unique_ptr<int, void (*)(int*)> closer(new int(fd), [](int* f) {
        ::close(*f);
        delete f;
    });
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        return fail(o.partial + ": a running riftlab is still writing it (it is locked): let it finish first");
    }
    if (samePath(out, o.partial)) return fail("--out is the partial file itself", kExitUsage);
    if (auto t = resolveOutput(out); !t)
        return fail(t.error().message);
    else if (t->exists) {
        return fail(out + " exists: refusing to replace it with the recovered recording (give --out FILE)",
                    kExitFailure);
    }
    Expected<std::string> text = readInputFile(o.partial, "partial recording", kMaxPartialBytes);
    if (!text) return fail(text.error().message);
    // Whole lines only: a killed writer's last line may be cut.
    const std::size_t end = text->rfind('\n');
    const std::size_t dropped = end == std::string::npos ? text->size() : text->size() - end - 1;
    text->resize(end == std::string::npos ? 0 : end + 1);
    std::string what;
    if (text->rfind("# riftlab-dk1-raw", 0) == 0) {
        auto reports = tracker::hid::parseRawReports(*text, o.partial);
        if (!reports) return fail(reports.error().message);
        if (reports->empty()) return fail(o.partial + ": holds no raw report (nothing to recover)");
        char span[64];
        std::snprintf(span, sizeof span, "%.3f", reports->back().host_t_s - reports->front().host_t_s);
        what = std::to_string(reports->size()) + " raw reports, " + span + " s";
    } else {
        auto log = tracker::log::readImuLogColumnsFromMemory(*text, o.partial);
        if (!log) return fail(log.error().message);
        if (log->size() == 0) return fail(o.partial + ": holds no sample (nothing to recover)");
        char span[64];
        std::snprintf(span, sizeof span, "%.3f", log->t_s.back() - log->t_s.front());
        what = std::to_string(log->size()) + " samples, " + span + " s";
    }
    if (auto ok = writeFileAtomic(out, *text); !ok) return fail(ok.error().message);
    if (::unlink(o.partial.c_str()) != 0) {
        std::cerr << "riftlab recover: wrote " << out << " but cannot remove " << o.partial << ": "
                  << std::strerror(errno) << "\n";
    }
    std::cout << "recovered " << what << " from " << o.partial << " to " << out
              << (dropped > 0 ? " (a cut last line of " + std::to_string(dropped) + " bytes dropped)" : "") << "\n";
    return kExitOk;
}

}  // namespace riftlab::app
