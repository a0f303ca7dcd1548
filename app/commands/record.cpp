#include "app/commands/record.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "app/common/atomic_file.hpp"
#include "app/common/exit_codes.hpp"
#include "app/common/interrupt.hpp"
#include "app/common/progress.hpp"
#include "app/sources/device_source.hpp"
#include "tracker/hid/raw_log.hpp"
#include "tracker/log/log_writer.hpp"
#include "tracker/sim/head_motion.hpp"

namespace riftlab::app {

namespace {

// Where part `index` (from 1) of a take split into parts is written: the number before the file's extension
// (take.csv -> take.001.csv, take.csv.gz -> take.001.csv.gz, take.csv.raw -> take.001.csv.raw, NAME -> NAME.001),
// at least three digits and as many as the last part needs.
std::string partPath(const std::string& path, long index, long parts) {
    const std::filesystem::path p(path);
    const std::string name = p.filename().string();
    std::string ext = p.extension().string();
    for (const char* e : {".csv.gz", ".csv.raw", ".raw.gz"}) {
        const std::string known = e;
        if (name.size() > known.size() && name.ends_with(known)) ext = known;
    }
    if (ext.size() >= name.size()) ext.clear();  // ".csv" alone is a name, not an extension
    const std::size_t width = std::max<std::size_t>(3, std::to_string(parts).size());
    std::string number = std::to_string(index);
    number.insert(0, width - std::min(width, number.size()), '0');
    return (p.parent_path() / (name.substr(0, name.size() - ext.size()) + "." + number + ext)).string();
}

// The recorded CSV: streamed into OUT.partial (StreamOutput, app/common/atomic_file.hpp: a leftover OUT.partial is kept
// and OUT.partial.N written instead; a second recorder to the same OUT is refused. ImuLogWriter flushes every line, so
// a killed recorder leaves a readable partial) and renamed over OUT only when the recording ends or is interrupted; an
// existing OUT is untouched until then. Samples whose time is not after the previous one are dropped and counted: the
// reader rejects a log whose time goes backwards. A take longer than one part is written as parts (partPath), each
// renamed when the next one starts, so every file written is a log the reader takes.
class Recording {
public:
    // `parts` > 1: OUT is split, part k at partPath(out, k, parts).
    Expected<void> open(const std::string& out, long parts) {
        out_ = out;
        parts_ = parts;
        return openPart();
    }
    Expected<void> append(const tracker::ImuSample& s) {
        if (written_ > 0 && !(s.t_s > last_t_s_)) {
            ++dropped_time_;
            return {};
        }
        tracker::log::LogRecord r;
        r.sample = s;
        if (auto ok = writer_.append(r); !ok) return ok;
        last_t_s_ = s.t_s;
        ++written_;
        return {};
    }
    // Ends the part being written and starts the next one.
    Expected<void> nextPart() {
        if (auto ok = finish(); !ok) return ok;
        return openPart();
    }
    Expected<void> finish() {
        if (auto ok = writer_.close(); !ok) return ok;
        if (auto ok = stream_.commit(); !ok) return ok;
        written_files_.push_back(stream_.target());
        return {};
    }
    long written() const { return written_; }
    long droppedTime() const { return dropped_time_; }
    int fd() const { return stream_.fd(); }
    long part() const { return part_; }
    // What was written: "OUT", or "OUT.001.csv to OUT.004.csv (4 parts)".
    std::string filesText() const {
        if (parts_ <= 1 || written_files_.empty()) return out_;
        if (written_files_.size() == 1) return written_files_.front() + " (1 part)";
        return written_files_.front() + " to " + written_files_.back() + " (" + std::to_string(written_files_.size()) +
               " parts)";
    }

private:
    Expected<void> openPart() {
        ++part_;
        const std::string path = parts_ > 1 ? partPath(out_, part_, parts_) : out_;
        Expected<StreamOutput> stream = StreamOutput::open(path);
        if (!stream) return stream.error();
        stream_ = std::move(*stream);
        return writer_.open(stream_.fd(), stream_.path(), "gauss", tracker::log::GroundTruthFrame::kNone);
    }

