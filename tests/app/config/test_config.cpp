// Config file: round trip of every parameter through JSON and the file, the defaults, and each validation error
// (syntax with line and column, top level, version, unknown section, unknown key, wrong type, not an integer, out
// of range, non-finite, bad choice, array length and element), all named with key, value and allowed range.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "app/config/config.hpp"

using namespace riftlab;
using namespace riftlab::app;
using Catch::Matchers::Contains;

namespace {

// A value different from the default and inside the allowed range, for each type.
ParamValue otherValue(const ParamDescriptor& d, const AppConfig& defaults) {
    const ParamValue def = d.get(defaults);
    switch (d.type) {
        case ParamType::kBool:
            return !std::get<bool>(def);
        case ParamType::kInt: {
            const auto v = std::get<std::int64_t>(def);
            return v + 1 <= static_cast<std::int64_t>(d.max) ? v + 1 : v - 1;
        }
        case ParamType::kDouble: {
            const double v = std::get<double>(def);
            const double mid = 0.5 * (d.min + d.max);
            return v != mid ? mid : 0.25 * d.min + 0.75 * d.max;
        }
        case ParamType::kChoice: {
            const auto& v = std::get<std::string>(def);
            return d.choices[0] != v ? d.choices[0] : d.choices[1];
        }
        case ParamType::kString:
            return std::get<std::string>(def) + "_x";
        case ParamType::kDoubleArray: {
            std::vector<double> a(d.size);
            for (std::size_t i = 0; i < d.size; ++i) a[i] = d.min + (d.max - d.min) * (0.1 + 0.05 * double(i));
            return a;
        }
    }
    return def;
}

std::string errorOf(std::string_view text) {
    auto r = parseConfig(text, "test.json");
    REQUIRE_FALSE(r.ok());
    return r.error().message;
}

std::filesystem::path tempDir(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("riftlab_test_config_" + name);
    std::filesystem::remove_all(p);
    return p;
}

}  // namespace

TEST_CASE("descriptor table: unique keys, sections, descriptions, defaults inside their ranges", "[app][config]") {
    const AppConfig defaults;
    std::set<std::string> keys;
    REQUIRE(paramDescriptors().size() >= 10);
    for (const ParamDescriptor& d : paramDescriptors()) {
        INFO(d.key);
        CHECK(keys.insert(d.key).second);
        CHECK(d.key.find('.') != std::string::npos);
        CHECK_FALSE(d.description.empty());
        CHECK(findParam(d.key) == &d);
        // The default must pass its own validation: a table whose default is out of range is a bug.
        CHECK(validateValue(d, d.get(defaults)).ok());
        if (d.type == ParamType::kChoice) CHECK(d.choices.size() >= 2);
        if (d.type == ParamType::kInt || d.type == ParamType::kDouble) CHECK(d.min < d.max);
    }
}

TEST_CASE("every parameter round-trips through JSON text and a file", "[app][config]") {
    const AppConfig defaults;
    AppConfig changed;
    for (const ParamDescriptor& d : paramDescriptors()) d.set(changed, otherValue(d, defaults));
    for (const ParamDescriptor& d : paramDescriptors()) {
        INFO(d.key);
        REQUIRE(formatValue(d.get(changed)) != formatValue(d.get(defaults)));
    }
    const std::string text = serializeConfig(changed);
    auto parsed = parseConfig(text, "roundtrip");
    REQUIRE(parsed.ok());
    for (const ParamDescriptor& d : paramDescriptors()) {
        INFO(d.key);
        CHECK(formatValue(d.get(*parsed)) == formatValue(d.get(changed)));
    }

    const auto dir = tempDir("roundtrip");
    const std::string path = (dir / "sub" / "config.json").string();
    REQUIRE(saveConfig(path, changed).ok());
    CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
    auto loaded = loadConfig(path, false);
    REQUIRE(loaded.ok());
    CHECK(serializeConfig(*loaded) == text);
    std::filesystem::remove_all(dir);
}

