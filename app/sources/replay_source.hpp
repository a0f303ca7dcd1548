// ReplaySource: a SampleSource over a recorded log (riftlab CSV or BROAD, read with riftlab_log). Samples are
// delivered on the caller's clock: read(now_s) returns those with (t_s - t_first) <= the playback position, which
// advances by speed x the caller's clock while playing (untouched: (t_s - t_first) <= speed x now_s). Times are
// rebased so the first sample is at t_s = 0 (optional). Its transport() (sample_source.hpp: ReplayTransport) plays,
// pauses, loops, steps one frame, changes the speed and seeks; at the end of a log that does not loop playback
// pauses there (clockS() stops at the last sample). Gaps in the log (an interval above 1.5 times the median sample
// period) count as lost samples in stats(). Not thread-safe; one consumer.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/sources/sample_source.hpp"
#include "base/expected.hpp"
#include "tracker/log/log_reader.hpp"

namespace riftlab::app {

// The app's checks on a log's samples, beyond what the reader checks (finite numbers, time not going back): values
// no IMU on a head produces and absurd time gaps are refused, naming the file and the sample, because one of them
// poisons a whole evaluation or freezes a replay. The limits are far above the DK1's ranges (gyro 2000 deg/s =
// 35 rad/s, accel 4 g, mag 2.5 gauss) and BROAD's, so no real recording is refused.
inline constexpr double kMaxPlausibleGyroRadS = 1000.0;  // rad/s
inline constexpr double kMaxPlausibleAccelMS2 = 2000.0;  // m/s^2 (about 200 g)
inline constexpr double kMaxPlausibleMag = 1e5;          // gauss or uT (log's mag_unit)
inline constexpr double kMaxPlausibleTimeS = 1e10;       // s, |t| (Unix times are 1.7e9)
inline constexpr double kMaxLogGapS = 3600.0;            // s between two samples
Expected<void> checkLogSamples(const tracker::log::ImuLog& log, const std::string& path);
// The same checks over the column form: the same first error, with the same message, as over toImuLog(log).
Expected<void> checkLogSamples(const tracker::log::ImuLogColumns& log, const std::string& path);
// What every command that reads a log uses: a regular file (app/common/atomic_file.hpp), readImuLog, checkLogSamples.
// split_parse_min_bytes: as readImuLog's (callers reading several files at once pass std::size_t(-1)).
Expected<tracker::log::ImuLog> readCheckedLog(const std::string& path,
                                              std::size_t split_parse_min_bytes = tracker::log::kSplitParseMinBytes);
// The same as columns (readImuLogColumns): the same errors; what the eval commands read (app/eval/read_logs.hpp).
Expected<tracker::log::ImuLogColumns> readCheckedLogColumns(
    const std::string& path, std::size_t split_parse_min_bytes = tracker::log::kSplitParseMinBytes);

struct ReplayOptions {
    double speed = 1.0;       // replay speed factor (2 = twice as fast), > 0
    bool rebase_time = true;  // shift times so the first sample is at 0 s
    bool loop = false;        // start again at the end (times keep increasing)
};

class ReplaySource final : public SampleSource, public ReplayTransport {
public:
    // Reads the whole log. Errors: the reader's (kNotFound, kParse with file:line:column), kInvalidArgument for a
    // bad option, kParse for a log without samples.
    static Expected<std::unique_ptr<ReplaySource>> open(const std::string& path, const ReplayOptions& options = {});
    // Over a log already in memory (tests, the simulator).
    static Expected<std::unique_ptr<ReplaySource>> fromLog(tracker::log::ImuLog log, const ReplayOptions& options = {},
                                                           std::string description_path = "(memory)");

    void read(double now_s, std::vector<tracker::ImuSample>& out) override;
    bool live() const override { return false; }
    bool finished() const override { return atEnd(); }
    std::string description() const override;
    SourceStats stats() const override { return stats_; }
    ReplayTransport* transport() override { return this; }

    const tracker::log::ImuLog& log() const { return log_; }
    double durationS() const override { return duration_s_; }  // s of samples in the log
    double medianPeriodS() const { return median_period_s_; }  // s

    // ReplayTransport (sample_source.hpp)
    double positionS() const override;
    double clockS() const override;
    bool playing() const override { return playing_; }
    void setPlaying(bool playing) override;
    bool looping() const override { return options_.loop; }
    void setLooping(bool loop) override { options_.loop = loop; }
    double speed() const override { return options_.speed; }
    void setSpeed(double speed) override;
    void stepFrame() override;
    void seek(double position_s) override;
    bool takeRestart() override;
    bool atEnd() const override { return !options_.loop && next_ >= log_.records.size(); }

private:
    ReplaySource(tracker::log::ImuLog log, const ReplayOptions& options, std::string path);
    double playbackAt(double now_s) const;  // s since the start of playback, loops included
    void rebase();                          // the playback position fixed at the last read's clock

    tracker::log::ImuLog log_;
    ReplayOptions options_;
    std::string path_;
    double t_first_ = 0.0;
    double duration_s_ = 0.0;
    double median_period_s_ = 0.0;
    double loop_offset_s_ = 0.0;  // added to times after each loop
    std::size_t next_ = 0;
    SourceStats stats_;
    // Playback: position = base_pos_s_ + speed x (now - base_now_s_) while playing, base_pos_s_ when paused.
    bool playing_ = true;
    double base_now_s_ = 0.0, base_pos_s_ = 0.0;
    double last_now_s_ = 0.0;      // the caller's clock at the last read()
    double frame_s_ = 1.0 / 60.0;  // the last interval between two read() calls (stepFrame)
    bool restarted_ = false;       // a seek back started the log over: takeRestart()
};

}  // namespace riftlab::app
