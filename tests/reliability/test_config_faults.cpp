// Fault injection through damaged config files: wrong JSON types for every kind of parameter, out-of-range and
// non-finite values, unknown keys, broken syntax, a file that is not JSON at all. The exact outcome: a kParse
// (syntax) or kInvalidArgument (content) error naming the file and every bad key, and nothing half-applied.
#include <catch2/catch.hpp>
#include <string>

#include "app/config/config.hpp"
#include "tests/reliability/reliability_support.hpp"

namespace {

using riftlab::ErrorCode;
using riftlab::app::parseConfig;

}  // namespace

TEST_CASE("config fault: a wrong JSON type for each parameter type is an error naming the key",
          "[reliability][config]") {
    struct Case {
        const char* json;
        const char* key;
    };
    const Case cases[] = {
        {R"({"fusion": {"mag_enabled": "yes"}})", "fusion.mag_enabled"},                // bool given a string
        {R"({"fusion": {"mag_enabled": 1}})", "fusion.mag_enabled"},                    // bool given a number
        {R"({"app": {"headless_frames": 2.5}})", "app.headless_frames"},                // int given a fraction
        {R"({"app": {"headless_frames": "120"}})", "app.headless_frames"},              // int given a string
        {R"({"app": {"frame_rate_hz": [60]}})", "app.frame_rate_hz"},                   // double given an array
        {R"({"app": {"frame_rate_hz": null}})", "app.frame_rate_hz"},                   // double given null
        {R"({"app": {"sim_scenario": 3}})", "app.sim_scenario"},                        // string given a number
        {R"({"mag_calibration": {"offset": "0,0,0"}})", "mag_calibration.offset"},      // array given a string
        {R"({"mag_calibration": {"offset": [0, "x", 0]}})", "mag_calibration.offset"},  // array with a string
        {R"({"mag_calibration": {"offset": [0, 0]}})", "mag_calibration.offset"},       // array too short
    };
    for (const Case& c : cases) {
        INFO(c.json);
        auto r = parseConfig(c.json, "bad.json");
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().code == ErrorCode::kInvalidArgument);
        CHECK_THAT(r.error().message, Catch::StartsWith("bad.json: ") && Catch::Contains(c.key));
    }
}

TEST_CASE("config fault: every problem is reported at once, one per line", "[reliability][config]") {
    auto r = parseConfig(R"({"fusion": {"mag_enabled": "on"}, "app": {"frame_rate_hz": "fast", "nope": 1}})", "c.json");
    REQUIRE_FALSE(r.ok());
    const std::string& m = r.error().message;
    CHECK_THAT(m, Catch::Contains("fusion.mag_enabled") && Catch::Contains("app.frame_rate_hz") &&
                      Catch::Contains("app.nope"));
    CHECK(std::count(m.begin(), m.end(), '\n') == 2);
}

TEST_CASE("config fault: section of the wrong type, top level not an object", "[reliability][config]") {
    for (const char* j : {R"({"fusion": true})", R"({"app": [1, 2]})"}) {
        auto r = parseConfig(j, "s.json");
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("must be an object"));
    }
    for (const char* j : {"[]", "42", "\"text\"", "null"}) {
        auto r = parseConfig(j, "t.json");
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().code == ErrorCode::kParse);
        CHECK_THAT(r.error().message, Catch::Contains("top level must be an object"));
    }
}

TEST_CASE("config fault: broken JSON gives line and column", "[reliability][config]") {
    auto r = parseConfig("{\n  \"app\": {\n    \"ui_visible\": tru\n  }\n}\n", "broken.json");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::kParse);
    CHECK_THAT(r.error().message, Catch::StartsWith("broken.json:3:") && Catch::Contains("not valid JSON"));
    for (const char* j :
         {"", "{", "{\"app\": {\"ui_visible\": true}", "\xff\xfe", "{\"app\": {\"sim_scenario\": \"\xc3\x28\"}}"}) {
        INFO(j);
        auto e = parseConfig(j, "x.json");
        REQUIRE_FALSE(e.ok());
        CHECK(e.error().code == ErrorCode::kParse);
    }
}

TEST_CASE("config fault: non-finite and huge numbers are rejected", "[reliability][config]") {
    // JSON has no NaN or infinity; 1e999 does not fit a double: a parse error (it was an uncaught exception of
    // nlohmann's out_of_range.406 before: found by fuzz_config, corpus file out_of_range.json).
    for (const char* j : {R"({"app": {"frame_rate_hz": 1e999}})", R"({"app": {"plot_window_s": -1e999}})"}) {
        INFO(j);
        auto r = parseConfig(j, "n.json");
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().code == ErrorCode::kParse);
        CHECK_THAT(r.error().message, Catch::StartsWith("n.json: ") && Catch::Contains("overflow"));
    }
    for (const char* j : {R"({"app": {"headless_frames": 1e30}})", R"({"app": {"window_width_px": -1}})"}) {
        INFO(j);
        auto r = parseConfig(j, "n.json");
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().code == ErrorCode::kInvalidArgument);
    }
}

TEST_CASE("config fault: a damaged file on disk is an error naming the path; a good one loads",
          "[reliability][config]") {
    riftlab::test::TempFile f("config.json");
    f.write(R"({"fusion": {"mag_enabled": 0}})");
    auto bad = riftlab::app::loadConfig(f.path(), false);
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error().message, Catch::Contains(f.path()) && Catch::Contains("fusion.mag_enabled"));
    f.write(R"({"fusion": {"mag_enabled": false}})");
    auto good = riftlab::app::loadConfig(f.path(), false);
    REQUIRE(good.ok());
    CHECK_FALSE(good->fusion.mag_enabled);
}
