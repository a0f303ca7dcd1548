// The hidapi functions the DK1 device code uses, as a table of pointers with hidapi's exact signatures, plus the host
// clock the device thread runs on. Two tables exist: realHidApi() (tracker/hid/hid_api_real.cpp, bound to
// libhidapi-hidraw, target riftlab_hid_real) and emulatedHidApi() (tracker/hid/emulated_hid.hpp, target
// riftlab_hid_emu, backed by the DK1 firmware emulator). The device code only ever calls through a table, so the
// same code path runs against a real Rift, in the app's --source emulator, and in CI. Times in s.
#pragma once

#include <hidapi.h>

namespace riftlab::tracker::hid {

struct HidApi {
    const char* name;  // "hidapi-hidraw" or "emulated"
    decltype(&::hid_init) init;
    decltype(&::hid_exit) exit;
    decltype(&::hid_enumerate) enumerate;
    decltype(&::hid_free_enumeration) free_enumeration;
    decltype(&::hid_open_path) open_path;
    decltype(&::hid_close) close;
    decltype(&::hid_read_timeout) read_timeout;
    decltype(&::hid_send_feature_report) send_feature_report;
    decltype(&::hid_get_feature_report) get_feature_report;
    decltype(&::hid_error) error;
    // Host clock: monotonic seconds, and a sleep on the same clock (the emulator's clock in tests, so the device
    // thread's timers run as fast as the test drives it). Thread-safe.
    double (*now_s)();
    void (*sleep_s)(double seconds);
    // Makes the device thread's blocking read or sleep return now (stop() calls it after raising its stop flag);
    // sticky until the next hid_open_path. A no-op for the real hidapi, whose reads time out on their own.
    void (*wake)();
};

}  // namespace riftlab::tracker::hid
