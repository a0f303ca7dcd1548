// A Dk1Device on an emulated bus, torn down in the right order (reader thread first, then the bus), for the
// end-to-end device tests and the device fault-injection tests.
#pragma once

#include <memory>

#include "tracker/hid/dk1_device.hpp"
#include "tracker/hid/emulated_hid.hpp"

namespace riftlab::test {

struct DeviceRig {
    std::unique_ptr<tracker::hid::EmulatedBus> bus;
    std::unique_ptr<tracker::hid::Dk1Device> device;
    ~DeviceRig() {
        device.reset();  // stops the reader thread before the bus goes
        tracker::hid::EmulatedBus::install(nullptr);
    }
};

}  // namespace riftlab::test
