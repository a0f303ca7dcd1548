// An emulated USB bus with one DK1 on it, and hidapi-compatible functions backed by it (emulatedHidApi()): the device
// code runs unchanged on it. The firmware is tracker/emulator's Dk1Firmware fed 1 kHz by a SampleGenerator; tick i
// happens at emulated time i ms and consumes the generator's i-th sample (t_s = i ms), so emulated time and the
// generator's timeline are the same clock. Two clock modes:
//  - driven (tests): emulated time only advances up to the limit the test sets with advanceTo(); everything runs as
//    fast as the CPU allows, deterministically for a given seed.
//  - real time (app --source emulator, riftlab-bench device): emulated time follows the steady clock.
// Faults: unplug/replug, stall, garbage/short reports, USB jitter, dropped reports, slow host reads, EACCES/EBUSY on
// open. Thread-safe; one bus is installed at a time (install()) and must outlive the devices using it. Times in s.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "tracker/emulator/dk1_firmware.hpp"
#include "tracker/hid/hid_api.hpp"
#include "tracker/sim/sample_generator.hpp"

namespace riftlab::tracker::hid {

struct EmulatedBusParams {
    emulator::FirmwareParams firmware;
    bool real_time = false;               // false: driven by advanceTo(); true: follows the steady clock
    double usb_latency_s = 0.0001;        // s from a report's build to its arrival at the host
    double usb_jitter_s = 0.0;            // s, extra latency uniform in [0, jitter] (order kept)
    double drop_probability = 0.0;        // reports lost on the bus (the firmware thinks they were sent)
    double garbage_probability = 0.0;     // reports replaced by garbage (short, wrong ID, zero count)
    double host_read_delay_s = 0.0;       // slow host: each hid_read first spends this long
    double feature_latency_s = 0.0005;    // s per control transfer (GET/SET_FEATURE)
    std::size_t host_buffer_reports = 1;  // reports the host side holds; the firmware waits (averages) when full
    std::uint64_t seed = 1;               // RNG seed for jitter, drops and garbage
    std::string path = "emulated:dk1";    // device path reported by hid_enumerate
};

struct EmulatedBusCounters {
    std::int64_t reports_built = 0;      // by the firmware
    std::int64_t reports_delivered = 0;  // returned by hid_read
    std::int64_t reports_dropped = 0;    // lost on the bus (drop_probability)
    std::int64_t reports_garbage = 0;    // replaced by garbage
    std::int64_t reports_unheard = 0;    // built while no host had the device open
    std::int64_t injected = 0;           // injectReport()
    std::int64_t opens = 0;
    std::int64_t failed_opens = 0;
    std::int64_t feature_gets = 0;
    std::int64_t feature_sets = 0;
    std::int64_t ticks_unplugged = 0;  // generator samples that passed while unplugged
};

class EmulatedBus {
public:
    EmulatedBus(std::unique_ptr<sim::SampleGenerator> generator, const EmulatedBusParams& params = {});
    ~EmulatedBus();

    // Makes this bus the one emulatedHidApi() talks to (nullptr uninstalls).
    static void install(EmulatedBus* bus);

    // Driven mode: lets emulated time run up to t_s and returns once the device thread has caught up with it and
    // is waiting (or after 5 s of real time when no thread is using the bus; time is then advanced here).
    void advanceTo(double t_s);
    double nowS() const;

    // Faults, effective at the current emulated time.
    void unplug();  // reads fail (-1), handles go stale; the generator keeps running
    void replug();  // the firmware boots again (defaults, tick counter from boot_tick)
    bool plugged() const;
    void stall(double seconds);  // the firmware's endpoint is not polled: samples accumulate (averaging)
    void injectReport(std::vector<std::uint8_t> bytes);  // delivered to the host before anything newer
    void setDropProbability(double p);
    void setGarbageProbability(double p);
    void setHostReadDelay(double s);
    void setJitter(double s);
    void setOpenFailure(int errno_value);  // 0: none; EACCES or EBUSY make hid_open_path fail like hidraw does

    EmulatedBusCounters counters() const;
    emulator::FirmwareCounters firmwareCounters() const;
    emulator::Dk1Firmware firmwareSnapshot() const;

    // hidapi-compatible entry points (used by emulatedHidApi()).
    hid_device_info* enumerate(unsigned short vid, unsigned short pid);
    hid_device* openPath(const char* path);
    void close(hid_device* dev);
    int readTimeout(hid_device* dev, unsigned char* data, std::size_t length, int milliseconds);
    int sendFeature(hid_device* dev, const unsigned char* data, std::size_t length);
    int getFeature(hid_device* dev, unsigned char* data, std::size_t length);
    const wchar_t* error(hid_device* dev);
    void sleepS(double s);
    void wake();
    void clearWake();  // hid_init: a new device thread starts unwoken

private:
    struct Pending {
        std::vector<std::uint8_t> bytes;
        double available_s;
    };
    struct Handle {
        std::uint64_t generation;
        std::deque<Pending> buffer;
        std::wstring error;
    };
    using Lock = std::unique_lock<std::mutex>;
    double realNow() const;
    void processUntil(double t);                   // runs firmware ticks up to emulated time t
    bool advanceClock(Lock& lock, double target);  // moves time toward target (may block); false when woken
    void sleepLocked(Lock& lock, double dt);
    Handle* live(hid_device* dev);
    Handle* controlTransfer(hid_device* dev);  // a GET/SET_FEATURE's time on the bus; nullptr when unplugged

    EmulatedBusParams params_;
    std::unique_ptr<sim::SampleGenerator> generator_;
    emulator::Dk1Firmware firmware_;
    mutable std::mutex m_;
    std::condition_variable cv_;
    double now_s_ = 0.0;
    double limit_s_ = 0.0;
    std::int64_t next_tick_ = 1;
    int parked_ = 0;
    bool woken_ = false;
    bool plugged_ = true;
    std::uint64_t generation_ = 1;
    double stall_until_s_ = -1.0;
    int open_failure_errno_ = 0;
    double last_available_s_ = 0.0;
    std::vector<Handle*> handles_;
    std::wstring global_error_;
    std::mt19937_64 rng_;
    EmulatedBusCounters counters_;
    double real_epoch_s_ = 0.0;
};

// The HidApi table whose functions are the emulated bus's (and its clock).
const HidApi& emulatedHidApi();

}  // namespace riftlab::tracker::hid
