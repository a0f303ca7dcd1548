// SampleSources over the DK1 device path: --source device (a Rift through libhidapi-hidraw), --source emulator (the
// DK1 firmware emulator through the emulated hidapi: the same Dk1Device code), --source raw:FILE (reports recorded by
// `riftlab record --raw`, through the same decoder). Samples in the imu frame (HMD mode), SI, mag in gauss; t_s is
// device time on the tracker timeline (s since the device opened), host_t_s the clock filter's host time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/sources/sample_source.hpp"
#include "base/expected.hpp"
#include "render/optics.hpp"
#include "tracker/dk1/dk1_stream.hpp"
#include "tracker/hid/dk1_device.hpp"
#include "tracker/hid/emulated_hid.hpp"
#include "tracker/sim/sample_generator.hpp"

namespace riftlab::app {

class DeviceSource : public SampleSource {
public:
    // A DK1 over libhidapi-hidraw. @errors as Dk1Device::open (no device, permission denied with the udev help, busy).
    static Expected<std::unique_ptr<DeviceSource>> openDevice(const tracker::hid::DeviceParams& params = {});
    // The DK1 emulator fed 1 kHz by `generator`, read through the emulated hidapi by the same device code.
    // realtime: emulated time follows the wall clock (live, for a window); false: read(now_s) steps emulated time to
    // now_s (headless and deterministic). Only one emulator source may exist at a time (one emulated bus).
    static Expected<std::unique_ptr<DeviceSource>> openEmulator(
        std::unique_ptr<tracker::sim::SampleGenerator> generator, bool realtime,
        const tracker::hid::DeviceParams& params = {}, const tracker::hid::EmulatedBusParams& bus = {});
    // The emulator fed by the simulated head of `scenario` (tracker/sim: makeScenario + SimulatedImu, DK1 sensor
    // model).
    static Expected<std::unique_ptr<DeviceSource>> openEmulatorScenario(
        const std::string& scenario, double seconds, std::uint64_t seed, bool realtime,
        const tracker::hid::DeviceParams& params = {}, const tracker::hid::EmulatedBusParams& bus = {});
    ~DeviceSource() override;

    void read(double now_s, std::vector<tracker::ImuSample>& out) override;
    bool live() const override { return live_; }
    bool finished() const override { return false; }
    std::string description() const override;
    SourceStats stats() const override;
    double ownClockS() const override { return live_ ? device_->nowS() : -1.0; }

    // The device's clock, s on the same timeline as t_s (for a live source: compare with the samples' times).
    double nowS() const { return device_->nowS(); }
    tracker::hid::Dk1Device& device() { return *device_; }
    const tracker::hid::DeviceInfo& deviceInfo() const { return device_->info(); }
    // Decoded samples with their kind and arrival time (read() gives only the ImuSamples).
    void readDetailed(double now_s, std::vector<tracker::dk1::Dk1Sample>& out);
    tracker::hid::EmulatedBus* bus() { return bus_.get(); }  // nullptr for a real DK1

private:
    DeviceSource() = default;
    std::unique_ptr<tracker::hid::EmulatedBus> bus_;  // declared first: destroyed after the device
    std::unique_ptr<tracker::hid::Dk1Device> device_;
    bool live_ = true;
    std::vector<tracker::dk1::Dk1Sample> scratch_;
};

// The renderer's display optics for a source: a DK1's (real or emulated) display report (feature report 9, read by
// Dk1Device's open sequence into DeviceInfo::display and ::optics) or, for any other source and for a report that is
// unusable, the DK1 defaults. From the report: resolution, screen size, lens-axis height and lens separation; with
// distortion type 2 also the eye-to-screen distance and K (type 1 keeps the SDK's DK1 constants for those, as SDK
// 0.2.x does). Report 9 carries no chromatic aberration coefficients: chroma keeps the SDK defaults. A report of type 0
// (no display information) or with values render::checkDisplayOptics rejects (non-finite, out of range) gives the
// defaults, never NaN optics. `line` says which was used and why, for the user.
struct DisplayOpticsChoice {
    render::DisplayOptics optics;  // what to put into StereoParams::optics
    bool from_report = false;      // false: the DK1 defaults
    std::string line;              // "display: ..." (one line)
};
DisplayOpticsChoice displayOpticsFromReport(const tracker::hid::DeviceInfo& info);
DisplayOpticsChoice displayOpticsFor(const SampleSource& source);

// Raw report files larger than this are refused (read whole into memory). An hour at the USB's 1000 reports/s of
// 62 bytes is at most about 540 MB, so every part `record --raw` writes (at most 3600 s) reads back.
inline constexpr std::uintmax_t kMaxRawFileBytes = std::uintmax_t(1) << 30;

// Raw reports from `riftlab record --raw` through Dk1StreamDecoder; samples whose report arrived by now_s (the
// recording's host clock). The session column restarts the timestamp unwrapping (reconnects).
class RawReplaySource : public SampleSource {
public:
    static Expected<std::unique_ptr<RawReplaySource>> open(const std::string& path);
    void read(double now_s, std::vector<tracker::ImuSample>& out) override;
    bool live() const override { return false; }
    bool finished() const override { return next_ >= samples_.size(); }
    std::string description() const override;
    SourceStats stats() const override { return stats_; }
    const tracker::dk1::StreamCounters& decoderCounters() const { return counters_; }
    // Reports skipped as the same as the one before (tracker::hid::DecodedRawReports::duplicate_reports).
    std::int64_t duplicateReports() const { return duplicate_reports_; }

private:
    std::string path_;
    std::vector<tracker::dk1::Dk1Sample> samples_;
    std::size_t next_ = 0;
    tracker::dk1::StreamCounters counters_;
    std::int64_t duplicate_reports_ = 0;
    SourceStats stats_;
};

}  // namespace riftlab::app
