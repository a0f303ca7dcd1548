// The config's checks: the range of each value (validateValue), the checks across fields (validateConfig), --set
// lists (applySettings), and the text of values, ranges and "did you mean" suggestions the messages use.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "app/config/config.hpp"
#include "app/config/config_detail.hpp"

namespace riftlab::app {

namespace config_detail {

std::string numberText(double x) {
    if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 1e15) {
        return std::to_string(static_cast<long long>(x));
    }
    std::ostringstream os;
    os << std::setprecision(10) << x;
    return os.str();
}

std::string typeName(ParamType t) {
    switch (t) {
        case ParamType::kBool:
            return "true or false";
        case ParamType::kInt:
            return "an integer";
        case ParamType::kDouble:
            return "a number";
        case ParamType::kChoice:
            return "a name";
        case ParamType::kString:
            return "a string";
        case ParamType::kDoubleArray:
            return "an array of numbers";
    }
    return "?";
}

std::string unitSuffix(const ParamDescriptor& d) { return d.unit.empty() ? "" : " " + d.unit; }

namespace {

// Levenshtein distance, for "did you mean" on unknown keys.
std::size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

}  // namespace

std::string suggestion(std::string_view key) {
    std::size_t best = std::string::npos;
    std::string best_key;
    for (const ParamDescriptor& d : paramDescriptors()) {
        const std::size_t dist = editDistance(key, d.key);
        if (dist < best) {
            best = dist;
            best_key = d.key;
        }
    }
    if (best != std::string::npos && best <= std::max<std::size_t>(2, key.size() / 4)) {
        return " (did you mean '" + best_key + "'?)";
    }
    return "";
}

}  // namespace config_detail

using config_detail::numberText;
using config_detail::unitSuffix;

std::string formatValue(const ParamValue& v) {
    struct Visitor {
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(std::int64_t i) const { return std::to_string(i); }
        std::string operator()(double x) const { return numberText(x); }
        std::string operator()(const std::string& s) const { return s; }
        std::string operator()(const std::vector<double>& a) const {
            std::string out = "[";
            for (std::size_t i = 0; i < a.size(); ++i) out += (i ? ", " : "") + numberText(a[i]);
            return out + "]";
        }
    };
    return std::visit(Visitor{}, v);
}

std::string rangeText(const ParamDescriptor& d) {
    switch (d.type) {
        case ParamType::kBool:
            return "true or false";
        case ParamType::kInt:
        case ParamType::kDouble:
            return numberText(d.min) + " to " + numberText(d.max);
        case ParamType::kChoice: {
            std::string out = "one of: ";
            for (std::size_t i = 0; i < d.choices.size(); ++i) out += (i ? ", " : "") + d.choices[i];
            return out;
        }
        case ParamType::kString:
            return "any text";
        case ParamType::kDoubleArray:
            return std::to_string(d.size) + " numbers, each " + numberText(d.min) + " to " + numberText(d.max);
    }
    return "";
}

Expected<ParamValue> validateValue(const ParamDescriptor& d, const ParamValue& v) {
    auto bad = [&](const std::string& why) {
        return makeError(ErrorCode::kInvalidArgument, d.key + " = " + formatValue(v) + unitSuffix(d) + " " + why);
    };
    auto inRange = [&](double x) { return std::isfinite(x) && x >= d.min && x <= d.max; };
    const std::string allowed = "(allowed: " + rangeText(d) + unitSuffix(d) + ")";
    switch (d.type) {
        case ParamType::kBool:
            if (!std::holds_alternative<bool>(v)) return bad("is not true or false");
            return v;
        case ParamType::kInt: {
            std::int64_t i = 0;
            if (const auto* pi = std::get_if<std::int64_t>(&v)) {
                i = *pi;
            } else if (const auto* pd = std::get_if<double>(&v);
                       pd && std::isfinite(*pd) && *pd == std::floor(*pd) && std::abs(*pd) < 9e15) {
                i = static_cast<std::int64_t>(*pd);
            } else if (pd && std::isfinite(*pd) && *pd == std::floor(*pd)) {
                return bad("is out of range " + allowed);  // 2^63 and above (never wrapped)
            } else {
                return bad("is not an integer " + allowed);
            }
            if (!inRange(static_cast<double>(i))) return bad("is out of range " + allowed);
            return ParamValue{i};
        }
        case ParamType::kDouble: {
            double x = 0.0;
            if (const auto* pd = std::get_if<double>(&v)) {
                x = *pd;
            } else if (const auto* pi = std::get_if<std::int64_t>(&v)) {
                x = static_cast<double>(*pi);
            } else {
                return bad("is not a number " + allowed);
            }
            if (!std::isfinite(x)) return bad("is not a finite number " + allowed);
            if (!inRange(x)) return bad("is out of range " + allowed);
            return ParamValue{x};
        }
        case ParamType::kChoice: {
            const auto* s = std::get_if<std::string>(&v);
            if (!s) return bad("is not a name " + allowed);
            if (std::find(d.choices.begin(), d.choices.end(), *s) == d.choices.end()) {
                return bad("is not a known name " + allowed);
            }
            return v;
        }
        case ParamType::kString:
            if (!std::holds_alternative<std::string>(v)) return bad("is not a string");
            return v;
        case ParamType::kDoubleArray: {
            const auto* a = std::get_if<std::vector<double>>(&v);
            if (!a) return bad("is not an array of numbers " + allowed);
            if (a->size() != d.size) {
                return bad("has " + std::to_string(a->size()) + " numbers, needs " + std::to_string(d.size) + " " +
                           allowed);
            }
            for (std::size_t i = 0; i < a->size(); ++i) {
                if (!inRange((*a)[i])) {
                    return bad("has element " + std::to_string(i) + " = " + numberText((*a)[i]) + " out of range " +
                               allowed);
                }
            }
            return v;
        }
    }
    return bad("has an unknown type");
}

Expected<void> validateConfig(const AppConfig& config) {
    // Every value against its descriptor (a caller may have set a field directly), then the checks across fields
    // that the params structs' own setParams() makes (an SG order below its window).
    for (const ParamDescriptor& d : paramDescriptors()) {
        if (Expected<ParamValue> v = validateValue(d, d.get(config)); !v) return v.error();
    }
    if (!(config.stereo.z_near_m < config.stereo.z_far_m)) {
        return makeError(ErrorCode::kInvalidArgument,
                         "stereo.z_near_m = " + numberText(config.stereo.z_near_m) +
                             " m must be below stereo.z_far_m = " + numberText(config.stereo.z_far_m) + " m");
    }
    tracker::Predictor predictor;
    if (Expected<void> ok = predictor.setParams(config.prediction); !ok) {
        return makeError(ErrorCode::kInvalidArgument, "prediction: " + ok.error().message);
    }
    return {};
}

Expected<void> applySettings(AppConfig& config, const std::vector<std::string>& assignments) {
    AppConfig updated = config;
    for (const std::string& a : assignments) {
        if (Expected<void> ok = setFromText(updated, a); !ok) return ok;
    }
    if (Expected<void> ok = validateConfig(updated); !ok) {
        return makeError(ErrorCode::kInvalidArgument, ok.error().message + " (after the --set values)");
    }
    config = std::move(updated);
    return {};
}

}  // namespace riftlab::app