TEST_CASE("missing keys keep their defaults; an empty object is the default config", "[app][config]") {
    auto r = parseConfig(R"({"app": {"frame_rate_hz": 30}})", "partial");
    REQUIRE(r.ok());
    CHECK(r->app.frame_rate_hz == 30.0);
    CHECK(serializeConfig(*parseConfig("{}")) == serializeConfig(AppConfig{}));
    CHECK(r->app.headless_frames == AppConfig{}.app.headless_frames);
}

TEST_CASE("validation errors name the key, the bad value and the allowed range", "[app][config]") {
    SECTION("JSON syntax error gives line and column") {
        const std::string msg = errorOf("{\n  \"app\": {\n    \"frame_rate_hz\": 30,,\n  }\n}");
        CHECK_THAT(msg, Contains("test.json:3:"));
        CHECK_THAT(msg, Contains("not valid JSON"));
    }
    SECTION("top level must be an object") { CHECK_THAT(errorOf("[1, 2]"), Contains("top level must be an object")); }
    SECTION("version") { CHECK_THAT(errorOf(R"({"version": 7})"), Contains("version must be 1")); }
    SECTION("unknown section") { CHECK_THAT(errorOf(R"({"ap": {}})"), Contains("unknown section 'ap'")); }
    SECTION("section not an object") {
        CHECK_THAT(errorOf(R"({"app": 3})"), Contains("section 'app' must be an object"));
    }
    SECTION("unknown key with a suggestion") {
        const std::string msg = errorOf(R"({"app": {"frame_rate_hx": 30}})");
        CHECK_THAT(msg, Contains("unknown key 'app.frame_rate_hx'"));
        CHECK_THAT(msg, Contains("did you mean 'app.frame_rate_hz'"));
    }
    SECTION("wrong type") {
        const std::string msg = errorOf(R"({"app": {"frame_rate_hz": "fast"}})");
        CHECK_THAT(msg, Contains("app.frame_rate_hz must be a number"));
        CHECK_THAT(msg, Contains("\"fast\""));
        CHECK_THAT(errorOf(R"({"app": {"ui_visible": 1}})"), Contains("app.ui_visible must be true or false"));
    }
    SECTION("integer expected") {
        const std::string msg = errorOf(R"({"app": {"headless_frames": 2.5}})");
        CHECK_THAT(msg, Contains("app.headless_frames = 2.5"));
        CHECK_THAT(msg, Contains("not an integer"));
    }
    SECTION("out of range, with unit and range") {
        const std::string msg = errorOf(R"({"app": {"frame_rate_hz": 5000}})");
        CHECK_THAT(msg, Contains("test.json: app.frame_rate_hz = 5000 Hz is out of range (allowed: 1 to 1000 Hz)"));
        CHECK_THAT(errorOf(R"({"app": {"headless_frames": 0}})"), Contains("out of range"));
    }
    SECTION("array length and element") {
        CHECK_THAT(errorOf(R"({"mag_calibration": {"offset": [1, 2]}})"), Contains("has 2 numbers, needs 3"));
        CHECK_THAT(errorOf(R"({"mag_calibration": {"offset": [0, 99, 0]}})"), Contains("element 1 = 99 out of range"));
        CHECK_THAT(errorOf(R"({"mag_calibration": {"offset": [0, "a", 0]}})"), Contains("must be an array of numbers"));
    }
    SECTION("all problems at once, one per line") {
        const std::string msg = errorOf(R"({"app": {"frame_rate_hz": -1, "nope": 1}, "zzz": {}})");
        CHECK(std::count(msg.begin(), msg.end(), '\n') == 2);
    }
}

TEST_CASE("choice parameters reject unknown names and list the choices", "[app][config]") {
    const ParamDescriptor* choice = nullptr;
    for (const ParamDescriptor& d : paramDescriptors()) {
        if (d.type == ParamType::kChoice) choice = &d;
    }
    if (!choice) {
        // Until a params struct with an enum lands, test the validator on a descriptor of our own.
        static ParamDescriptor d{"test.method", ParamType::kChoice, "", 0, 0, {"none", "velocity"}, 0, "test", {}, {}};
        choice = &d;
    }
    auto r = validateValue(*choice, std::string("bogus"));
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Contains("bogus"));
    CHECK_THAT(r.error().message, Contains("one of: " + choice->choices[0]));
    CHECK(validateValue(*choice, choice->choices.back()).ok());
}

