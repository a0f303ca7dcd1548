#include "app/sources/device_source.hpp"

#include <cmath>
#include <cstdio>

#include "app/common/atomic_file.hpp"
#include "app/sources/dk1_access.hpp"
#include "tracker/hid/hid_api_real.hpp"
#include "tracker/hid/raw_log.hpp"
#include "tracker/sim/head_motion.hpp"
#include "tracker/sim/imu_model.hpp"

namespace riftlab::app {

using tracker::hid::Dk1Device;

Expected<std::unique_ptr<DeviceSource>> DeviceSource::openDevice(const tracker::hid::DeviceParams& params) {
    tracker::hid::DeviceParams dp = params;
    dp.realtime_reader = true;  // a live headset: its samples must not wait for a core
    auto dev = Dk1Device::open(tracker::hid::realHidApi(), dp);
    if (!dev) return withUdevAccessHelp(dev.error());  // the help names the rule riftlab installs
    std::unique_ptr<DeviceSource> s(new DeviceSource());
    s->device_ = std::move(*dev);
    s->device_->start();
    return s;
}

Expected<std::unique_ptr<DeviceSource>> DeviceSource::openEmulator(
    std::unique_ptr<tracker::sim::SampleGenerator> generator, bool realtime, const tracker::hid::DeviceParams& params,
    const tracker::hid::EmulatedBusParams& bus_params) {
    if (!generator) return makeError(ErrorCode::kInvalidArgument, "the DK1 emulator needs a sample generator");
    if (std::abs(generator->periodS() - 1e-3) > 1e-9) {
        return makeError(ErrorCode::kInvalidArgument, "the DK1 emulator runs at 1 kHz; the generator's period is " +
                                                          std::to_string(generator->periodS()) + " s");
    }
    std::unique_ptr<DeviceSource> s(new DeviceSource());
    tracker::hid::EmulatedBusParams bp = bus_params;
    bp.real_time = realtime;
    s->bus_ = std::make_unique<tracker::hid::EmulatedBus>(std::move(generator), bp);
    tracker::hid::EmulatedBus::install(s->bus_.get());
    tracker::hid::DeviceParams dp = params;
    dp.host_epoch_s = 0.0;          // emulated time 0 = the generator's t = 0
    dp.realtime_reader = realtime;  // in real time it stands for a headset (stepped: driven by the loop)
    auto dev = Dk1Device::open(tracker::hid::emulatedHidApi(), dp);
    if (!dev) {
        tracker::hid::EmulatedBus::install(nullptr);
        return dev.error();
    }
    s->device_ = std::move(*dev);
    s->live_ = realtime;
    s->device_->start();
    return s;
}

Expected<std::unique_ptr<DeviceSource>> DeviceSource::openEmulatorScenario(const std::string& scenario, double seconds,
                                                                           std::uint64_t seed, bool realtime,
                                                                           const tracker::hid::DeviceParams& params,
                                                                           const tracker::hid::EmulatedBusParams& bus) {
    auto motion = tracker::sim::makeScenario(scenario, seconds, seed);
    if (!motion) return motion.error();
    auto imu = std::make_unique<tracker::sim::SimulatedImu>(std::move(*motion), tracker::sim::ImuModelParams{}, seed);
    return openEmulator(std::move(imu), realtime, params, bus);
}

DeviceSource::~DeviceSource() {
    if (device_) device_->stop();
    device_.reset();
    if (bus_) tracker::hid::EmulatedBus::install(nullptr);
}

void DeviceSource::readDetailed(double now_s, std::vector<tracker::dk1::Dk1Sample>& out) {
    if (bus_ && !live_ && std::isfinite(now_s)) bus_->advanceTo(now_s);
    device_->drain(out);
}

void DeviceSource::read(double now_s, std::vector<tracker::ImuSample>& out) {
    scratch_.clear();
    readDetailed(now_s, scratch_);
    for (const auto& s : scratch_) out.push_back(s.sample);
}

std::string DeviceSource::description() const {
    const auto& i = device_->info();
    const std::string& note = device_->schedulingNote();
    const std::string reader = note.empty() ? "" : "; reader thread " + note;
    if (bus_) {
        return std::string("DK1 emulator (") + (live_ ? "real time" : "stepped") + ", serial " + i.serial +
               ") through the emulated hidapi" + reader;
    }
    return "Oculus Rift DK1 " + i.serial + " at " + i.path + " (" + std::to_string(device_->params().report_rate_hz) +
           " Hz reports)" + reader;
}

SourceStats DeviceSource::stats() const {
    const auto c = device_->counters();
    SourceStats s;
    s.packets = c.packets;
    s.samples = c.samples;
    s.lost_samples = c.lost_samples;
    s.queue_overruns = c.queue_overruns;
    s.reconnects = c.reconnects;
    s.connected = device_->state() == tracker::hid::LinkState::kConnected;
    return s;
}

Expected<std::unique_ptr<RawReplaySource>> RawReplaySource::open(const std::string& path) {
    if (auto ok = checkInputFile(path, "raw report file", kMaxRawFileBytes); !ok) return ok.error();
    auto reports = tracker::hid::readRawReports(path);
    if (!reports) return reports.error();
    std::unique_ptr<RawReplaySource> s(new RawReplaySource());
    s->path_ = path;
    auto decoded = tracker::hid::decodeRawReports(*reports);
    s->samples_ = std::move(decoded.samples);
    s->counters_ = decoded.counters;
    s->duplicate_reports_ = decoded.duplicate_reports;
    s->stats_.packets = static_cast<std::int64_t>(reports->size());
    s->stats_.lost_samples = s->counters_.lost_samples;
    s->stats_.reconnects = std::max<std::int64_t>(0, s->counters_.sessions - 1);
    if (s->samples_.empty()) return makeError(ErrorCode::kParse, path + ": no sensor samples in the raw reports");
    return s;
}

void RawReplaySource::read(double now_s, std::vector<tracker::ImuSample>& out) {
    while (next_ < samples_.size() && samples_[next_].arrival_host_s <= now_s) {
        out.push_back(samples_[next_].sample);
        ++next_;
        ++stats_.samples;
    }
}

DisplayOpticsChoice displayOpticsFromReport(const tracker::hid::DeviceInfo& info) {
    DisplayOpticsChoice c;
    const render::DisplayOptics defaults;
    const int type = info.display.distortion_type & 0x0F;
    if (type == 0) {
        c.line = "display: DK1 defaults (the display report says type 0: no display information)";
        return c;
    }
    render::DisplayOptics o = defaults;
    o.h_resolution_px = info.display.h_resolution;
    o.v_resolution_px = info.display.v_resolution;
    o.h_screen_size_m = info.optics.h_screen_size_m;
    o.v_screen_size_m = info.optics.v_screen_size_m;
    o.v_screen_center_m = info.optics.v_center_m;
    o.lens_separation_m = info.optics.lens_separation_m;
    o.eye_to_screen_m = info.optics.eye_to_screen_m;
    o.distortion_k = info.optics.distortion_k;
    if (auto ok = render::checkDisplayOptics(o); !ok) {
        c.line = "display: DK1 defaults (the device's display report is unusable: " + ok.error().message + ")";
        return c;
    }
    c.optics = o;
    c.from_report = true;
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "display: from the device's display report (type %d): %dx%d px, %.2f x %.2f mm panel, lens "
                  "separation %.2f mm, eye to screen %.1f mm, K %s; chroma: SDK defaults (not in the report)",
                  type, o.h_resolution_px, o.v_resolution_px, o.h_screen_size_m * 1e3, o.v_screen_size_m * 1e3,
                  o.lens_separation_m * 1e3, o.eye_to_screen_m * 1e3,
                  info.optics.uses_report_distortion ? "from the report" : "SDK DK1 constants (type 1)");
    c.line = buf;
    return c;
}

DisplayOpticsChoice displayOpticsFor(const SampleSource& source) {
    if (const auto* device = dynamic_cast<const DeviceSource*>(&source))
        return displayOpticsFromReport(device->deviceInfo());
    DisplayOpticsChoice c;
    c.line = "display: DK1 defaults (the source is not a device: no display report)";
    return c;
}

std::string RawReplaySource::description() const {
    return "raw DK1 reports from " + path_ + " (" + std::to_string(stats_.packets) + " reports, " +
           std::to_string(samples_.size()) + " samples)";
}

}  // namespace riftlab::app
