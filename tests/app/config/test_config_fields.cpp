// Every field of every params struct in AppConfig has a row in the parameter table (app/config/config_table.cpp) or is
// in configFieldExclusions() with a reason: a field added to FusionParams, PredictionParams, StereoParams, ... without
// either fails here, by name. The struct's fields come from the compiler (tests/app/config/aggregate_fields.hpp), so
// the test needs no list to keep in step by hand; each row's key is the text of the member it reads and writes. And
// every row has what a parameter needs besides (issue 30): a key of the config file and --set that round-trips, a
// row of docs/app.md's table equal to --print-config's, and a widget in the tuning UI's panels.
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "app/ui/tuning_ui.hpp"
#include "tests/app/config/aggregate_fields.hpp"

using namespace riftlab;
using namespace riftlab::app;

namespace {

// One struct of AppConfig: where it sits ("" for AppConfig itself, else the member path) and its members' names.
struct StructFields {
    std::string path;
    std::string type;
    std::vector<std::string> names;
};

template <class T>
StructFields fieldsOf(std::string path, std::string type) {
    constexpr auto names = test::fieldNames<T>();
    static_assert(names.size() == test::fieldCount<T>());
    return {std::move(path), std::move(type), std::vector<std::string>(names.begin(), names.end())};
}

// Every params struct reachable from AppConfig, nested ones included. A struct-typed member not registered here
// (and not excluded) shows up as a field without a row.
const std::vector<StructFields>& configStructs() {
    static const std::vector<StructFields> structs = {
        fieldsOf<AppConfig>("", "app::AppConfig"),
        fieldsOf<AppSettings>("app", "app::AppSettings"),
        fieldsOf<HorizonSettings>("horizon", "app::HorizonSettings"),
        fieldsOf<tracker::FusionParams>("fusion", "tracker::FusionParams"),
        fieldsOf<tracker::calibration::FourPointParams>("fusion.mag_four_point", "calibration::FourPointParams"),
        fieldsOf<tracker::calibration::OnlineHardIronParams>("fusion.mag_online", "calibration::OnlineHardIronParams"),
        fieldsOf<tracker::DisplayParams>("display", "tracker::DisplayParams"),
        fieldsOf<tracker::PredictionParams>("prediction", "tracker::PredictionParams"),
        fieldsOf<tracker::AdaptivePredictorParams>("prediction.adaptive", "tracker::AdaptivePredictorParams"),
        fieldsOf<TrackerSettings>("tracker", "app::TrackerSettings"),
        fieldsOf<tracker::NeckModelParams>("neck", "tracker::NeckModelParams"),
        fieldsOf<tracker::TorsoParams>("torso", "tracker::TorsoParams"),
        fieldsOf<render::StereoParams>("stereo", "render::StereoParams"),
        fieldsOf<render::FrameTimingParams>("timing", "render::FrameTimingParams"),
        fieldsOf<MagCalibrationConfig>("mag_calibration", "app::MagCalibrationConfig"),
    };
    return structs;
}

std::string memberPath(const StructFields& s, const std::string& name) {
    return s.path.empty() ? name : s.path + "." + name;
}

}  // namespace

// A test aggregate of the kinds of members the params structs have (in a named namespace: Clang refuses
// fake_object of a type without linkage).
namespace config_fields_test {
struct Inner {
    double a = 1.0;
    double b = 2.0;
};
enum class Kind { kOne, kTwo };
struct Mixed {
    bool on = true;
    Inner inner;                                      // a nested aggregate: one field
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();  // Eigen types
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    std::vector<double> list;
    std::string text;
    Kind kind = Kind::kTwo;
    std::array<double, 3> triple{};  // std::array: one field
    double last = 0.0;
};
}  // namespace config_fields_test

using config_fields_test::Inner;
using config_fields_test::Mixed;

TEST_CASE("aggregate field lists: counts and names of nested, Eigen, container and enum members") {
    static_assert(test::fieldCount<Inner>() == 2);
    static_assert(test::fieldCount<Mixed>() == 9);
    constexpr auto names = test::fieldNames<Mixed>();
    const std::vector<std::string> got(names.begin(), names.end());
    CHECK(got == std::vector<std::string>{"on", "inner", "m", "v", "list", "text", "kind", "triple", "last"});
    static_assert(test::fieldNames<tracker::NeckModelParams>()[3] == "ipd_m");
    static_assert(test::fieldCount<tracker::NeckModelParams>() == 5);
}