TEST_CASE("non-finite numbers are rejected", "[app][config]") {
    const ParamDescriptor* d = findParam("app.frame_rate_hz");
    REQUIRE(d);
    CHECK_FALSE(validateValue(*d, std::numeric_limits<double>::quiet_NaN()).ok());
    CHECK_FALSE(validateValue(*d, std::numeric_limits<double>::infinity()).ok());
}

TEST_CASE("set KEY=VALUE (the --set option) parses by the parameter's type", "[app][config]") {
    AppConfig c;
    REQUIRE(setFromText(c, "app.frame_rate_hz=75").ok());
    CHECK(c.app.frame_rate_hz == 75.0);
    REQUIRE(setFromText(c, "app.ui_visible=false").ok());
    CHECK_FALSE(c.app.ui_visible);
    REQUIRE(setFromText(c, "mag_calibration.offset=0.1,-0.2,0.3").ok());
    CHECK(c.mag_calibration.offset == std::vector<double>{0.1, -0.2, 0.3});
    REQUIRE(setFromText(c, "app.sim_scenario=nodding").ok());
    CHECK(c.app.sim_scenario == "nodding");
    CHECK_THAT(setFromText(c, "app.frame_rate_hz").error().message, Contains("KEY=VALUE"));
    CHECK_THAT(setFromText(c, "app.frame_rate_hz=abc").error().message, Contains("is not a number"));
    CHECK_THAT(setFromText(c, "app.frame_rate_hz=0").error().message, Contains("out of range"));
    CHECK_THAT(setFromText(c, "app.framerate=1").error().message, Contains("unknown key"));
    CHECK(c.app.frame_rate_hz == 75.0);  // failed sets change nothing
}

TEST_CASE("config path: XDG_CONFIG_HOME, else HOME/.config; missing files", "[app][config]") {
    const char* old_xdg = std::getenv("XDG_CONFIG_HOME");
    const std::string saved = old_xdg ? old_xdg : "";
    ::setenv("XDG_CONFIG_HOME", "/tmp/xdg_test", 1);
    CHECK(defaultConfigPath() == "/tmp/xdg_test/riftlab/config.json");
    ::unsetenv("XDG_CONFIG_HOME");
    ::setenv("HOME", "/tmp/home_test", 1);
    CHECK(defaultConfigPath() == "/tmp/home_test/.config/riftlab/config.json");
    if (old_xdg) ::setenv("XDG_CONFIG_HOME", saved.c_str(), 1);

    CHECK(loadConfig("/nonexistent/riftlab.json", true).ok());
    auto r = loadConfig("/nonexistent/riftlab.json", false);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::kNotFound);
    CHECK_THAT(r.error().message, Contains("/nonexistent/riftlab.json"));
}

TEST_CASE("the table lists every key with default and range", "[app][config]") {
    AppConfig c;
    c.app.frame_rate_hz = 30;
    const std::string text = formatConfigTable(c, false);
    const std::string md = formatConfigTable(c, true);
    for (const ParamDescriptor& d : paramDescriptors()) {
        INFO(d.key);
        CHECK_THAT(text, Contains(d.key));
        CHECK_THAT(md, Contains("`" + d.key + "`"));
    }
    CHECK_THAT(text, Contains("default 60"));  // the changed value shows its default
}

