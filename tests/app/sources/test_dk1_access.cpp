// riftlab info's access check (app/sources/dk1_access.hpp) on the emulated hidapi: the DK1's node opens, is refused
// (EACCES: the udev step, naming the installed rule), is busy (EBUSY), or there is no DK1 on the bus.
#include <catch2/catch.hpp>
#include <cerrno>
#include <memory>

#include "app/sources/dk1_access.hpp"
#include "tracker/hid/dk1_device.hpp"
#include "tracker/hid/emulated_hid.hpp"

using namespace riftlab;
using namespace riftlab::app;
using tracker::hid::EmulatedBus;

namespace {

class Still : public tracker::sim::SampleGenerator {
public:
    tracker::ImuSample next() override {
        tracker::ImuSample s;
        s.t_s = static_cast<double>(++i_) * 1e-3;
        s.accel_imu = Eigen::Vector3d(0.0, 9.81, 0.0);
        s.mag_imu = Eigen::Vector3d(0.05, -0.4, -0.2);
        return s;
    }
    double periodS() const override { return 1e-3; }

private:
    long i_ = 0;
};

struct Installed {
    explicit Installed(EmulatedBus* bus) { EmulatedBus::install(bus); }
    ~Installed() { EmulatedBus::install(nullptr); }
};

}  // namespace

TEST_CASE("the DK1's hidraw node: opens, permission denied, busy, none", "[app][dk1_access]") {
    auto bus = std::make_unique<EmulatedBus>(std::make_unique<Still>());
    Installed installed(bus.get());
    const auto& api = tracker::hid::emulatedHidApi();

    std::vector<Dk1Node> nodes = probeDk1Nodes(api);
    REQUIRE(nodes.size() == 1);
    CHECK(nodes[0].path == "emulated:dk1");
    CHECK(nodes[0].oculus);
    CHECK(nodes[0].access == NodeAccess::kOpens);
    CHECK_THAT(describeDk1Nodes(nodes, "emulated"),
               Catch::Contains("hidraw node:        emulated:dk1 (Oculus VR, Inc.") && Catch::Contains("opens"));

    bus->setOpenFailure(EACCES);
    nodes = probeDk1Nodes(api);
    REQUIRE(nodes.size() == 1);
    CHECK(nodes[0].access == NodeAccess::kPermissionDenied);
    const std::string denied = describeDk1Nodes(nodes, "emulated");
    CHECK_THAT(denied, Catch::Contains("permission denied") && Catch::Contains(udevRuleName()) &&
                           Catch::Contains("udevadm control --reload-rules") && Catch::Contains("plugdev") &&
                           Catch::Contains("Fedora"));

    bus->setOpenFailure(EBUSY);
    nodes = probeDk1Nodes(api);
    REQUIRE(nodes.size() == 1);
    CHECK(nodes[0].access == NodeAccess::kBusy);
    CHECK_THAT(describeDk1Nodes(nodes, "emulated"),
               Catch::Contains(": busy") && Catch::Contains("another program holds it"));

    bus->setOpenFailure(0);
    bus->unplug();
    nodes = probeDk1Nodes(api);
    CHECK(nodes.empty());
    CHECK_THAT(describeDk1Nodes(nodes, "emulated"),
               Catch::StartsWith("hidraw node:        none: no DK1 on the USB bus") && Catch::Contains("lsusb"));
}

TEST_CASE("the udev rule is numbered before systemd's 73-seat-late.rules, where uaccess is applied",
          "[app][dk1_access]") {
    const std::string name = udevRuleName();
    CHECK(name.size() > 3);
    CHECK(name < std::string("73-seat-late.rules"));  // udev sorts rule files by name (C locale)
    CHECK(name.substr(name.size() - 6) == ".rules");
}

TEST_CASE("a permission error of the device code carries the app's udev help", "[app][dk1_access]") {
    Error e{ErrorCode::kPermissionDenied,
            "Permission denied opening the DK1 at /dev/hidraw9 (x).\n" + tracker::hid::udevHelp()};
    const Error out = withUdevAccessHelp(e);
    CHECK_THAT(out.message, Catch::StartsWith("Permission denied opening the DK1 at /dev/hidraw9 (x).\n"));
    CHECK_THAT(out.message, Catch::Contains(udevRuleName()) && Catch::EndsWith(udevAccessHelp()));
    const Error busy = withUdevAccessHelp(Error{ErrorCode::kBusy, "busy"});
    CHECK(busy.message == "busy");
}
