// The HidApi table bound to the system libhidapi-hidraw (target riftlab_hid_real) and the steady clock.
#pragma once

#include "tracker/hid/hid_api.hpp"

namespace riftlab::tracker::hid {

const HidApi& realHidApi();

}  // namespace riftlab::tracker::hid
