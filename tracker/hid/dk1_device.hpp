// The Oculus Rift DK1 over hidapi: find, open with the SDK's open sequence, a reader thread that decodes input
// reports into a bounded queue, keep-alive every 3 s, unplug detection and automatic reconnect. All hidapi calls go
// through a HidApi table (hid_api.hpp): the real libhidapi or the emulator. Times in s on the table's host clock
// minus DeviceParams::host_epoch_s; frames as dk1_stream.hpp (imu, HMD mode).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "base/expected.hpp"
#include "tracker/dk1/dk1_protocol.hpp"
#include "tracker/dk1/dk1_stream.hpp"
#include "tracker/hid/hid_api.hpp"
#include "tracker/hid/sample_queue.hpp"

namespace riftlab::tracker::hid {

struct DeviceParams {
    int report_rate_hz = 1000;                    // 1000 (packet interval 0) or 500 (interval 1)
    std::uint16_t keepalive_interval_ms = 10000;  // firmware keep-alive window sent in report 8, ms
    double keepalive_period_s = 3.0;              // s between keep-alives (SDK: 3 s); 0 disables them (tests)
    double stall_timeout_s = 0.5;                 // s without a report while connected: send a keep-alive now
    bool reconnect = true;                        // reopen automatically after an unplug
    double reconnect_period_s = 0.25;             // s between reopen attempts
    int read_timeout_ms = 20;                     // hid_read_timeout per loop, ms; bounds stop() latency
    std::size_t queue_capacity = 8192;            // samples held for the tracker before the oldest is dropped
    bool capture_raw = false;                     // also queue each raw report (riftlab record --raw)
    // Ask for real-time scheduling (SCHED_FIFO, priority kReaderRtPriority) for the reader thread, so that a busy
    // machine (a CPU rasterizer's threads on every core) does not hold the samples back; refused without the
    // permission (RLIMIT_RTPRIO, CAP_SYS_NICE), then the thread runs as before (Dk1Device::schedulingNote() says).
    bool realtime_reader = false;
    double host_epoch_s = std::numeric_limits<double>::quiet_NaN();  // host time that is t = 0; NaN: at open
    dk1::StreamParams stream;                                        // decoder parameters (gap bridging, clock filter)
};

// SCHED_FIFO priority of the reader thread: above every normal thread, below the kernel's interrupt threads (50) and
// audio servers (PipeWire asks for 88 or less).
inline constexpr int kReaderRtPriority = 10;

struct DeviceCounters {
    std::int64_t packets = 0;         // input reports read
    std::int64_t samples = 0;         // measured and averaged samples delivered to the queue
    std::int64_t lost_samples = 0;    // 1 ms ticks known to be missing
    std::int64_t queue_overruns = 0;  // samples dropped because the tracker did not drain in time
    std::int64_t bad_reports = 0;     // reports rejected by the decoder (short, oversize, wrong ID)
    std::int64_t corrupt_slots = 0;   // zero-filled slots after a firmware reset
    std::int64_t gaps = 0;            // lost stretches (each bridged for the tracker)
    std::int64_t unplugs = 0;         // read errors that closed the device
    std::int64_t reconnects = 0;      // successful reopens
    std::int64_t keepalives_sent = 0;
    std::int64_t stalls = 0;           // stall timeouts (no report for stall_timeout_s)
    std::int64_t raw_overruns = 0;     // raw reports dropped from the capture queue
    std::int64_t flushed_reports = 0;  // stale reports discarded right after an open (queued during configuration)
};

enum class LinkState { kConnected, kReconnecting, kStopped };

struct DeviceInfo {
    std::string backend;  // "hidapi-hidraw" or "emulated"
    std::string path;     // hidraw node (or the emulator's name)
    std::string manufacturer, product, usb_serial;
    std::uint16_t release = 0;  // bcdDevice
    std::string serial;         // report 10
    dk1::RangeReport range;     // after the open sequence
    dk1::ConfigReport config;   // after the open sequence
    dk1::DisplayInfoReport display;
    std::optional<dk1::CalibrationReport> calibration;  // report 3, when readable
    dk1::KeepAliveReport keepalive;
    dk1::DerivedOptics optics;
    bool hmd_mode = true;  // false: the firmware ignored HMD mode and the host remaps
};

// Raw input report with its host arrival time (riftlab record --raw).
struct RawReport {
    double host_t_s = 0.0;
    int session = 0;
    std::uint8_t length = 0;
    std::array<std::uint8_t, 64> bytes{};
};

// The udev rule riftlab ships (assets/udev/70-riftlab-dk1.rules) and how to install it; printed on EACCES.
std::string udevHelp();

// A hidapi wide string as ASCII (other characters as '?'; "" for null).
std::string narrowHidString(const wchar_t* w);

// Why a DK1 node did not open, from hidapi's error text after the failed open, that open's errno, and (for a /dev
// path) whether this user may read and write the node.
enum class OpenFailure { kPermissionDenied, kBusy, kGone, kOther };
OpenFailure classifyOpenFailure(const std::string& why, int err, const std::string& path);

class Dk1Device {
public:
    // Finds the DK1 (2833:0001, manufacturer "Oculus VR, Inc.") and runs the open sequence.
    // @errors kNotFound (no DK1; names look-alikes), kPermissionDenied (message includes udevHelp()), kBusy, kIo.
    static Expected<std::unique_ptr<Dk1Device>> open(const HidApi& api, const DeviceParams& params = {});
    ~Dk1Device();
    Dk1Device(const Dk1Device&) = delete;
    Dk1Device& operator=(const Dk1Device&) = delete;