TEST_CASE("config table: every field of every params struct has a row or a listed exclusion") {
    std::map<std::string, std::string> covered;  // member path -> what covers it
    for (const ParamDescriptor& d : paramDescriptors()) covered[d.key] = "row " + d.key;
    for (const ConfigFieldExclusion& e : configFieldExclusions()) {
        covered[std::string(e.field)] = "exclusion (" + std::string(e.reason) + ")";
    }
    for (const StructFields& s : configStructs()) {
        if (!s.path.empty()) covered[s.path] = "nested struct " + s.type;
    }
    std::size_t fields = 0;
    for (const StructFields& s : configStructs()) {
        std::size_t have = 0;
        for (const std::string& name : s.names) {
            const std::string path = memberPath(s, name);
            if (covered.count(path)) {
                ++have;
            } else {
                FAIL_CHECK(s.type << "::" << name << " (AppConfig." << path
                                  << ") has no row in app/config/config_table.cpp"
                                  << " and is not in configFieldExclusions(): add a row (key, type, unit, range, "
                                  << "description) or an exclusion with its reason");
            }
        }
        INFO(s.type << ": " << s.names.size() << " fields, " << have << " with a row, an exclusion or a struct");
        CHECK(have == s.names.size());
        fields += s.names.size();
    }
    // The figures of the table, for the report.
    std::size_t excluded = configFieldExclusions().size();
    std::size_t nested = configStructs().size() - 1;
    std::size_t rows = paramDescriptors().size();
    INFO(fields << " fields: " << rows << " rows, " << excluded << " exclusions, " << nested << " nested structs");
    CHECK(rows + excluded + nested == fields);
}

TEST_CASE("config table: every row and exclusion names a real field, once") {
    std::map<std::string, const StructFields*> by_path;
    for (const StructFields& s : configStructs()) by_path[s.path] = &s;
    auto isField = [&](const std::string& path) {
        const std::size_t dot = path.rfind('.');
        const std::string parent = dot == std::string::npos ? "" : path.substr(0, dot);
        const std::string name = dot == std::string::npos ? path : path.substr(dot + 1);
        const auto it = by_path.find(parent);
        if (it == by_path.end()) return false;
        const auto& names = it->second->names;
        return std::find(names.begin(), names.end(), name) != names.end();
    };
    std::set<std::string> seen;
    for (const ParamDescriptor& d : paramDescriptors()) {
        INFO("row " << d.key << " reads AppConfig." << d.key);
        CHECK(isField(d.key));
        CHECK(seen.insert(d.key).second);
    }
    for (const ConfigFieldExclusion& e : configFieldExclusions()) {
        INFO("exclusion " << e.field);
        CHECK(isField(std::string(e.field)));
        CHECK(seen.insert(std::string(e.field)).second);
        CHECK(!e.reason.empty());
    }
    for (const StructFields& s : configStructs()) {
        INFO("nested struct " << s.type << " at " << s.path);
        if (!s.path.empty()) CHECK(isField(s.path));
        CHECK_FALSE(seen.count(s.path));
    }
}

// tracker::TrackerParams is not in AppConfig: trackerParams() assembles it from AppConfig's members. Each of its
// fields must come from one (a field added to TrackerParams without a member here, and so without a row, fails).
TEST_CASE("config table: every field of tracker::TrackerParams comes from the config", "[app][config]") {
    const std::map<std::string, std::string> from = {
        {"fusion", "fusion"}, {"display", "display"}, {"prediction", "prediction"},
        {"neck", "neck"},     {"torso", "torso"},     {"history_capacity", "tracker.history_capacity"},
    };
    constexpr auto names = test::fieldNames<tracker::TrackerParams>();
    for (const std::string_view name : names) {
        const auto it = from.find(std::string(name));
        if (it == from.end()) {
            FAIL_CHECK("tracker::TrackerParams::" << name << " is not set from the config: add a member to AppConfig "
                                                  << "(TrackerSettings), a row, and set it in trackerParams()");
        }
    }
    CHECK(names.size() == from.size());
    AppConfig c;
    REQUIRE(setFromText(c, "tracker.history_capacity=100").ok());
    CHECK(trackerParams(c).history_capacity == 100);
    CHECK(trackerParams(AppConfig{}).history_capacity == tracker::TrackerParams{}.history_capacity);
}

namespace {

// The cells of a Markdown table row, trimmed ("| a | b |" -> {"a", "b"}).
std::vector<std::string> cells(const std::string& row) {
    std::vector<std::string> out;
    std::size_t start = row.find('|');
    while (start != std::string::npos) {
        const std::size_t end = row.find('|', start + 1);
        if (end == std::string::npos) break;
        std::string c = row.substr(start + 1, end - start - 1);
        c.erase(0, c.find_first_not_of(' '));
        c.erase(c.find_last_not_of(' ') + 1);
        out.push_back(c);
        start = end;
    }
    return out;
}

// Key -> row of a parameter table (the key's backticks dropped), in order of appearance. `drop_value`: the table of
// --print-format markdown, whose second column (Value) docs/app.md leaves out.
std::vector<std::pair<std::string, std::string>> tableRows(std::istream& in, bool drop_value) {
    std::vector<std::pair<std::string, std::string>> rows;
    bool in_table = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| Key |", 0) == 0) {
            if (in_table || !rows.empty()) break;  // only the first table
            in_table = true;
            continue;
        }
        if (!in_table) continue;
        if (line.rfind("|---", 0) == 0) continue;
        if (line.rfind("|", 0) != 0) break;
        std::vector<std::string> c = cells(line);
        if (c.empty()) continue;
        if (drop_value && c.size() > 1) c.erase(c.begin() + 1);
        std::string key = c[0];
        if (key.size() >= 2 && key.front() == '`' && key.back() == '`') key = key.substr(1, key.size() - 2);
        std::string text;
        for (const std::string& x : c) text += "| " + x + " ";
        rows.emplace_back(key, text + "|");
    }
    return rows;
}

}  // namespace

