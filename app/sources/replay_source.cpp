#include "app/sources/replay_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/common/atomic_file.hpp"

namespace riftlab::app {

namespace {

// The checks of checkLogSamples over any indexed log: sample(i) gives sample i (an ImuSample) for i < count.
template <class SampleAt>
Expected<void> checkSamples(std::size_t count, SampleAt&& sample, const std::string& mag_unit,
                            const std::string& path) {
    char text[200];
    const auto bad = [&](std::size_t i, double t_s, const char* what, double value, double limit, const char* unit) {
        std::snprintf(text, sizeof text,
                      ": sample %zu (t = %.6g s): %s %.6g %s is beyond any head-worn sensor (limit %g)", i + 1, t_s,
                      what, value, unit, limit);
        return makeError(ErrorCode::kParse, path + text);
    };
    double previous_t_s = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
        const auto& s = sample(i);  // a reference into the records, or a sample built from the columns
        if (!(std::abs(s.t_s) <= kMaxPlausibleTimeS)) return bad(i, s.t_s, "time", s.t_s, kMaxPlausibleTimeS, "s");
        const double g = s.gyro_imu.cwiseAbs().maxCoeff(), a = s.accel_imu.cwiseAbs().maxCoeff();
        if (!(g <= kMaxPlausibleGyroRadS)) return bad(i, s.t_s, "gyro", g, kMaxPlausibleGyroRadS, "rad/s");
        if (!(a <= kMaxPlausibleAccelMS2)) return bad(i, s.t_s, "accel", a, kMaxPlausibleAccelMS2, "m/s^2");
        if (s.mag_valid) {
            const double m = s.mag_imu.cwiseAbs().maxCoeff();
            if (!(m <= kMaxPlausibleMag)) return bad(i, s.t_s, "magnetometer", m, kMaxPlausibleMag, mag_unit.c_str());
        }
        if (i > 0) {
            const double gap = s.t_s - previous_t_s;
            if (!(gap <= kMaxLogGapS)) return bad(i, s.t_s, "time gap", gap, kMaxLogGapS, "s");
        }
        previous_t_s = s.t_s;
    }
    return {};
}

}  // namespace

Expected<void> checkLogSamples(const tracker::log::ImuLog& log, const std::string& path) {
    return checkSamples(
        log.records.size(), [&](std::size_t i) -> const tracker::ImuSample& { return log.records[i].sample; },
        log.mag_unit, path);
}

Expected<void> checkLogSamples(const tracker::log::ImuLogColumns& log, const std::string& path) {
    return checkSamples(
        log.size(), [&](std::size_t i) { return log.sample(i); }, log.mag_unit, path);
}

Expected<tracker::log::ImuLog> readCheckedLog(const std::string& path, std::size_t split_parse_min_bytes) {
    if (auto ok = checkInputFile(path, "log"); !ok) return ok.error();
    auto log = tracker::log::readImuLog(path, split_parse_min_bytes);
    if (!log) return log.error();
    if (auto ok = checkLogSamples(*log, path); !ok) return ok.error();
    return log;
}

Expected<tracker::log::ImuLogColumns> readCheckedLogColumns(const std::string& path,
                                                            std::size_t split_parse_min_bytes) {
    if (auto ok = checkInputFile(path, "log"); !ok) return ok.error();
    auto log = tracker::log::readImuLogColumns(path, split_parse_min_bytes);
    if (!log) return log.error();
    if (auto ok = checkLogSamples(*log, path); !ok) return ok.error();
    return log;
}

Expected<std::unique_ptr<ReplaySource>> ReplaySource::open(const std::string& path, const ReplayOptions& options) {
    auto log = readCheckedLog(path);
    if (!log) return log.error();
    return fromLog(std::move(log.value()), options, path);
}

Expected<std::unique_ptr<ReplaySource>> ReplaySource::fromLog(tracker::log::ImuLog log, const ReplayOptions& options,
                                                              std::string path) {
    if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
        return makeError(ErrorCode::kInvalidArgument, "replay: speed must be a positive number");
    }
    if (log.records.empty()) return makeError(ErrorCode::kParse, path + ": the log holds no samples to replay");
    return std::unique_ptr<ReplaySource>(new ReplaySource(std::move(log), options, std::move(path)));
}

