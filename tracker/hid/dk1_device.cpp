#include "tracker/hid/dk1_device.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cwchar>

namespace riftlab::tracker::hid {

namespace {

struct Found {
    std::string path, manufacturer, product, usb_serial;
    std::uint16_t release = 0;
};

// Enumerates 2833:0001 and keeps the first interface whose manufacturer is Oculus VR; look-alikes are listed.
Expected<Found> findDk1(const HidApi& api) {
    hid_device_info* list = api.enumerate(dk1::kVendorId, dk1::kProductId);
    std::optional<Found> found;
    std::string lookalikes;
    for (hid_device_info* d = list; d; d = d->next) {
        const std::string manufacturer = narrowHidString(d->manufacturer_string);
        if (manufacturer == dk1::kManufacturer) {
            if (!found)
                found = Found{d->path ? d->path : "", manufacturer, narrowHidString(d->product_string),
                              narrowHidString(d->serial_number), d->release_number};
        } else {
            lookalikes += " '" + manufacturer + "' at " + (d->path ? d->path : "?") + ";";
        }
    }
    api.free_enumeration(list);
    if (found) return *found;
    std::string msg = "No Oculus Rift DK1 found (USB 2833:0001 with manufacturer \"Oculus VR, Inc.\", backend " +
                      std::string(api.name) + ").";
    if (!lookalikes.empty()) msg += " Devices with the same USB IDs but another maker were skipped:" + lookalikes;
    msg += " Check the USB cable and the control box power, or run with --source emulator.";
    return makeError(ErrorCode::kNotFound, msg);
}

Error openFailureError(const HidApi& api, const std::string& path, int err) {
    const std::string why = narrowHidString(api.error(nullptr));
    const OpenFailure f = classifyOpenFailure(why, err, path);
    if (f == OpenFailure::kPermissionDenied) {
        return makeError(ErrorCode::kPermissionDenied,
                         "Permission denied opening the DK1 at " + path + " (" + why + ").\n" + udevHelp());
    }
    if (f == OpenFailure::kBusy) {
        return makeError(ErrorCode::kBusy, "The DK1 at " + path + " is busy (" + why +
                                               "): another program holds it (another riftlab, OpenHMD, SteamVR). "
                                               "Close it and try again.");
    }
    return makeError(ErrorCode::kIo,
                     "Could not open the DK1 at " + path + ": " + (why.empty() ? "unknown error" : why));
}

}  // namespace

std::string narrowHidString(const wchar_t* w) {
    std::string out;
    if (!w) return out;
    for (; *w; ++w) out.push_back(*w >= 0x20 && *w < 0x7F ? static_cast<char>(*w) : '?');
    return out;
}

OpenFailure classifyOpenFailure(const std::string& why, int err, const std::string& path) {
    std::string text = why;
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const auto mentions = [&text](const char* needle) { return text.find(needle) != std::string::npos; };
    if (mentions("permission denied") || err == EACCES ||
        (!path.empty() && path[0] == '/' && ::access(path.c_str(), R_OK | W_OK) != 0 && errno == EACCES)) {
        return OpenFailure::kPermissionDenied;
    }
    if (mentions("busy") || err == EBUSY) return OpenFailure::kBusy;
    if (mentions("no such file") || err == ENOENT) return OpenFailure::kGone;
    return OpenFailure::kOther;
}

std::string udevHelp() {
    return "riftlab needs read/write access to the DK1's hidraw node. Install the udev rule shipped in "
           "assets/udev/70-riftlab-dk1.rules:\n"
           "    SUBSYSTEM==\"hidraw\", ATTRS{idVendor}==\"2833\", ATTRS{idProduct}==\"0001\", MODE=\"0660\", "
           "GROUP=\"plugdev\", TAG+=\"uaccess\"\n"
           "with:\n"
           "    sudo cp assets/udev/70-riftlab-dk1.rules /etc/udev/rules.d/\n"
           "    sudo udevadm control --reload-rules && sudo udevadm trigger\n"
           "then unplug and replug the DK1 (or log out and in for the uaccess tag).";
}

Dk1Device::Dk1Device(const HidApi& api, const DeviceParams& params)
    : api_(&api),
      params_(params),
      decoder_(params.stream),
      queue_(params.queue_capacity),
      raw_queue_(params.capture_raw ? params.queue_capacity : 1) {}

Dk1Device::~Dk1Device() {
    stop();
    closeHandle();
}

Expected<std::unique_ptr<Dk1Device>> Dk1Device::open(const HidApi& api, const DeviceParams& params) {
    if (params.report_rate_hz != 1000 && params.report_rate_hz != 500) {
        return makeError(ErrorCode::kInvalidArgument,
                         "DK1 report rate must be 1000 or 500 Hz, not " + std::to_string(params.report_rate_hz));
    }
    std::unique_ptr<Dk1Device> d(new Dk1Device(api, params));
    if (api.init() != 0)
        return makeError(ErrorCode::kIo, "hid_init failed (" + narrowHidString(api.error(nullptr)) + ")");
    d->epoch_s_ = std::isfinite(params.host_epoch_s) ? params.host_epoch_s : std::floor(api.now_s() * 1000.0) / 1000.0;
    if (auto ok = d->openFirst(); !ok) return ok.error();
    return d;
}

Expected<void> Dk1Device::openFirst() {
    auto found = findDk1(*api_);
    if (!found) return found.error();
    errno = 0;
    hid_device* dev = api_->open_path(found->path.c_str());
    if (!dev) return openFailureError(*api_, found->path, errno);
    info_.backend = api_->name;
    info_.path = found->path;
    info_.manufacturer = found->manufacturer;
    info_.product = found->product;
    info_.usb_serial = found->usb_serial;
    info_.release = found->release;
    if (auto ok = configure(dev); !ok) {
        api_->close(dev);
        return ok.error();
    }
    dev_ = dev;
    state_ = LinkState::kConnected;
    return {};
}

Expected<void> Dk1Device::setFeature(hid_device* dev, std::vector<std::uint8_t> b, const char* what) {
    const auto id = static_cast<dk1::FeatureId>(b[0]);
    if (id == dk1::FeatureId::kDfu || id == dk1::FeatureId::kSerial) {
        return makeError(ErrorCode::kInternal, "refusing to send DK1 feature report " + std::to_string(b[0]));
    }
    if (api_->send_feature_report(dev, b.data(), b.size()) < 0) {
        return makeError(ErrorCode::kIo,
                         std::string("DK1: SET ") + what + " failed: " + narrowHidString(api_->error(dev)));
    }
    return {};
}

Expected<std::vector<std::uint8_t>> Dk1Device::getFeature(hid_device* dev, dk1::FeatureId id, const char* what) {
    std::vector<std::uint8_t> b(dk1::featureReportSize(id), 0);
    b[0] = static_cast<std::uint8_t>(id);
    const int n = api_->get_feature_report(dev, b.data(), b.size());
    if (n < 0)
        return makeError(ErrorCode::kIo,
                         std::string("DK1: GET ") + what + " failed: " + narrowHidString(api_->error(dev)));
    b.resize(static_cast<std::size_t>(n));
    return b;
}

// The SDK 0.2.5 open sequence: range (mag raised to 2.5 gauss), display info, HMD coordinates (checked again,
// old firmware may ignore bit 6), report rate, keep-alive 10 s. Serial and factory calibration are read for info.
Expected<void> Dk1Device::configure(hid_device* dev) {
    auto rb = getFeature(dev, dk1::FeatureId::kRange, "range");
    if (!rb) return rb.error();
    auto range = dk1::decodeRange(*rb);
    if (!range) return range.error();
    range->mag_range_mgauss = 2500;
    range->command_id = ++command_id_;
    if (auto ok = setFeature(dev, dk1::encodeRange(*range), "range"); !ok) return ok;
    if (auto again = getFeature(dev, dk1::FeatureId::kRange, "range"); again) {
        if (auto r = dk1::decodeRange(*again)) info_.range = *r;
    }

    auto db = getFeature(dev, dk1::FeatureId::kDisplayInfo, "display info");
    if (!db) return db.error();
    auto display = dk1::decodeDisplayInfo(*db);
    if (!display) return display.error();
    info_.display = *display;
    info_.optics = dk1::deriveOptics(*display);

    auto cb = getFeature(dev, dk1::FeatureId::kConfig, "config");
    if (!cb) return cb.error();
    auto config = dk1::decodeConfig(*cb);
    if (!config) return config.error();
    // riftlab's imu frame is the HMD frame, whatever the display type says; keep the firmware calibration on.
    config->flags = static_cast<std::uint8_t>((config->flags & ~dk1::config_flags::kSensorCoordinates) |
                                              dk1::config_flags::kUseCalibration | dk1::config_flags::kAutoCalibration |
                                              dk1::config_flags::kCommandKeepAlive);
    config->command_id = ++command_id_;
    if (auto ok = setFeature(dev, dk1::encodeConfig(*config), "config (coordinates)"); !ok) return ok;
    auto cb2 = getFeature(dev, dk1::FeatureId::kConfig, "config");
    if (!cb2) return cb2.error();
    auto config2 = dk1::decodeConfig(*cb2);
    if (!config2) return config2.error();
    info_.hmd_mode = (config2->flags & dk1::config_flags::kSensorCoordinates) == 0;
    config2->packet_interval = static_cast<std::uint8_t>(1000 / params_.report_rate_hz - 1);
    config2->command_id = ++command_id_;
    if (auto ok = setFeature(dev, dk1::encodeConfig(*config2), "config (rate)"); !ok) return ok;
    if (auto cb3 = getFeature(dev, dk1::FeatureId::kConfig, "config"); cb3) {
        if (auto c = dk1::decodeConfig(*cb3)) info_.config = *c;
    }

    info_.keepalive = dk1::KeepAliveReport{++command_id_, params_.keepalive_interval_ms};
    if (auto ok = setFeature(dev, dk1::encodeKeepAlive(info_.keepalive), "keep-alive"); !ok) return ok;
    last_keepalive_s_ = api_->now_s() - epoch_s_;
    last_report_s_ = last_keepalive_s_;

    if (auto sb = getFeature(dev, dk1::FeatureId::kSerial, "serial"); sb) {
        if (auto s = dk1::decodeSerial(*sb)) info_.serial = s->serial;
    }
    if (auto kb = getFeature(dev, dk1::FeatureId::kCalibrate, "calibration"); kb) {
        if (auto c = dk1::decodeCalibration(*kb)) info_.calibration = *c;
    }
    dk1::StreamParams sp = decoder_.params();
    sp.sensor_coordinates = !info_.hmd_mode;
    decoder_.setParams(sp);
    return {};
}

void Dk1Device::start() {
    if (thread_.joinable()) return;
    stop_ = false;
    thread_ = std::thread([this] { run(); });
    scheduling_note_.clear();
    if (!params_.realtime_reader) return;
    sched_param sp{};
    sp.sched_priority = kReaderRtPriority;
    const int rc = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
    scheduling_note_ = rc == 0 ? "real-time (SCHED_FIFO " + std::to_string(kReaderRtPriority) + ")"
                               : std::string("normal (real-time scheduling refused: ") + std::strerror(rc) +
                                     "; a real-time limit allows it: `ulimit -r` at least " +
                                     std::to_string(kReaderRtPriority) + ", e.g. a line `USER - rtprio " +
                                     std::to_string(kReaderRtPriority) + "` in /etc/security/limits.d/riftlab.conf)";
}

void Dk1Device::stop() {
    stop_ = true;
    if (thread_.joinable()) {
        api_->wake();
        thread_.join();
    }
    queue_.wake();
}

void Dk1Device::closeHandle() {
    if (dev_) {
        api_->close(dev_);
        dev_ = nullptr;
    }
}

DeviceCounters Dk1Device::counters() const {
    std::lock_guard<std::mutex> lock(counters_mutex_);
    DeviceCounters c = counters_;
    c.queue_overruns = queue_.overruns();
    c.raw_overruns = raw_queue_.overruns();
    return c;
}

std::string Dk1Device::lastEvent() const {
    std::lock_guard<std::mutex> lock(counters_mutex_);
    return last_event_;
}

void Dk1Device::setEvent(std::string e) {
    std::lock_guard<std::mutex> lock(counters_mutex_);
    last_event_ = std::move(e);
}

void Dk1Device::sendKeepAlive(double now) {
    last_keepalive_s_ = now;
    if (!dev_) return;
    const dk1::KeepAliveReport k{++command_id_, params_.keepalive_interval_ms};
    auto b = dk1::encodeKeepAlive(k);
    if (api_->send_feature_report(dev_, b.data(), b.size()) >= 0) {
        std::lock_guard<std::mutex> lock(counters_mutex_);
        ++counters_.keepalives_sent;
    }
}

void Dk1Device::run() {
    std::vector<dk1::Dk1Sample> batch;
    batch.reserve(512);
    std::array<std::uint8_t, 65> buf{};
    double last_attempt = -1e9;
    bool flush = true;  // the reports queued while the device was being configured are stale
    while (!stop_) {
        if (!dev_) {
            state_ = params_.reconnect ? LinkState::kReconnecting : LinkState::kStopped;
            if (!params_.reconnect) break;
            const double now = api_->now_s() - epoch_s_;
            if (now - last_attempt < params_.reconnect_period_s) {
                api_->sleep_s(params_.reconnect_period_s - (now - last_attempt));
                continue;
            }
            last_attempt = now;
            auto found = findDk1(*api_);
            if (!found) continue;
            hid_device* dev = api_->open_path(found->path.c_str());
            if (!dev) continue;
            if (auto ok = configure(dev); !ok) {
                api_->close(dev);
                setEvent("reconnect failed: " + ok.error().message);
                continue;
            }
            dev_ = dev;
            decoder_.beginSession();
            ++session_;
            flush = true;
            state_ = LinkState::kConnected;
            {
                std::lock_guard<std::mutex> lock(counters_mutex_);
                ++counters_.reconnects;
                last_event_ = "reconnected to " + found->path;
            }
            continue;
        }
        if (flush) {
            // Reports queued before this thread read them arrive late; their host times would misplace the session
            // on the timeline. Drop them; the next report is fresh (the firmware averaged the samples in between).
            flush = false;
            int flushed = 0;
            while (flushed < 64 && api_->read_timeout(dev_, buf.data(), 64, 0) > 0) ++flushed;
            std::lock_guard<std::mutex> lock(counters_mutex_);
            counters_.flushed_reports += flushed;
            continue;
        }
        const int n = api_->read_timeout(dev_, buf.data(), 64, params_.read_timeout_ms);
        const double now = api_->now_s() - epoch_s_;
        if (n < 0) {
            const std::string why = narrowHidString(api_->error(dev_));
            closeHandle();
            std::lock_guard<std::mutex> lock(counters_mutex_);
            ++counters_.unplugs;
            last_event_ = "DK1 unplugged or read failed (" + why + ")" +
                          (params_.reconnect ? "; waiting for it to come back" : "");
            continue;
        }
        if (n > 0) {
            last_report_s_ = now;
            if (params_.capture_raw) {
                RawReport raw;
                raw.host_t_s = now;
                raw.length = static_cast<std::uint8_t>(n);
                raw.session = session_;
                std::memcpy(raw.bytes.data(), buf.data(), static_cast<std::size_t>(n));
                raw_queue_.push(raw);
            }
            batch.clear();
            decoder_.addReport(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), now, batch);
            for (const dk1::Dk1Sample& s : batch) queue_.push(s);
            const dk1::StreamCounters& dc = decoder_.counters();
            std::lock_guard<std::mutex> lock(counters_mutex_);
            ++counters_.packets;
            counters_.samples = dc.samples;
            counters_.lost_samples = dc.lost_samples;
            counters_.bad_reports = dc.rejected_reports;
            counters_.corrupt_slots = dc.corrupt_slots;
            counters_.gaps = dc.gaps;
        }
        if (params_.keepalive_period_s > 0.0) {
            if (now - last_keepalive_s_ >= params_.keepalive_period_s) sendKeepAlive(now);
            if (now - last_report_s_ > params_.stall_timeout_s && now - last_stall_s_ > params_.stall_timeout_s) {
                last_stall_s_ = now;
                sendKeepAlive(now);  // the firmware resumes streaming on any SET_FEATURE
                std::lock_guard<std::mutex> lock(counters_mutex_);
                ++counters_.stalls;
            }
        }
    }
    state_ = LinkState::kStopped;
}

}  // namespace riftlab::tracker::hid