// The test that fails when a parameter is added without what it needs (issue 30): for every row of the table,
// (1) a config key: the file holds it under its section and reads it back, --set takes it; (2) a row in docs/app.md's
// table equal to `riftlab demo --print-config --print-format markdown` without the Value column; (3) a widget in the
// tuning UI: in exactly one of its panels. (Every AppConfig field having a row is the test above.)
TEST_CASE("every parameter has a config key, a docs/app.md row and a UI entry", "[app][config]") {
    const AppConfig defaults;
    const nlohmann::json file = nlohmann::json::parse(serializeConfig(defaults));
    std::map<std::string, int> in_ui;
    for (const ui::UiSection& s : ui::uiSections()) {
        for (const auto* rows : {&s.rows, &s.advanced}) {
            for (const ParamDescriptor* d : *rows) ++in_ui[d->key];
        }
    }
    std::istringstream printed(formatConfigTable(defaults, true));
    const auto expected = tableRows(printed, true);
    std::ifstream docs_file(std::string(RIFTLAB_SOURCE_DIR) + "/docs/app.md");
    REQUIRE(docs_file.good());
    const auto docs = tableRows(docs_file, false);
    std::map<std::string, std::string> docs_by_key(docs.begin(), docs.end());
    REQUIRE(expected.size() == paramDescriptors().size());
    for (std::size_t i = 0; i < paramDescriptors().size(); ++i) {
        const ParamDescriptor& d = paramDescriptors()[i];
        INFO("parameter " << d.key);
        // (1) the config key
        const std::size_t dot = d.key.find('.');
        const std::string section = d.key.substr(0, dot), name = d.key.substr(dot + 1);
        if (!file.contains(section) || !file[section].contains(name)) {
            FAIL_CHECK(d.key << ": not in the saved config file (section '" << section << "', key '" << name << "')");
        } else {
            const nlohmann::json one = {{section, {{name, file[section][name]}}}};
            const Expected<AppConfig> back = parseConfig(one.dump(), "one key");
            CHECK(back.ok());
            if (back.ok()) CHECK(formatValue(d.get(*back)) == formatValue(d.get(defaults)));
        }
        CHECK(findParam(d.key) == &d);
        // (2) the docs row
        const auto& [key, row] = expected[i];
        REQUIRE(key == d.key);
        const auto it = docs_by_key.find(key);
        if (it == docs_by_key.end()) {
            FAIL_CHECK("docs/app.md's parameter table has no row for " << key << ": add\n" << row);
        } else if (it->second != row) {
            FAIL_CHECK("docs/app.md's row for " << key << " differs from the table:\n  docs:  " << it->second
                                                << "\n  table: " << row);
        }
        // (3) the UI entry
        if (in_ui[d.key] != 1) {
            FAIL_CHECK(d.key << " is in " << in_ui[d.key] << " of the tuning UI's panels (ui::uiSections()), not 1: "
                             << "give it a group of paramGroups()");
        }
        CHECK(d.group < paramGroups().size());
    }
    // docs/app.md has no rows the table lacks, and its order is the table's.
    std::set<std::string> keys;
    for (const ParamDescriptor& d : paramDescriptors()) keys.insert(d.key);
    for (const auto& [key, row] : docs) {
        if (!keys.count(key)) FAIL_CHECK("docs/app.md's parameter table has a row for " << key << ", not a parameter");
    }
    std::vector<std::string> docs_order, table_order;
    for (const auto& r : docs) docs_order.push_back(r.first);
    for (const auto& r : expected) table_order.push_back(r.first);
    if (docs_order != table_order && docs.size() == expected.size()) {
        FAIL_CHECK("docs/app.md's parameter table is not in the table's order (--print-config's)");
    }
}

TEST_CASE("the UI's panels come from the table; Defaults resets every panel's parameter, the stored fit kept",
          "[app][config]") {
    REQUIRE(ui::uiSections().size() == paramGroups().size());
    std::size_t advanced = 0;
    for (const ui::UiSection& s : ui::uiSections()) {
        INFO(s.group->title);
        CHECK_FALSE(s.rows.empty());  // a panel of advanced rows only would open empty
        advanced += s.advanced.size();
    }
    CHECK(advanced > 0);
    const AppConfig defaults;
    AppConfig c;
    REQUIRE(applySettings(c, {"app.plot_window_s=9", "display.settle_s=0.5", "stereo.chroma_enabled=false",
                              "timing.scanout_s=0.01", "prediction.kind=none", "tracker.history_capacity=99",
                              "mag_calibration.valid=true", "mag_calibration.residual=0.5"})
                .ok());
    ui::resetToDefaults(c);
    for (const ParamDescriptor& d : paramDescriptors()) {
        INFO(d.key);
        if (paramGroups()[d.group].wizard) continue;
        CHECK(formatValue(d.get(c)) == formatValue(d.get(defaults)));
    }
    CHECK(c.mag_calibration.valid);
    CHECK(c.mag_calibration.residual == 0.5);
}
