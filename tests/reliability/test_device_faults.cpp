// Fault injection through the whole device path: Dk1Device (reader thread, keep-alive, stall detection) on the
// emulated bus with the DK1 firmware emulator. A stall of the interrupt endpoint longer than the firmware's 10 s
// keep-alive window: the firmware must never stop streaming (riftlab's keep-alives arrive), the stall is detected
// and counted, the samples resume, and the tracker fed from the device stays finite and unit-length.
#include <catch2/catch.hpp>
#include <memory>
#include <vector>

#include "tests/reliability/reliability_support.hpp"
#include "tests/tracker/dk1/device_rig.hpp"
#include "tests/tracker/dk1/test_generators.hpp"
#include "tracker/hid/dk1_device.hpp"
#include "tracker/hid/emulated_hid.hpp"
#include "tracker/tracker.hpp"

namespace {

using namespace riftlab::tracker;
using namespace riftlab::tracker::hid;

using Rig = riftlab::test::DeviceRig;

}  // namespace

TEST_CASE("device fault: a stall longer than the keep-alive window is survived and counted",
          "[reliability][device][threads]") {
    Rig rig;
    rig.bus =
        std::make_unique<EmulatedBus>(std::make_unique<riftlab::test::SmoothRotationGenerator>(), EmulatedBusParams{});
    EmulatedBus::install(rig.bus.get());
    DeviceParams dp;
    dp.host_epoch_s = 0.0;
    auto dev = Dk1Device::open(emulatedHidApi(), dp);
    REQUIRE(dev.ok());
    rig.device = std::move(dev.value());
    rig.device->start();

    Tracker tracker;
    std::vector<riftlab::tracker::dk1::Dk1Sample> batch;
    double last_t = -1e300;
    long not_increasing = 0, after_stall = 0;
    const double stall_at = 1.0, stall_s = 12.0, end = 16.0;  // 12 s > the 10 s firmware keep-alive window
    for (double t = 0.01; t <= end + 1e-9; t += 0.01) {
        if (std::abs(t - stall_at) < 0.005) rig.bus->stall(stall_s);
        rig.bus->advanceTo(t);
        batch.clear();
        rig.device->drain(batch);
        for (const auto& s : batch) {
            if (!(s.sample.t_s > last_t)) ++not_increasing;
            last_t = s.sample.t_s;
            if (s.sample.t_s > stall_at + stall_s + 0.5) ++after_stall;
            tracker.addSample(s.sample);
        }
    }
    const DeviceCounters c = rig.device->counters();
    INFO("stalls " << c.stalls << " lost " << c.lost_samples << " samples " << c.samples << " keep-alives "
                   << c.keepalives_sent << " firmware keep-alive stops "
                   << rig.bus->firmwareCounters().keepalive_stops);
    CHECK(rig.bus->firmwareCounters().keepalive_stops == 0);  // riftlab's keep-alives kept the firmware streaming
    CHECK(c.keepalives_sent >= 4);                            // every 3 s over 16 s
    CHECK(c.stalls >= 1);                                     // the silence was noticed
    CHECK(c.unplugs == 0);
    CHECK(c.lost_samples >= 11700);  // the 12 s of ticks the stall swallowed, counted
    CHECK(c.lost_samples <= 12000);
    CHECK(after_stall > 2000);  // about 2.5 s of 1 kHz samples after the stall
    CHECK(not_increasing == 0);
    CHECK(riftlab::test::isFiniteUnit(tracker.fusion().worldFromImu()));
    CHECK(tracker.diagnostics().fusion.rejected_samples == 0);
    rig.device->stop();
}
