// DemoTwoWindowsGLTest: under Xorg with the dummy driver and two monitors (scripts/x-two-monitors.sh: DUMMY0
// 1920x1080, the primary, and DUMMY1 1280x800 at 1920,0, where a DK1's panel would be), `riftlab demo` opens the
// HMD window full screen on DUMMY1 with only the distorted stereo view and a desktop window with the tuning UI over
// an undistorted mirror of the eyes. Screenshots are read back from each window (--screenshot-dir). Key taps of
// 10 ms (xdotool, through the X server as a keyboard would) while every frame takes 50 ms must all act.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "render/image.hpp"
#include "tests/app/run_command.hpp"
#include "tests/app/screenshot_checks.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

using riftlab::test::Run;

// Runs `script` (sh) under the two-monitor X server with an empty config home.
Run underTwoMonitors(const fs::path& dir, const std::string& script) {
    fs::create_directories(dir / "config");
    const fs::path script_path = dir / "run.sh";
    {
        std::ofstream f(script_path);
        f << "export XDG_CONFIG_HOME='" << (dir / "config").string() << "'\n" << script << "\n";
    }
    const std::string cmd = std::string("'") + RIFTLAB_X_TWO_MONITORS + "' -- sh '" + script_path.string() + "'";
    Run r = riftlab::test::runShell(cmd);
    r.output = "command: " + cmd + "\n" + r.output;
    return r;
}

// Pixels within 3 levels of ImGui's dark style's title bar (active), slider grab and check mark colours. The scene,
// chromatic fringes included, has almost none (0 in a headless --no-ui frame, 1 or 2 in some HMD windows' frames);
// the demo's panels some thousands (about 11000 in a 1280x800 frame).
long imguiStylePixels(const riftlab::render::Image& img) {
    const int colours[3][3] = {{41, 74, 122}, {61, 133, 224}, {66, 150, 250}};
    long n = 0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.pixel(x, y);
            for (const auto& c : colours) {
                if (std::abs(p[0] - c[0]) <= 3 && std::abs(p[1] - c[1]) <= 3 && std::abs(p[2] - c[2]) <= 3) ++n;
            }
        }
    }
    return n;
}

// The scene in both eyes' halves (lower middle: the floor grid, maybe cubes): contrast (grid lines; the head moves
// in real time, so which cubes are in view varies) and brighter than the desktop window's clear colour (luma 20).
std::string sceneInBothEyes(const riftlab::render::Image& img) {
    std::ostringstream why;
    const riftlab::test::RegionStats left = riftlab::test::regionStats(img, 400, 420, 636, 760);
    const riftlab::test::RegionStats right = riftlab::test::regionStats(img, 644, 420, 800, 760);
    if (left.stddev_luma < 15 || left.mean_luma < 30)
        why << "no scene in the left eye (" << left.mean_luma << ", " << left.stddev_luma << ") ";
    if (right.stddev_luma < 15 || right.mean_luma < 30)
        why << "no scene in the right eye (" << right.mean_luma << ", " << right.stddev_luma << ") ";
    return why.str();
}

}  // namespace

