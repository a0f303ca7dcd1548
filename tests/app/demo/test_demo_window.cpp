// DemoWindowGLTest: under Xvfb (a real X server, GLX on llvmpipe) `riftlab demo` opens a window and runs with the UI
// visible; a screenshot taken from outside the program (imagemagick `import -window root`) must show the stereo
// scene in both eyes and the two overlay windows. The Xvfb screen is 1280x800, so the demo also takes the
// "full screen on a 1280x800 monitor" path a Rift would.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/image.hpp"
#include "tests/app/screenshot_checks.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("riftlab demo under Xvfb: a real window with the stereo scene and the panels", "[app][demo][window]") {
    const fs::path dir = fs::path(RIFTLAB_APP_TEST_OUT_DIR) / "window";
    fs::remove_all(dir);
    fs::create_directories(dir / "config");
    const fs::path log = dir / "demo.log", shot = dir / "screenshot.png";
    // Start the demo (unbounded frames), wait for its first frame, let it run 2 s more (dozens of frames even on a
    // loaded llvmpipe), take the screenshot of the root window, then stop the demo by its pid.
    std::ostringstream script;
    script << "XDG_CONFIG_HOME='" << (dir / "config").string() << "' '" << RIFTLAB_BIN
           << "' demo --source sim --frames 0 > '" << log.string() << "' 2>&1 & pid=$!; "
           << "for i in $(seq 1 600); do grep -q 'first frame shown' '" << log.string()
           << "' && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done; sleep 2; "
           << "'" << RIFTLAB_IMPORT << "' -window root '" << shot.string() << "'; rc=$?; "
           << "kill $pid 2>/dev/null; wait $pid 2>/dev/null; exit $rc";
    const fs::path script_path = dir / "run.sh";
    {
        std::ofstream f(script_path);
        f << script.str() << "\n";
    }
    const std::string cmd =
        std::string("'") + RIFTLAB_XVFB_RUN + "' -a -s '-screen 0 1280x800x24' sh '" + script_path.string() + "'";
    const int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream out;
    out << in.rdbuf();
    INFO("command: " << cmd << "\noutput:\n" << out.str());
    REQUIRE(rc == 0);
    CHECK_THAT(out.str(), Contains("source: simulated head"));
    CHECK_THAT(out.str(), Contains("output: full screen on"));  // the 1280x800 Xvfb screen, as a Rift would be
    CHECK_THAT(out.str(), Contains("window: first frame shown"));
    auto img = riftlab::render::readPng(shot.string());
    REQUIRE(img.ok());
    const std::string why = riftlab::test::checkDemoFrame(*img, true);
    INFO(why);
    CHECK(why.empty());
}