    const DeviceInfo& info() const { return info_; }
    const DeviceParams& params() const { return params_; }

    // Starts / stops the reader thread (stop joins it and closes the device). Not thread-safe with each other.
    void start();
    void stop();

    // Thread-safe. Moves the queued samples into out (appended).
    std::size_t drain(std::vector<dk1::Dk1Sample>& out) { return queue_.drain(out); }
    // Blocks up to timeout_s (real time) until samples are queued.
    bool waitForSamples(double timeout_s) { return queue_.waitNotEmpty(timeout_s); }
    std::size_t drainRaw(std::vector<RawReport>& out) { return raw_queue_.drain(out); }

    DeviceCounters counters() const;  // thread-safe snapshot
    LinkState state() const { return state_.load(); }
    std::string lastEvent() const;  // e.g. "unplugged: ...", "reconnected"; thread-safe
    double hostEpochS() const { return epoch_s_; }
    double nowS() const { return api_->now_s() - epoch_s_; }  // the device's host clock, s since the epoch
    // How the reader thread is scheduled, set by start(): "" (realtime_reader off), "real-time (SCHED_FIFO 10)" or
    // "normal (real-time scheduling refused: WHY)".
    const std::string& schedulingNote() const { return scheduling_note_; }

private:
    Dk1Device(const HidApi& api, const DeviceParams& params);
    Expected<void> openFirst();
    Expected<void> configure(hid_device* dev);
    Expected<void> setFeature(hid_device* dev, std::vector<std::uint8_t> bytes, const char* what);
    Expected<std::vector<std::uint8_t>> getFeature(hid_device* dev, dk1::FeatureId id, const char* what);
    void run();
    void sendKeepAlive(double now);
    void closeHandle();
    void setEvent(std::string e);

    const HidApi* api_;
    DeviceParams params_;
    DeviceInfo info_;
    hid_device* dev_ = nullptr;
    std::uint16_t command_id_ = 0;
    int session_ = 0;  // connection number (raw capture), reader thread only
    double epoch_s_ = 0.0;

    dk1::Dk1StreamDecoder decoder_;  // reader thread only
    BoundedQueue<dk1::Dk1Sample> queue_;
    BoundedQueue<RawReport> raw_queue_;
    std::thread thread_;
    std::string scheduling_note_;
    std::atomic<bool> stop_{false};
    std::atomic<LinkState> state_{LinkState::kStopped};

    mutable std::mutex counters_mutex_;
    DeviceCounters counters_;
    std::string last_event_;
    double last_keepalive_s_ = 0.0;
    double last_report_s_ = 0.0;
    double last_stall_s_ = -1e9;
};

}  // namespace riftlab::tracker::hid