TEST_CASE(
    "riftlab demo with the Rift's monitor: the HMD window shows only the stereo view, the desktop window the UI "
    "over an undistorted mirror",
    "[app][demo][window][two]") {
    const fs::path dir = fs::path(RIFTLAB_APP_TEST_OUT_DIR) / "two_windows";
    fs::remove_all(dir);
    const Run r = underTwoMonitors(dir, std::string("'") + RIFTLAB_BIN +
                                            "' demo --source emulator --frames 120 --screenshot-dir '" +
                                            (dir / "shots").string() + "' --out '" + (dir / "out").string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("hmd monitor: #1 DUMMY1"));
    CHECK_THAT(r.output, Contains("output: HMD window full screen on DUMMY1 (1280x800"));
    CHECK_THAT(r.output, Contains("frames=120 "));

    auto hmd = riftlab::render::readPng((dir / "shots" / "hmd.png").string());
    REQUIRE(hmd.ok());
    REQUIRE(hmd->width == 1280);
    REQUIRE(hmd->height == 800);
    // The stereo scene in both eyes and no UI at all.
    CHECK(sceneInBothEyes(*hmd).empty());
    CHECK(imguiStylePixels(*hmd) < 50);  // a few scene pixels may fall on those colours
    // Distorted: the corners outside the lenses are black.
    CHECK(riftlab::test::regionStats(*hmd, 0, 0, 24, 24).mean_luma < 5.0);
    CHECK(riftlab::test::regionStats(*hmd, 1256, 776, 1280, 800).mean_luma < 5.0);

    auto desktop = riftlab::render::readPng((dir / "shots" / "desktop.png").string());
    REQUIRE(desktop.ok());
    REQUIRE(desktop->width == 1280);
    REQUIRE(desktop->height == 800);
    // The mirror's scene between the panels, and the panels (ImGui's colours by the thousand).
    const std::string desktop_why = sceneInBothEyes(*desktop);
    INFO("desktop.png: " << desktop_why);
    CHECK(desktop_why.empty());
    CHECK(imguiStylePixels(*desktop) > 1000);
    // Undistorted: the mirror reaches the window's bottom corners between the panels (no black lens border there).
    CHECK(riftlab::test::regionStats(*desktop, 400, 776, 420, 800).mean_luma > 20.0);
    CHECK(riftlab::test::regionStats(*desktop, 780, 776, 800, 800).mean_luma > 20.0);
}

TEST_CASE("riftlab demo: key taps of 10 ms while frames take 50 ms all act, in either window", "[app][demo][keys]") {
    const fs::path dir = fs::path(RIFTLAB_APP_TEST_OUT_DIR) / "key_taps";
    fs::remove_all(dir);
    // 9 F1, 3 R, 2 H taps with the pointer (X's focus) on the HMD window, 4 F1 and 1 R on the desktop window, then
    // Esc: the demo must quit by itself and count every tap.
    const std::string tap = "keydown $1 sleep 0.01 keyup $1";
    std::ostringstream s;
    s << "tap() { '" << RIFTLAB_XDOTOOL << "' " << tap << "; sleep 0.12; }\n"
      << "'" << RIFTLAB_BIN << "' demo --source sim --frames 0 --min-frame-ms 50 --out '" << (dir / "out").string()
      << "' > '" << (dir / "demo.log").string() << "' 2>&1 & pid=$!\n"
      << "for i in $(seq 1 600); do grep -q 'first frame shown' '" << (dir / "demo.log").string()
      << "' && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done\n"
      << "'" << RIFTLAB_XDOTOOL << "' mousemove 2560 400; sleep 0.3\n"
      << "for i in 1 2 3 4 5 6 7 8 9; do tap F1; done; for i in 1 2 3; do tap r; done; tap h; tap h\n"
      << "'" << RIFTLAB_XDOTOOL << "' mousemove 680 440; sleep 0.3\n"
      << "for i in 1 2 3 4; do tap F1; done; tap r; tap Escape\n"
      << "for i in $(seq 1 100); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done\n"
      << "if kill -0 $pid 2>/dev/null; then echo 'still running 10 s after Esc'; kill $pid; fi\n"
      << "wait $pid; rc=$?; cat '" << (dir / "demo.log").string() << "'; exit $rc\n";
    const Run r = underTwoMonitors(dir, s.str());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, !Contains("still running"));
    CHECK_THAT(r.output, Contains("keys: ui_toggles=13 hud_toggles=2 recentres=4 pause_keys=0"));
    // Frames took 50 ms: far fewer frames than taps' worth of 60 Hz frames would be.
    std::smatch m;
    REQUIRE(std::regex_search(r.output, m, std::regex("frames=([0-9]+) ")));
    CHECK(std::stol(m[1]) < 200);
}
