#include "tracker/hid/hid_api_real.hpp"

#include <chrono>
#include <thread>

namespace riftlab::tracker::hid {

namespace {

double steadyNowS() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

void steadySleepS(double s) {
    if (s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

void noWake() {}

}  // namespace

const HidApi& realHidApi() {
    static const HidApi api{
        "hidapi-hidraw",
        &::hid_init,
        &::hid_exit,
        &::hid_enumerate,
        &::hid_free_enumeration,
        &::hid_open_path,
        &::hid_close,
        &::hid_read_timeout,
        &::hid_send_feature_report,
        &::hid_get_feature_report,
        &::hid_error,
        &steadyNowS,
        &steadySleepS,
        &noWake,
    };
    return api;
}

}  // namespace riftlab::tracker::hid
