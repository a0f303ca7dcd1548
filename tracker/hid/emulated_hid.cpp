#include "tracker/hid/emulated_hid.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "tracker/dk1/dk1_protocol.hpp"

namespace riftlab::tracker::hid {

namespace {

std::atomic<EmulatedBus*> g_bus{nullptr};
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-12;

wchar_t* wideCopy(const std::string& s) {
    auto* w = static_cast<wchar_t*>(std::malloc((s.size() + 1) * sizeof(wchar_t)));
    for (std::size_t i = 0; i < s.size(); ++i) w[i] = static_cast<wchar_t>(static_cast<unsigned char>(s[i]));
    w[s.size()] = 0;
    return w;
}

std::wstring wide(const std::string& s) { return std::wstring(s.begin(), s.end()); }

double steadyS() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

EmulatedBus::EmulatedBus(std::unique_ptr<sim::SampleGenerator> generator, const EmulatedBusParams& params)
    : params_(params), generator_(std::move(generator)), firmware_(params.firmware), rng_(params.seed) {
    real_epoch_s_ = steadyS();
}

EmulatedBus::~EmulatedBus() {
    EmulatedBus* self = this;
    g_bus.compare_exchange_strong(self, nullptr);
    for (Handle* h : handles_) delete h;
}

void EmulatedBus::install(EmulatedBus* bus) { g_bus = bus; }

double EmulatedBus::realNow() const { return steadyS() - real_epoch_s_; }

double EmulatedBus::nowS() const {
    std::lock_guard<std::mutex> lock(m_);
    return params_.real_time ? std::max(now_s_, realNow()) : now_s_;
}

void EmulatedBus::processUntil(double t) {
    while (static_cast<double>(next_tick_) * 1e-3 <= t + kEps) {
        const double tick_t = static_cast<double>(next_tick_) * 1e-3;
        const ImuSample s = generator_->next();
        ++next_tick_;
        if (!plugged_) {
            ++counters_.ticks_unplugged;
            continue;
        }
        bool endpoint_free = tick_t >= stall_until_s_;
        bool heard = false;
        for (const Handle* h : handles_) {
            if (h->generation != generation_) continue;
            heard = true;
            if (h->buffer.size() >= params_.host_buffer_reports) endpoint_free = false;
        }
        auto report = firmware_.tick(s, endpoint_free);
        if (!report) continue;
        ++counters_.reports_built;
        if (!heard) {  // the kernel drops reports nobody has open
            ++counters_.reports_unheard;
            continue;
        }
        std::uniform_real_distribution<double> u(0.0, 1.0);
        if (params_.drop_probability > 0.0 && u(rng_) < params_.drop_probability) {
            ++counters_.reports_dropped;
            continue;
        }
        std::vector<std::uint8_t> bytes(report->begin(), report->end());
        if (params_.garbage_probability > 0.0 && u(rng_) < params_.garbage_probability) {
            ++counters_.reports_garbage;
            const int kind = static_cast<int>(u(rng_) * 3.0);
            if (kind == 0) {
                bytes.resize(20);  // short
            } else if (kind == 1) {
                bytes[0] = 0x55;  // foreign report ID
                for (std::size_t i = 1; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(rng_());
            } else {
                bytes[1] = 0;  // zero samples, random timestamp
                bytes[2] = static_cast<std::uint8_t>(rng_());
                bytes[3] = static_cast<std::uint8_t>(rng_());
            }
        }
        const double jitter = params_.usb_jitter_s > 0.0 ? u(rng_) * params_.usb_jitter_s : 0.0;
        const double available = std::max(last_available_s_, tick_t + params_.usb_latency_s + jitter);
        last_available_s_ = available;
        for (Handle* h : handles_) {
            if (h->generation == generation_) h->buffer.push_back(Pending{bytes, available});
        }
    }
}

bool EmulatedBus::advanceClock(Lock& lock, double target) {
    if (woken_) return false;
    if (params_.real_time) {
        const double wait_s = target - realNow();
        if (wait_s > 0.0) cv_.wait_for(lock, std::chrono::duration<double>(wait_s));
        now_s_ = std::max(now_s_, realNow());
        processUntil(now_s_);
        return !woken_;
    }
    if (limit_s_ >= target) {
        now_s_ = std::max(now_s_, target);
        processUntil(now_s_);
        return true;
    }
    if (now_s_ < limit_s_) {
        now_s_ = limit_s_;
        processUntil(now_s_);
        return true;
    }
    const double limit = limit_s_;
    ++parked_;
    cv_.notify_all();
    cv_.wait(lock, [&] { return woken_ || limit_s_ > limit; });
    --parked_;
    return !woken_;
}

void EmulatedBus::sleepLocked(Lock& lock, double dt) {
    const double target = now_s_ + dt;
    while (now_s_ < target - kEps) {
        if (!advanceClock(lock, target)) return;
    }
}

void EmulatedBus::advanceTo(double t) {
    Lock lock(m_);
    limit_s_ = std::max(limit_s_, t);
    cv_.notify_all();
    const bool caught_up =
        cv_.wait_for(lock, std::chrono::seconds(5), [&] { return now_s_ >= t - kEps && parked_ > 0; });
    if (!caught_up) {
        now_s_ = std::max(now_s_, t);
        processUntil(now_s_);
    }
}

EmulatedBus::Handle* EmulatedBus::live(hid_device* dev) {
    auto* h = reinterpret_cast<Handle*>(dev);
    if (std::find(handles_.begin(), handles_.end(), h) == handles_.end()) return nullptr;
    if (h->generation != generation_ || !plugged_) {
        h->error = L"Device disconnected (emulated unplug)";
        return nullptr;
    }
    return h;
}

void EmulatedBus::unplug() {
    Lock lock(m_);
    if (params_.real_time) {
        now_s_ = std::max(now_s_, realNow());
        processUntil(now_s_);
    }
    plugged_ = false;
    ++generation_;
    for (Handle* h : handles_) h->buffer.clear();
    cv_.notify_all();
}

void EmulatedBus::replug() {
    Lock lock(m_);
    if (params_.real_time) {
        now_s_ = std::max(now_s_, realNow());
        processUntil(now_s_);
    }
    plugged_ = true;
    firmware_.powerOn();
    cv_.notify_all();
}

bool EmulatedBus::plugged() const {
    std::lock_guard<std::mutex> lock(m_);
    return plugged_;
}

void EmulatedBus::stall(double seconds) {
    Lock lock(m_);
    stall_until_s_ = now_s_ + seconds;
}

void EmulatedBus::injectReport(std::vector<std::uint8_t> bytes) {
    Lock lock(m_);
    ++counters_.injected;
    for (Handle* h : handles_) {
        if (h->generation == generation_) h->buffer.push_front(Pending{bytes, now_s_});
    }
    cv_.notify_all();
}

void EmulatedBus::setDropProbability(double p) {
    std::lock_guard<std::mutex> lock(m_);
    params_.drop_probability = p;
}
void EmulatedBus::setGarbageProbability(double p) {
    std::lock_guard<std::mutex> lock(m_);
    params_.garbage_probability = p;
}
void EmulatedBus::setHostReadDelay(double s) {
    std::lock_guard<std::mutex> lock(m_);
    params_.host_read_delay_s = s;
}
void EmulatedBus::setJitter(double s) {
    std::lock_guard<std::mutex> lock(m_);
    params_.usb_jitter_s = s;
}
void EmulatedBus::setOpenFailure(int e) {
    std::lock_guard<std::mutex> lock(m_);
    open_failure_errno_ = e;
}

EmulatedBusCounters EmulatedBus::counters() const {
    std::lock_guard<std::mutex> lock(m_);
    return counters_;
}
emulator::FirmwareCounters EmulatedBus::firmwareCounters() const {
    std::lock_guard<std::mutex> lock(m_);
    return firmware_.counters();
}
emulator::Dk1Firmware EmulatedBus::firmwareSnapshot() const {
    std::lock_guard<std::mutex> lock(m_);
    return firmware_;
}

hid_device_info* EmulatedBus::enumerate(unsigned short vid, unsigned short pid) {
    Lock lock(m_);
    if (!plugged_) return nullptr;
    if ((vid != 0 && vid != dk1::kVendorId) || (pid != 0 && pid != dk1::kProductId)) return nullptr;
    auto* d = static_cast<hid_device_info*>(std::calloc(1, sizeof(hid_device_info)));
    d->path = strdup(params_.path.c_str());
    d->vendor_id = dk1::kVendorId;
    d->product_id = dk1::kProductId;
    d->serial_number = wideCopy(params_.firmware.serial);
    d->release_number = 0x0018;
    d->manufacturer_string = wideCopy(dk1::kManufacturer);
    d->product_string = wideCopy("Tracker DK");
    d->usage_page = 0x03;  // VR controls
    d->usage = 0x05;       // head tracker
    d->interface_number = 0;
    d->next = nullptr;
    d->bus_type = HID_API_BUS_USB;
    return d;
}

hid_device* EmulatedBus::openPath(const char* path) {
    Lock lock(m_);
    woken_ = false;
    if (!path || params_.path != path || !plugged_) {
        global_error_ =
            L"Failed to open a device with path '" + wide(path ? path : "") + L"': No such file or directory";
        ++counters_.failed_opens;
        return nullptr;
    }
    if (open_failure_errno_ != 0) {
        global_error_ =
            L"Failed to open a device with path '" + wide(path) + L"': " + wide(std::strerror(open_failure_errno_));
        ++counters_.failed_opens;
        return nullptr;
    }
    auto* h = new Handle{generation_, {}, {}};
    handles_.push_back(h);
    ++counters_.opens;
    return reinterpret_cast<hid_device*>(h);
}

void EmulatedBus::close(hid_device* dev) {
    Lock lock(m_);
    auto* h = reinterpret_cast<Handle*>(dev);
    auto it = std::find(handles_.begin(), handles_.end(), h);
    if (it == handles_.end()) return;
    handles_.erase(it);
    delete h;
}

int EmulatedBus::readTimeout(hid_device* dev, unsigned char* data, std::size_t length, int milliseconds) {
    Lock lock(m_);
    if (params_.real_time) {
        now_s_ = std::max(now_s_, realNow());
        processUntil(now_s_);
    }
    if (!live(dev)) return -1;
    if (params_.host_read_delay_s > 0.0) sleepLocked(lock, params_.host_read_delay_s);
    const double deadline = milliseconds < 0 ? kInf : now_s_ + milliseconds * 1e-3;
    for (;;) {
        Handle* h = live(dev);
        if (!h) return -1;
        if (!h->buffer.empty() && h->buffer.front().available_s <= now_s_ + kEps) {
            const Pending p = std::move(h->buffer.front());
            h->buffer.pop_front();
            const std::size_t n = std::min(length, p.bytes.size());
            std::memcpy(data, p.bytes.data(), n);
            ++counters_.reports_delivered;
            return static_cast<int>(n);
        }
        if (now_s_ >= deadline - kEps) return 0;
        double next = static_cast<double>(next_tick_) * 1e-3;
        if (!h->buffer.empty()) next = std::min(next, h->buffer.front().available_s);
        if (!advanceClock(lock, std::min(next, deadline))) return 0;
    }
}

EmulatedBus::Handle* EmulatedBus::controlTransfer(hid_device* dev) {
    if (!live(dev)) return nullptr;
    // Control transfers always complete: they may run past the driven limit (the test thread opens the device).
    now_s_ = std::max(now_s_, params_.real_time ? realNow() : now_s_) + params_.feature_latency_s;
    limit_s_ = std::max(limit_s_, now_s_);
    processUntil(now_s_);
    return live(dev);
}

int EmulatedBus::sendFeature(hid_device* dev, const unsigned char* data, std::size_t length) {
    Lock lock(m_);
    Handle* h = controlTransfer(dev);
    if (!h) return -1;
    ++counters_.feature_sets;
    if (firmware_.setFeature(std::span<const std::uint8_t>(data, length)) < 0) {
        h->error = L"Broken pipe (the firmware rejected the feature report)";
        return -1;
    }
    return static_cast<int>(length);
}

int EmulatedBus::getFeature(hid_device* dev, unsigned char* data, std::size_t length) {
    Lock lock(m_);
    Handle* h = controlTransfer(dev);
    if (!h) return -1;
    ++counters_.feature_gets;
    const int n = firmware_.getFeature(std::span<std::uint8_t>(data, length));
    if (n < 0) h->error = L"Broken pipe (unknown feature report)";
    return n;
}

const wchar_t* EmulatedBus::error(hid_device* dev) {
    Lock lock(m_);
    if (!dev) return global_error_.c_str();
    auto* h = reinterpret_cast<Handle*>(dev);
    if (std::find(handles_.begin(), handles_.end(), h) == handles_.end()) return L"invalid device handle";
    return h->error.c_str();
}

void EmulatedBus::sleepS(double s) {
    Lock lock(m_);
    if (params_.real_time) {
        now_s_ = std::max(now_s_, realNow());
        processUntil(now_s_);
    }
    sleepLocked(lock, s);
}

void EmulatedBus::clearWake() {
    std::lock_guard<std::mutex> lock(m_);
    woken_ = false;
}

void EmulatedBus::wake() {
    {
        std::lock_guard<std::mutex> lock(m_);
        woken_ = true;
    }
    cv_.notify_all();
}

// ---- hidapi-compatible functions on the installed bus --------------------------------------------------------------
namespace {

int emuInit() {
    if (EmulatedBus* b = g_bus.load()) b->clearWake();
    return 0;
}
int emuExit() { return 0; }
hid_device_info* emuEnumerate(unsigned short vid, unsigned short pid) {
    EmulatedBus* b = g_bus.load();
    return b ? b->enumerate(vid, pid) : nullptr;
}
void emuFreeEnumeration(hid_device_info* d) {
    while (d) {
        hid_device_info* next = d->next;
        std::free(d->path);
        std::free(d->serial_number);
        std::free(d->manufacturer_string);
        std::free(d->product_string);
        std::free(d);
        d = next;
    }
}
hid_device* emuOpenPath(const char* path) {
    EmulatedBus* b = g_bus.load();
    return b ? b->openPath(path) : nullptr;
}
void emuClose(hid_device* dev) {
    if (EmulatedBus* b = g_bus.load()) b->close(dev);
}
int emuReadTimeout(hid_device* dev, unsigned char* data, size_t length, int ms) {
    EmulatedBus* b = g_bus.load();
    return b ? b->readTimeout(dev, data, length, ms) : -1;
}
int emuSendFeature(hid_device* dev, const unsigned char* data, size_t length) {
    EmulatedBus* b = g_bus.load();
    return b ? b->sendFeature(dev, data, length) : -1;
}
int emuGetFeature(hid_device* dev, unsigned char* data, size_t length) {
    EmulatedBus* b = g_bus.load();
    return b ? b->getFeature(dev, data, length) : -1;
}
const wchar_t* emuError(hid_device* dev) {
    EmulatedBus* b = g_bus.load();
    return b ? b->error(dev) : L"no emulated bus installed";
}
double emuNow() {
    EmulatedBus* b = g_bus.load();
    return b ? b->nowS() : 0.0;
}
void emuSleep(double s) {
    if (EmulatedBus* b = g_bus.load()) b->sleepS(s);
}
void emuWake() {
    if (EmulatedBus* b = g_bus.load()) b->wake();
}

}  // namespace

const HidApi& emulatedHidApi() {
    static const HidApi api{
        "emulated",  emuInit,  emuExit,        emuEnumerate,   emuFreeEnumeration,
        emuOpenPath, emuClose, emuReadTimeout, emuSendFeature, emuGetFeature,
        emuError,    emuNow,   emuSleep,       emuWake,
    };
    return api;
}

}  // namespace riftlab::tracker::hid
