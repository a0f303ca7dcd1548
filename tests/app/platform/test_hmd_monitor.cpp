// chooseHmdMonitor (app/platform/window.hpp): which monitor the demo takes for the Rift's panel, from GLFW's list.
#include <catch2/catch.hpp>
#include <vector>

#include "app/platform/window.hpp"

using riftlab::app::platform::chooseHmdMonitor;
using riftlab::app::platform::MonitorInfo;

namespace {

MonitorInfo monitor(const char* name, int w, int h, int w_mm, int h_mm, bool primary, int x = 0) {
    MonitorInfo m;
    m.name = name;
    m.width_px = w;
    m.height_px = h;
    m.width_mm = w_mm;
    m.height_mm = h_mm;
    m.primary = primary;
    m.x = x;
    return m;
}

}  // namespace

TEST_CASE("the Rift's monitor: the panel's mode, its size when reported, never the primary beside another",
          "[app][platform][monitor]") {
    const double w_mm = 149.76, h_mm = 93.6;
    // The two-monitor X server of the tests: the dummy driver reports 96 dpi sizes, not the panel's.
    std::vector<MonitorInfo> m = {monitor("DUMMY0", 1920, 1080, 508, 285, true),
                                  monitor("DUMMY1", 1280, 800, 338, 211, false, 1920)};
    auto c = chooseHmdMonitor(m, 1280, 800, w_mm, h_mm, "");
    REQUIRE(c);
    CHECK(c->index == 1);
    CHECK(c->line.find("DUMMY1") != std::string::npos);
    CHECK(c->line.find("size differs") != std::string::npos);

    // A 1280x800 laptop screen (primary) and a Rift: the Rift, by its size.
    m = {monitor("eDP-1", 1280, 800, 286, 179, true), monitor("HDMI-1", 1280, 800, 150, 94, false),
         monitor("DP-1", 1280, 800, 0, 0, false)};
    c = chooseHmdMonitor(m, 1280, 800, w_mm, h_mm, "");
    REQUIRE(c);
    CHECK(c->index == 1);
    // Among two non-primary 1280x800 monitors the one whose size matches wins over the first listed.
    m = {monitor("A", 1920, 1080, 500, 280, true), monitor("B", 1280, 800, 338, 211, false),
         monitor("C", 1280, 800, 150, 94, false)};
    c = chooseHmdMonitor(m, 1280, 800, w_mm, h_mm, "");
    REQUIRE(c);
    CHECK(c->index == 2);

    // The primary only when it is the only monitor (a Rift alone, Xvfb at 1280x800).
    m = {monitor("screen", 1280, 800, 0, 0, true)};
    c = chooseHmdMonitor(m, 1280, 800, w_mm, h_mm, "");
    REQUIRE(c);
    CHECK(c->index == 0);
    m = {monitor("main", 1280, 800, 0, 0, true), monitor("side", 1920, 1080, 0, 0, false)};
    c = chooseHmdMonitor(m, 1280, 800, w_mm, h_mm, "");
    REQUIRE(c);
    CHECK(c->index == -1);
    CHECK(c->line.find("none") != std::string::npos);
}

TEST_CASE("option hmd-monitor names the Rift's monitor by name or index, an unknown one is an error listing them",
          "[app][platform][monitor]") {
    const std::vector<MonitorInfo> m = {monitor("DUMMY0", 1920, 1080, 0, 0, true),
                                        monitor("DUMMY1", 1280, 800, 0, 0, false, 1920)};
    auto by_name = chooseHmdMonitor(m, 1280, 800, 149.76, 93.6, "DUMMY0");
    REQUIRE(by_name);
    CHECK(by_name->index == 0);
    auto by_index = chooseHmdMonitor(m, 1280, 800, 149.76, 93.6, "1");
    REQUIRE(by_index);
    CHECK(by_index->index == 1);
    auto bad = chooseHmdMonitor(m, 1280, 800, 149.76, 93.6, "HDMI-9");
    REQUIRE_FALSE(bad);
    CHECK(bad.error().code == riftlab::ErrorCode::kInvalidArgument);
    CHECK(bad.error().message.find("DUMMY1") != std::string::npos);
    CHECK_FALSE(chooseHmdMonitor(m, 1280, 800, 149.76, 93.6, "2"));
}
