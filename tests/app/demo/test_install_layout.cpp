// Run-time data lookup (render/data_dir.hpp: RIFTLAB_DATA_DIR, else <exe>/../share/riftlab) and the demo's output
// folder (app/demo/demo_output.hpp: a fresh folder per run, an earlier run's frames removed, others' files refused).
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/demo/demo_output.hpp"
#include "render/data_dir.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// A fresh, empty folder under the system temp dir, removed when the test ends.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name) {
        path =
            fs::temp_directory_path() / ("riftlab_install_test_" + name + "_" +
                                         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

void touch(const fs::path& p, const std::string& text = "x") {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
}

// An installed-looking tree: prefix/bin/riftlab and prefix/share/riftlab/{shaders/scene.vert,assets/scene.txt}.
void makeInstalledTree(const fs::path& prefix) {
    touch(prefix / "bin" / "riftlab");
    touch(prefix / "share" / "riftlab" / "shaders" / "scene.vert");
    touch(prefix / "share" / "riftlab" / "assets" / "scene.txt");
}

}  // namespace

TEST_CASE("Data dir: next to the executable, ../share/riftlab", "[install][unit]") {
    TempDir t("exe");
    makeInstalledTree(t.path);
    auto d = riftlab::render::locateDataDir(nullptr, t.path / "bin" / "riftlab");
    REQUIRE(d.ok());
    CHECK(d->root == (t.path / "share" / "riftlab").lexically_normal());
    CHECK(d->found_by == "next to the executable");
    CHECK(d->shaders() == d->root / "shaders");
    // An empty RIFTLAB_DATA_DIR counts as unset.
    CHECK(riftlab::render::locateDataDir("", t.path / "bin" / "riftlab").ok());
}

TEST_CASE("Data dir: RIFTLAB_DATA_DIR overrides, and only it is tried", "[install][unit]") {
    TempDir t("env");
    makeInstalledTree(t.path / "installed");
    const fs::path exe = t.path / "installed" / "bin" / "riftlab";
    touch(t.path / "mine" / "shaders" / "scene.vert");
    touch(t.path / "mine" / "assets" / "scene.txt");
    const std::string mine = (t.path / "mine").string();
    auto d = riftlab::render::locateDataDir(mine.c_str(), exe);
    REQUIRE(d.ok());
    CHECK(d->root == t.path / "mine");
    CHECK(d->found_by == "RIFTLAB_DATA_DIR");

    // Set but unusable: an error naming it, no silent fall-back to the installed tree.
    const std::string missing = (t.path / "nowhere").string();
    auto e = riftlab::render::locateDataDir(missing.c_str(), exe);
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().code == riftlab::ErrorCode::kNotFound);
    CHECK_THAT(e.error().message, Contains("RIFTLAB_DATA_DIR=" + missing) && Contains("no such folder"));
    // Half a data dir: says which file is missing.
    fs::remove(t.path / "mine" / "assets" / "scene.txt");
    auto half = riftlab::render::locateDataDir(mine.c_str(), exe);
    REQUIRE_FALSE(half.ok());
    CHECK_THAT(half.error().message, Contains("no assets/scene.txt"));
    CHECK_THAT(half.error().message, !Contains("no shaders/scene.vert"));
}

TEST_CASE("Data dir: nothing found names the folder tried and the executable", "[install][unit]") {
    TempDir t("none");
    touch(t.path / "bin" / "riftlab");
    auto e = riftlab::render::locateDataDir(nullptr, t.path / "bin" / "riftlab");
    REQUIRE_FALSE(e.ok());
    const std::string tried = (t.path / "share" / "riftlab").lexically_normal().string();
    CHECK_THAT(e.error().message, Contains("tried " + tried + " (no such folder"));
    CHECK_THAT(e.error().message, Contains((t.path / "bin" / "riftlab").string()));
    CHECK_THAT(e.error().message, Contains("RIFTLAB_DATA_DIR"));
}

TEST_CASE("Data dir: this test executable finds the build tree's share/riftlab (links to the checkout)",
          "[install][unit]") {
    auto d = riftlab::render::locateDataDir(nullptr, fs::read_symlink("/proc/self/exe"));
    REQUIRE(d.ok());
    CHECK(fs::equivalent(d->shaders(), fs::path(RIFTLAB_SOURCE_DIR) / "shaders"));
    CHECK(fs::equivalent(d->assets(), fs::path(RIFTLAB_SOURCE_DIR) / "assets"));
}

TEST_CASE("Demo output: a new riftlab-demo/<date>-<time>-XXXXXX folder per run", "[install][unit]") {
    TempDir t("default");
    const fs::path old_cwd = fs::current_path();
    fs::current_path(t.path);
    const auto now = std::chrono::system_clock::now();
    const std::string a = riftlab::app::defaultDemoOutDir(now);
    CHECK(fs::path(a).parent_path() == "riftlab-demo");
    CHECK(fs::path(a).filename().string().size() == std::string("20260101-120000-XXXXXX").size());
    REQUIRE(riftlab::app::prepareDemoOutDir(a).ok());
    // The same second: another random suffix (issue 27 item 12), never the same folder, never a guessable one.
    const std::string b = riftlab::app::defaultDemoOutDir(now);
    CHECK(b != a);
    CHECK(b.substr(0, b.size() - 6) == a.substr(0, a.size() - 6));
    fs::current_path(old_cwd);
}

TEST_CASE("Demo output: a reused folder loses the earlier run's frames, keeps other files", "[install][unit]") {
    TempDir t("reuse");
    const fs::path dir = t.path / "out";
    auto first = riftlab::app::prepareDemoOutDir(dir.string());
    REQUIRE(first.ok());
    CHECK(*first == 0);
    CHECK(fs::exists(dir / riftlab::app::kDemoOutMarker));
    for (const char* f : {"frame_0000.png", "frame_0001.png", "frame_12345.png"}) touch(dir / f);
    touch(dir / "frames.csv", "frame,t_s,newest_sample_t_s,sample_age_ms\n");
    touch(dir / "notes.txt");
    touch(dir / "frame_x.png");
    auto second = riftlab::app::prepareDemoOutDir(dir.string());
    REQUIRE(second.ok());
    CHECK(*second == 3);
    CHECK_FALSE(fs::exists(dir / "frame_0000.png"));
    CHECK_FALSE(fs::exists(dir / "frame_12345.png"));
    CHECK_FALSE(fs::exists(dir / "frames.csv"));
    CHECK(fs::exists(dir / "notes.txt"));
    CHECK(fs::exists(dir / "frame_x.png"));  // not a name the demo writes
}

TEST_CASE("Demo output: frames in a folder riftlab did not mark are refused, not deleted", "[install][unit]") {
    TempDir t("foreign");
    touch(t.path / "frame_0000.png");
    auto r = riftlab::app::prepareDemoOutDir(t.path.string());
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == riftlab::ErrorCode::kInvalidArgument);
    CHECK_THAT(r.error().message, Contains(t.path.string()) && Contains("did not write"));
    CHECK(fs::exists(t.path / "frame_0000.png"));
    // A riftlab frames.csv (written at the end of a run) marks it as riftlab's too.
    touch(t.path / "frames.csv", "frame,t_s,newest_sample_t_s,sample_age_ms\n");
    auto ok = riftlab::app::prepareDemoOutDir(t.path.string());
    REQUIRE(ok.ok());
    CHECK(*ok == 1);
}
