// Where the application's IMU samples come from: a DK1 (hidapi), the DK1 emulator, the simulated head, or a log.
// Implementations live next to this file; the app picks one from --source.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tracker/imu_sample.hpp"

namespace riftlab::app {

struct SourceStats {
    std::int64_t packets = 0;         // reports or records read
    std::int64_t samples = 0;         // samples delivered
    std::int64_t lost_samples = 0;    // samples known to be missing (gaps, drops)
    std::int64_t queue_overruns = 0;  // samples dropped because the consumer was too slow
    std::int64_t reconnects = 0;
    bool connected = true;
};

// Playback control of a source that plays a recording (ReplaySource): play / pause / loop / step / speed / seek on
// the log's own timeline. Positions in s from the log's first sample, in [0, durationS()].
//
// How to wire (the demo loop), with `t = source.transport()` (nullptr for live and simulated sources):
//   drain:     buffer.clear(); source.read(wall_now_s, buffer);
//              if (t && t->takeRestart()) tracker.reset();   // a seek back: the buffer replays the log from its
//                                                            // start, so the tracker must start over first
//              for (s : buffer) tracker.addSample(s);
//   the frame: now_s = t ? t->clockS() : wall_now_s;         // the source's clock for sample age and targets: it
//                                                            // stops while paused and at the end of the log
//   UI:        replay_panel.setTransport(t);                 // once; the panel's buttons and slider drive it
class ReplayTransport {
public:
    virtual ~ReplayTransport() = default;
    virtual double durationS() const = 0;
    virtual double positionS() const = 0;  // s into the log (what has been delivered up to)
    // The clock of the delivered samples (same time base as their t_s), following positionS().
    virtual double clockS() const = 0;
    virtual bool playing() const = 0;
    virtual void setPlaying(bool playing) = 0;
    virtual bool looping() const = 0;
    virtual void setLooping(bool loop) = 0;
    virtual double speed() const = 0;
    virtual void setSpeed(double speed) = 0;  // clamped to [kMinSpeed, kMaxSpeed]
    // Pauses and moves on by one frame (the interval between the last two read() calls, 1/60 s at first).
    virtual void stepFrame() = 0;
    // Moves to position_s (clamped). Forward: the next read() delivers the samples up to there. Back (or from the
    // end): the next read() delivers the log again from its start up to there (times start over, a 10-minute log
    // at 1 kHz in one read) and takeRestart() says so. The paused / playing state is kept.
    virtual void seek(double position_s) = 0;
    // True once after a seek that started the log over: reset the tracker before feeding it the next read()'s
    // samples.
    virtual bool takeRestart() = 0;
    // The last sample has been delivered and the log does not loop: playback stopped there.
    virtual bool atEnd() const = 0;

    static constexpr double kMinSpeed = 0.25;
    static constexpr double kMaxSpeed = 4.0;
};

class SampleSource {
public:
    virtual ~SampleSource() = default;
    // Appends the samples available up to now_s (the caller's clock, s since the source started). Live sources
    // (device, emulator) return what has arrived and ignore now_s; simulated and replayed sources return the
    // samples with t_s <= now_s, so a headless run can step time exactly.
    virtual void read(double now_s, std::vector<tracker::ImuSample>& out) = 0;
    virtual bool live() const = 0;                // true when samples arrive in real time
    virtual bool finished() const = 0;            // true when a log or simulation has no more samples
    virtual std::string description() const = 0;  // one line for the user: what is being read
    virtual SourceStats stats() const = 0;
    // The clock the source stamps its samples with, s on their timeline, when that is not the caller's: a live DK1
    // (or the real-time emulator) counts device time. Then the caller's loop should run on it. Others: -1.
    virtual double ownClockS() const { return -1.0; }
    // Playback control for recordings (ReplaySource); nullptr for live and simulated sources.
    virtual ReplayTransport* transport() { return nullptr; }
};

}  // namespace riftlab::app