    std::string out_;
    long parts_ = 1, part_ = 0;
    std::vector<std::string> written_files_;
    StreamOutput stream_;
    tracker::log::ImuLogWriter writer_;
    double last_t_s_ = 0.0;
    long written_ = 0;
    long dropped_time_ = 0;
};

// How many parts a take of `seconds` needs at `part_seconds` a part.
long partCount(double seconds, double part_seconds) {
    return std::max(1L, static_cast<long>(std::ceil(seconds / part_seconds - 1e-9)));
}

// Bytes in the file behind fd so far (0 when it cannot be told).
std::uintmax_t fileBytes(int fd) {
    struct stat st {};
    return fd >= 0 && ::fstat(fd, &st) == 0 && st.st_size > 0 ? static_cast<std::uintmax_t>(st.st_size) : 0;
}

int fail(const Error& e) {
    std::cerr << "riftlab record: " << e.message << "\n";
    return kExitFailure;
}

// What a summary says about samples that did not make it into the log.
std::string lossText(const tracker::dk1::StreamCounters& c, long dropped_time, std::int64_t duplicate_reports = 0) {
    std::string t =
        "lost " + std::to_string(c.lost_samples) + ", rejected reports " + std::to_string(c.rejected_reports);
    if (duplicate_reports > 0) {
        t += ", duplicate reports skipped " + std::to_string(duplicate_reports) + " (the same report twice in a row)";
    }
    if (c.overlap_samples > 0) t += ", overlapping samples dropped " + std::to_string(c.overlap_samples);
    if (c.corrupt_slots > 0) t += ", corrupt slots " + std::to_string(c.corrupt_slots);
    if (c.timestamp_discontinuities > 0) {
        t += ", timestamp discontinuities " + std::to_string(c.timestamp_discontinuities);
    }
    if (dropped_time > 0) t += ", samples not after the previous one dropped " + std::to_string(dropped_time);
    return t;
}

bool isRawSource(const RecordOptions& o) { return o.source.rfind("raw:", 0) == 0; }

std::string rawOutPath(const RecordOptions& o) { return o.raw_out.empty() ? o.out + ".raw" : o.raw_out; }

// Everything that can be refused is refused before any file is touched: kExitUsage after a message, else kExitOk.
int checkOptions(const RecordOptions& o) {
    const bool from_raw = isRawSource(o);
    const std::string raw_out = rawOutPath(o);
    if (o.out.empty()) {
        std::cerr << "riftlab record: --out is empty\n";
        return kExitUsage;
    }
    if (!o.raw_out.empty() && !o.raw) {
        std::cerr << "riftlab record: --raw-out needs --raw\n";
        return kExitUsage;
    }
    if (o.raw && from_raw) {
        std::cerr << "riftlab record: --raw needs a device or the emulator, not raw:FILE\n";
        return kExitUsage;
    }
    if (o.raw && samePath(o.out, raw_out)) {
        std::cerr << "riftlab record: --out and --raw-out name the same file (" << o.out << ")\n";
        return kExitUsage;
    }
    if (from_raw && samePath(o.out, o.source.substr(4))) {
        std::cerr << "riftlab record: --out is the raw file being read (" << o.out << ")\n";
        return kExitUsage;
    }
    // One output streamed into the other's partial file would be renamed over it (issue 27 item 5).
    if (o.raw && (isPartialOf(o.out, raw_out) || isPartialOf(raw_out, o.out))) {
        std::cerr << "riftlab record: --out " << o.out << " and --raw-out " << raw_out
                  << ": one is where the other is streamed until it ends (NAME.partial); choose other names\n";
        return kExitUsage;
    }
    if (from_raw && isPartialOf(o.out, o.source.substr(4))) {
        std::cerr << "riftlab record: the raw file being read (" << o.source.substr(4)
                  << ") is where --out is streamed until it ends; choose another --out\n";
        return kExitUsage;
    }
    for (const std::string& path : {o.out, o.raw ? raw_out : std::string()}) {
        std::error_code ec;  // what is there and cannot be written (a folder, a dangling link): refused up front
        if (path.empty() || !std::filesystem::exists(std::filesystem::symlink_status(path, ec))) continue;
        if (auto t = resolveOutput(path); !t) {
            std::cerr << "riftlab record: " << t.error().message << "\n";
            return kExitUsage;
        }
    }
    const bool emulator = o.source == "emulator" || o.source.rfind("emulator:", 0) == 0;
    if (!from_raw && !emulator && o.source != "device") {
        std::cerr << "riftlab record: --source must be device, emulator[:SCENARIO] or raw:FILE, not '" << o.source
                  << "'\n";
        return kExitUsage;
    }
    if (o.source.rfind("emulator:", 0) == 0) {  // an unknown scenario is a usage error (issue 27, low items)
        const std::string scenario = o.source.substr(9);
        const auto names = tracker::sim::scenarioNames();
        if (std::find(names.begin(), names.end(), scenario) == names.end()) {
            std::cerr << "riftlab record: --source emulator:" << scenario
                      << ": no such scenario (see `riftlab sim --list`)\n";
            return kExitUsage;
        }
    }
    return kExitOk;
}

// raw:FILE: replay recorded reports through the decoder (the first `seconds` of them).
int recordFromRaw(const RecordOptions& o) {
    auto src = RawReplaySource::open(o.source.substr(4));
    if (!src) return fail(src.error());
    std::vector<tracker::ImuSample> all;
    (*src)->read(std::numeric_limits<double>::infinity(), all);
    // Decide before writing: a replay that keeps almost nothing must not replace an existing OUT.
    std::vector<tracker::ImuSample> kept;
    long dropped_time = 0;
    for (const auto& s : all) {
        if (s.t_s - all.front().t_s > o.seconds) break;
        if (!kept.empty() && !(s.t_s > kept.back().t_s)) {
            ++dropped_time;
            continue;
        }
        kept.push_back(s);
    }
    const auto& c = (*src)->decoderCounters();
    const long n = static_cast<long>(kept.size());
    if (n < 2 || c.overlap_samples + dropped_time > n) {
        std::cerr << "riftlab record: only " << n << " sample(s) usable from " << (*src)->stats().packets
                  << " reports (" << lossText(c, dropped_time, (*src)->duplicateReports())
                  << "): the raw file's device timestamps do not advance; nothing written\n";
        return kExitFailure;
    }
    // A part ends --part-seconds after its first sample (so no gap inside a part is longer either).
    long parts = 1;
    for (double part_t0 = kept.front().t_s; const auto& s : kept) {
        if (s.t_s - part_t0 >= o.part_seconds) ++parts, part_t0 = s.t_s;
    }
    Recording rec;
    if (auto ok = rec.open(o.out, parts); !ok) return fail(ok.error());
    for (double part_t0 = kept.front().t_s; const auto& s : kept) {
        if (s.t_s - part_t0 >= o.part_seconds) {
            if (auto ok = rec.nextPart(); !ok) return fail(ok.error());
            part_t0 = s.t_s;
        }
        if (auto ok = rec.append(s); !ok) return fail(ok.error());
    }
    if (auto ok = rec.finish(); !ok) return fail(ok.error());
    std::cout << "recorded " << rec.written() << " samples from " << (*src)->description() << " ("
              << (*src)->stats().packets << " reports) to " << rec.filesText() << " ("
              << lossText(c, dropped_time, (*src)->duplicateReports()) << ")\n";
    return kExitOk;
}

// A device or the emulator, until --seconds have passed or a signal came.
int recordLive(const RecordOptions& o) {
    const std::string raw_out = rawOutPath(o);
    tracker::hid::DeviceParams dp;
    dp.capture_raw = o.raw;
    Expected<std::unique_ptr<DeviceSource>> src = makeError(ErrorCode::kInternal, "");
    if (o.source == "device") {
        src = DeviceSource::openDevice(dp);
    } else {
        const std::string scenario = o.source.size() > 9 ? o.source.substr(9) : "look_around";
        const tracker::hid::EmulatedBusParams
            bus_params;  // named: a default-argument temporary trips -Wmaybe-uninitialized
        src = DeviceSource::openEmulatorScenario(scenario, o.seconds + 1.0, 1, false, dp, bus_params);
    }
    if (!src) return fail(src.error());
    DeviceSource& dev = **src;
    const long parts = partCount(o.seconds, o.part_seconds);
    Recording rec;
    if (auto ok = rec.open(o.out, parts); !ok) return fail(ok.error());
    // The raw reports in parts beside the log's: part k of both ends at the same report.
    std::unique_ptr<tracker::hid::RawReportWriter> raw;
    StreamOutput raw_stream;
    std::string raw_first;
    const auto openRaw = [&]() -> Expected<void> {
        const std::string path = parts > 1 ? partPath(raw_out, rec.part(), parts) : raw_out;
        Expected<StreamOutput> rs = StreamOutput::open(path);
        if (!rs) return rs.error();
        raw_stream = std::move(*rs);
        auto w = tracker::hid::RawReportWriter::open(raw_stream.fd(), raw_stream.path());
        if (!w) return w.error();
        raw = std::move(*w);
        if (raw_first.empty()) raw_first = path;
        return {};
    };
    const auto closeRaw = [&]() -> Expected<void> {
        if (auto ok = raw->close(); !ok) return ok;
        return raw_stream.commit();
    };
    if (o.raw) {
        if (auto ok = openRaw(); !ok) return fail(ok.error());
    }
    installInterruptHandlers();
    std::cerr << "riftlab record: " << dev.description() << ", " << o.seconds << " s to ";
    if (parts > 1) {
        std::cerr << partPath(o.out, 1, parts) << " ... " << partPath(o.out, parts, parts) << " (" << parts
                  << " parts of " << o.part_seconds << " s)";
    } else {
        std::cerr << o.out;
    }
    std::cerr << " (" << kRecordStopHint << ")\n";
    // Progress on stderr (issue 28 item 6): in place on a terminal, a plain line every 10 s of recording otherwise.
    RecordProgress progress(std::cerr, stderrIsTerminal());
    const auto failLive = [&](const Error& e) {  // the error on a line of its own
        progress.finish();
        return fail(e);
    };
    double rate_mark_t = 0.0, rate_hz = std::numeric_limits<double>::quiet_NaN();
    long rate_mark_n = 0;
    std::vector<tracker::dk1::Dk1Sample> batch;
    std::vector<tracker::hid::RawReport> raws;
    const double start = dev.nowS();
    double step_t = start, part_start = start;
    // One step: the samples and the raw reports that arrived by now, both written.
    const auto step = [&](double now) -> Expected<void> {
        batch.clear();
        dev.readDetailed(now, batch);
        for (const auto& s : batch) {
            if (s.kind == tracker::dk1::SampleKind::kBridged) continue;  // synthetic: not recorded
            if (auto ok = rec.append(s.sample); !ok) return ok;
        }
        if (raw) {
            raws.clear();
            dev.device().drainRaw(raws);
            for (const auto& r : raws) {
                if (auto ok = raw->write(r); !ok) return ok;
            }
        }
        return {};
    };
    const auto report = [&](double elapsed) {
        if (elapsed - rate_mark_t >= 1.0) {  // samples/s over the last second or so
            rate_hz = static_cast<double>(rec.written() - rate_mark_n) / (elapsed - rate_mark_t);
            rate_mark_t = elapsed;
            rate_mark_n = rec.written();
        }
        RecordStatus st;
        st.elapsed_s = elapsed;
        st.total_s = o.seconds;
        st.samples = rec.written();
        st.rate_hz = rate_hz;
        st.lost = dev.device().counters().lost_samples;
        st.bytes = fileBytes(rec.fd()) + (raw ? fileBytes(raw_stream.fd()) : 0);
        progress.update(st);
    };
    while (!interruptSignal()) {
        const double now = dev.live() ? dev.nowS() : (step_t += 0.05);
        if (now - start >= o.seconds) break;
        if (now - part_start >= o.part_seconds) {  // the next part
            part_start = now;
            if (raw) {
                if (auto ok = closeRaw(); !ok) return failLive(ok.error());
            }
            if (auto ok = rec.nextPart(); !ok) return failLive(ok.error());
            if (raw) {
                if (auto ok = openRaw(); !ok) return failLive(ok.error());
            }
        }
        if (dev.live()) dev.device().waitForSamples(0.05);
        if (auto ok = step(now); !ok) return failLive(ok.error());
        report(now - start);
    }
    if (interruptSignal()) {
        // The reader thread stopped first, then everything it queued drained: the CSV and the raw file end at the
        // same report.
        dev.device().stop();
        if (auto ok = step(dev.live() ? dev.nowS() : step_t); !ok) return failLive(ok.error());
    }
    progress.finish();
    const auto c = dev.device().counters();
    if (raw) {
        if (auto ok = closeRaw(); !ok) return failLive(ok.error());
    }
    if (auto ok = rec.finish(); !ok) return failLive(ok.error());
    const std::string raw_text =
        parts > 1 && raw_first != raw_stream.target() ? raw_first + " to " + raw_stream.target() : raw_stream.target();
    std::cout << "recorded " << rec.written() << " samples (" << c.packets << " reports, lost " << c.lost_samples
              << ", reconnects " << c.reconnects << ", queue overruns " << c.queue_overruns
              << (rec.droppedTime() > 0
                      ? ", samples not after the previous one dropped " + std::to_string(rec.droppedTime())
                      : std::string())
              << ") to " << rec.filesText() << (raw ? " and raw reports to " + raw_text : std::string()) << "\n";
    if (interruptSignal()) {
        std::cerr << "riftlab record: interrupted by " << interruptSignalName() << ": kept " << rec.written()
                  << " samples in " << rec.filesText()
                  << (raw ? " and the raw reports up to the same sample in " + raw_text : "") << "\n";
        return interruptExitCode();
    }
    return kExitOk;
}

}  // namespace

int runRecord(const RecordOptions& o) {
    if (const int rc = checkOptions(o); rc != kExitOk) return rc;
    return isRawSource(o) ? recordFromRaw(o) : recordLive(o);
}

}  // namespace riftlab::app
