// Every field of every params struct in AppConfig has a row in the parameter table (app/config/config_table.cpp) or is
// in configFieldExclusions() with a reason: a field added to FusionParams, PredictionParams, StereoParams, ... without
// either fails here, by name. The struct's fields come from the compiler (tests/app/config/aggregate_fields.hpp), so
// the test needs no list to keep in step by hand; each row's `field` is the text of the member it reads and writes.
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "app/config/config.hpp"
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
    for (const ParamDescriptor& d : paramDescriptors()) covered[d.field] = "row " + d.key;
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
        INFO("row " << d.key << " reads AppConfig." << d.field);
        CHECK(isField(d.field));
        CHECK(seen.insert(d.field).second);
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
