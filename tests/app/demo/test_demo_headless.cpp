// `riftlab demo` as a user runs it on a machine with no Rift and no display: headless on the simulated head,
// frames and the per-frame CSV written, their place printed; bad config values stop it with exit code 2.
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "render/image.hpp"
#include "tests/app/run_command.hpp"
#include "tests/app/screenshot_checks.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

using riftlab::test::Run;

// Runs riftlab with an empty config home and no display; captures stdout and stderr.
Run run(const std::string& args, const fs::path& home) {
    fs::create_directories(home);
    return riftlab::test::runShell("env -u DISPLAY -u WAYLAND_DISPLAY XDG_CONFIG_HOME='" + home.string() + "' '" +
                                   RIFTLAB_BIN + "' " + args);
}

fs::path outDir(const std::string& name) {
    const fs::path p = fs::path(RIFTLAB_APP_TEST_OUT_DIR) / name;
    fs::remove_all(p);
    return p;
}

}  // namespace

TEST_CASE("riftlab demo without a display runs headless on the simulated head and writes frames and CSV",
          "[app][demo]") {
    const fs::path dir = outDir("headless");
    const Run r = run("demo --frames 8 --png-every 7 --out '" + (dir / "frames").string() + "'", dir / "config");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    // The first line names the source, and why (no Rift).
    CHECK(r.output.rfind("source: no Rift found", 0) == 0);
    CHECK_THAT(r.output, Contains("simulated head"));
    CHECK_THAT(r.output, Contains("output: headless"));
    CHECK_THAT(r.output, Contains("wrote " + (dir / "frames").string() + "/frame_*.png"));
    CHECK_THAT(r.output, Contains("frames.csv"));

    // Frames 0 and 7 (every 7th), and nothing else.
    CHECK(fs::exists(dir / "frames" / "frame_0000.png"));
    CHECK(fs::exists(dir / "frames" / "frame_0007.png"));
    CHECK_FALSE(fs::exists(dir / "frames" / "frame_0001.png"));
    auto img = riftlab::render::readPng((dir / "frames" / "frame_0007.png").string());
    REQUIRE(img.ok());
    const std::string why = riftlab::test::checkDemoFrame(*img, true);
    CHECK(why.empty());
    if (!why.empty()) WARN(why);

    // The CSV: a header and one row per frame; sample age and horizon plausible; the error known for the frames
    // whose target time the run reached.
    std::ifstream csv(dir / "frames" / "frames.csv");
    REQUIRE(csv);
    std::string header;
    std::getline(csv, header);
    CHECK(header.rfind("frame,t_s,newest_sample_t_s,sample_age_ms,horizon_ms", 0) == 0);
    CHECK_THAT(header, Contains("predicted_vs_observed_error_deg"));
    int rows = 0, with_error = 0;
    std::string line;
    while (std::getline(csv, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        std::string item;
        while (std::getline(ss, item, ',')) f.push_back(item);
        if (line.back() == ',') f.push_back("");
        REQUIRE(f.size() == 15);  // ... timewarp, pose_t_s, q_w, q_x, q_y, q_z
        CHECK(std::stoi(f[0]) == rows);
        const double age_ms = std::stod(f[3]), horizon_ms = std::stod(f[4]);
        CHECK(age_ms >= -1e-6);
        CHECK(age_ms < 2.0);  // headless: samples up to the frame's clock, at 1 kHz
        // Photon time: next vsync + scan-out to mid-eye + pixel switch: between 8 and 50 ms after the newest sample.
        CHECK(horizon_ms > 8.0);
        CHECK(horizon_ms < 50.0);
        if (!f[8].empty()) {
            ++with_error;
            CHECK(std::stod(f[8]) >= 0.0);
            CHECK(std::stod(f[8]) < 5.0);  // deg: a working predictor on a looking-around head
        }
        ++rows;
    }
    CHECK(rows == 8);
    CHECK(with_error >= 5);  // the last ~2 frames' targets lie after the run's end
}

TEST_CASE("riftlab demo: config errors name the key and exit with 2; --set and --print-config", "[app][demo]") {
    const fs::path dir = outDir("config");
    fs::create_directories(dir / "config" / "riftlab");
    {
        std::ofstream bad(dir / "config" / "riftlab" / "config.json");
        bad << R"({"predict": {"method": "crystal_ball"}, "neck": {"ipd_m": 0.5}})";
    }
    const Run r = run("demo --frames 1", dir / "config");
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("prediction.kind = crystal_ball"));
    CHECK_THAT(r.output, Contains("one of: none, velocity, acceleration, adaptive"));
    CHECK_THAT(r.output, Contains("neck.ipd_m = 0.5 m is out of range (allowed: 0.04 to 0.09 m)"));

    const Run p = run("demo --config /nonexistent.json --print-config", dir / "none");
    CHECK(p.exit_code == 2);  // an explicit --config must exist
    CHECK_THAT(p.output, Contains("/nonexistent.json"));

    const fs::path cfg = dir / "saved.json";
    const Run s = run("demo --config '" + cfg.string() + "' --set horizon.fixed_ms=25 --save-config", dir / "none");
    CHECK(s.exit_code == 0);
    const Run q = run("demo --config '" + cfg.string() + "' --print-config", dir / "none");
    CHECK(q.exit_code == 0);
    CHECK_THAT(q.output, Contains("horizon.fixed_ms"));
    CHECK_THAT(q.output, Contains("25 ms"));
    CHECK_THAT(q.output, Contains("default 40"));
}

TEST_CASE("the demo's shown orientation at rest, facing away from north, never turns more than 0.1 deg in 100 ms",
          "[app][demo][display]") {
    // Issue 17's acceptance, shortened to 8 s (north is found at about 5 s): frames.csv carries the displayed
    // world_from_head of the newest sample (pose_t_s, q_w..q_z).
    const fs::path dir = outDir("display_rest");
    const fs::path log = dir / "rest.csv";
    const Run sim = run("sim --scenario rest --seconds 8 --start-heading-deg 150 --seed 3 --out '" + log.string() + "'",
                        dir / "config");
    INFO(sim.output);
    REQUIRE(sim.exit_code == 0);
    const Run r = run("demo --headless --replay '" + log.string() + "' --frames 470 --png-every 0 --out '" +
                          (dir / "d").string() + "'",
                      dir / "config");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    std::ifstream csv(dir / "d" / "frames.csv");
    std::string line;
    REQUIRE(std::getline(csv, line));
    REQUIRE_THAT(line, Catch::Matchers::EndsWith("pose_t_s,q_w,q_x,q_y,q_z"));
    std::vector<std::pair<double, Eigen::Quaterniond>> shown;
    while (std::getline(csv, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
        REQUIRE(f.size() == 15);
        shown.emplace_back(std::stod(f[10]),
                           Eigen::Quaterniond(std::stod(f[11]), std::stod(f[12]), std::stod(f[13]), std::stod(f[14])));
    }
    REQUIRE(shown.size() == 470);
    double worst = 0.0;
    for (std::size_t i = 0; i < shown.size(); ++i) {
        if (shown[i].first - shown.front().first < 0.5) continue;
        for (std::size_t j = i + 1; j < shown.size() && shown[j].first - shown[i].first <= 0.1 + 1e-9; ++j) {
            const double d = std::abs(shown[i].second.coeffs().dot(shown[j].second.coeffs()));
            worst = std::max(worst, 2.0 * std::acos(std::min(1.0, d)) * 180.0 / M_PI);
        }
    }
    INFO("largest turn of the shown orientation in 100 ms: " << worst << " deg");
    CHECK(worst < 0.1);
}