ReplaySource::ReplaySource(tracker::log::ImuLog log, const ReplayOptions& options, std::string path)
    : log_(std::move(log)), options_(options), path_(std::move(path)) {
    t_first_ = log_.records.front().sample.t_s;
    duration_s_ = log_.records.back().sample.t_s - t_first_;
    std::vector<double> dts;
    dts.reserve(log_.records.size());
    for (std::size_t i = 1; i < log_.records.size(); ++i) {
        dts.push_back(log_.records[i].sample.t_s - log_.records[i - 1].sample.t_s);
    }
    if (!dts.empty()) {
        std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
        median_period_s_ = dts[dts.size() / 2];
    }
}

double ReplaySource::playbackAt(double now_s) const {
    return playing_ ? base_pos_s_ + options_.speed * (now_s - base_now_s_) : base_pos_s_;
}

void ReplaySource::rebase() {
    base_pos_s_ = std::min(playbackAt(last_now_s_), loop_offset_s_ + duration_s_ + median_period_s_);
    base_now_s_ = last_now_s_;
}

void ReplaySource::read(double now_s, std::vector<tracker::ImuSample>& out) {
    if (now_s > last_now_s_) frame_s_ = std::clamp(now_s - last_now_s_, 1e-3, 0.25);
    last_now_s_ = now_s;
    const double shift = options_.rebase_time ? t_first_ : 0.0;
    const double played_s = playbackAt(now_s);
    for (;;) {
        if (next_ >= log_.records.size()) {
            if (!options_.loop) {  // the end: paused on the last sample
                base_pos_s_ = loop_offset_s_ + duration_s_;
                base_now_s_ = now_s;
                playing_ = false;
                return;
            }
            next_ = 0;
            loop_offset_s_ += duration_s_ + median_period_s_;
        }
        const tracker::log::LogRecord& r = log_.records[next_];
        const double t = r.sample.t_s - shift + loop_offset_s_;
        if (t - (options_.rebase_time ? 0.0 : t_first_) > played_s) return;
        tracker::ImuSample s = r.sample;
        s.t_s = t;
        if (next_ > 0 && median_period_s_ > 0.0) {
            const double dt = r.sample.t_s - log_.records[next_ - 1].sample.t_s;
            if (dt > 1.5 * median_period_s_) {
                stats_.lost_samples += static_cast<std::int64_t>(std::llround(dt / median_period_s_)) - 1;
            }
        }
        out.push_back(s);
        ++next_;
        ++stats_.packets;
        ++stats_.samples;
    }
}

double ReplaySource::positionS() const {
    return std::clamp(playbackAt(last_now_s_) - loop_offset_s_, 0.0, duration_s_);
}

double ReplaySource::clockS() const {
    const double base = options_.rebase_time ? 0.0 : t_first_;
    double played = playbackAt(last_now_s_);
    if (!options_.loop) played = std::min(played, loop_offset_s_ + duration_s_);
    return base + std::max(0.0, played);
}

void ReplaySource::setPlaying(bool playing) {
    if (playing && atEnd()) seek(0.0);  // play at the end: from the start
    rebase();
    playing_ = playing;
}

void ReplaySource::setSpeed(double speed) {
    rebase();
    options_.speed = std::isfinite(speed) ? std::clamp(speed, kMinSpeed, kMaxSpeed) : 1.0;
}

void ReplaySource::stepFrame() {
    rebase();
    playing_ = false;
    base_pos_s_ += options_.speed * frame_s_;
}

void ReplaySource::seek(double position_s) {
    if (!std::isfinite(position_s)) return;
    const double target = std::clamp(position_s, 0.0, duration_s_);
    rebase();
    if (atEnd() || loop_offset_s_ + target < base_pos_s_) {  // delivered past it: the log again from its start
        next_ = 0;
        loop_offset_s_ = 0.0;
        restarted_ = true;
        base_pos_s_ = target;
    } else {
        base_pos_s_ = loop_offset_s_ + target;
    }
}

bool ReplaySource::takeRestart() {
    const bool r = restarted_;
    restarted_ = false;
    return r;
}

std::string ReplaySource::description() const {
    const double rate_hz = median_period_s_ > 0.0 ? 1.0 / median_period_s_ : 0.0;
    return "log " + path_ + " (" + std::to_string(log_.records.size()) + " samples, " +
           std::to_string(static_cast<int>(std::lround(duration_s_))) + " s at " +
           std::to_string(static_cast<int>(std::lround(rate_hz))) + " Hz" +
           (options_.speed != 1.0 ? ", speed x" + std::to_string(options_.speed) : std::string()) +
           (options_.loop ? ", looped" : "") + ")";
}

}  // namespace riftlab::app