TEST_CASE("limits off by default read 0 and take 0 for off; the clipping planes are checked together",
          "[app][config]") {
    const AppConfig defaults;
    REQUIRE(std::isinf(defaults.fusion.accel_reject_norm_rel));
    const ParamDescriptor* norm = findParam("fusion.accel_reject_norm_rel");
    REQUIRE(norm != nullptr);
    CHECK(std::get<double>(norm->get(defaults)) == 0.0);  // JSON has no infinity: 0 is "off"
    CHECK_THAT(serializeConfig(defaults), Contains("\"accel_reject_norm_rel\": 0.0"));
    AppConfig c;
    REQUIRE(applySettings(c, {"fusion.accel_reject_norm_rel=0.5", "fusion.accel_reject_spike_m_s2=2"}).ok());
    CHECK(c.fusion.accel_reject_norm_rel == 0.5);
    CHECK(trackerParams(c).fusion.accel_reject_spike_m_s2 == 2.0);
    auto back = parseConfig(serializeConfig(c), "roundtrip");
    REQUIRE(back.ok());
    CHECK(back->fusion.accel_reject_norm_rel == 0.5);
    REQUIRE(setFromText(c, "fusion.accel_reject_norm_rel=0").ok());
    CHECK(std::isinf(c.fusion.accel_reject_norm_rel));

    auto bad = applySettings(c, {"stereo.z_near_m=5", "stereo.z_far_m=2"});
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error().message, Contains("stereo.z_near_m = 5 m must be below stereo.z_far_m = 2 m"));
    CHECK(c.stereo.z_near_m == defaults.stereo.z_near_m);  // unchanged on an error
}

TEST_CASE("the Markdown table has six cells in every row (no '|' inside a description)", "[app][config]") {
    std::istringstream md(formatConfigTable(AppConfig{}, true));
    std::size_t rows = 0;
    for (std::string line; std::getline(md, line); ++rows) {
        INFO(line);
        CHECK(std::count(line.begin(), line.end(), '|') == 7);
    }
    CHECK(rows == paramDescriptors().size() + 2);
}

TEST_CASE("old keys (before the keys were the field paths) are read as the new ones, with a note", "[app][config]") {
    std::vector<std::string> notes;
    const ConfigNoteSink previous = setConfigNoteSink([&](const std::string& n) { notes.push_back(n); });
    CHECK(currentKey("predict.method") == "prediction.kind");
    CHECK(currentKey("render.z_far_m") == "stereo.z_far_m");
    CHECK(currentKey("predict.adaptive.jerk_gain") == "prediction.adaptive.jerk_gain");
    CHECK(currentKey("fusion.mag_tau_s") == "fusion.mag_tau_s");
    for (const RenamedKey& r : renamedKeys()) {
        INFO(r.old_key);
        CHECK(findParam(r.old_key) == nullptr);
        CHECK(findParam(r.key) != nullptr);
    }
    auto file = parseConfig(R"({"predict": {"method": "velocity", "adaptive.jerk_gain": 0.5},
                                 "render": {"chroma_enabled": false}})",
                            "old.json");
    REQUIRE(file.ok());
    CHECK(file->prediction.kind == tracker::PredictorKind::kConstantVelocity);
    CHECK(file->prediction.adaptive.jerk_gain == 0.5);
    CHECK_FALSE(file->stereo.chroma_enabled);
    REQUIRE(notes.size() == 3);
    std::string all_notes;
    for (const std::string& n : notes) all_notes += n + "\n";
    CHECK_THAT(all_notes, Contains("old.json: 'predict.method' is an old key, read as 'prediction.kind'"));
    CHECK_THAT(all_notes, Contains("old.json: 'render.chroma_enabled' is an old key, read as 'stereo.chroma_enabled'"));
    // --save-config writes the new keys only.
    const std::string saved = serializeConfig(*file);
    CHECK_THAT(saved, Contains("\"prediction\": {"));
    CHECK_THAT(saved, Contains("\"kind\": \"velocity\""));
    CHECK_THAT(saved, !Contains("\"predict\"") && !Contains("\"render\"") && !Contains("\"method\""));
    notes.clear();
    AppConfig c;
    REQUIRE(applySettings(c, {"render.z_near_m=0.5", "predict.method=none"}).ok());
    CHECK(c.stereo.z_near_m == 0.5);
    CHECK(c.prediction.kind == tracker::PredictorKind::kNone);
    REQUIRE(notes.size() == 2);
    CHECK_THAT(notes[1], Contains("--set: 'predict.method' is an old key, read as 'prediction.kind'"));
    // The old and the new key of one parameter in one file: refused, not guessed.
    CHECK_THAT(errorOf(R"({"predict": {"method": "none"}, "prediction": {"kind": "velocity"}})"),
               Contains("'predict.method' and 'prediction.kind' are the same parameter"));
    setConfigNoteSink(previous);
}
