// The config file: JSON to and from AppConfig through the descriptor table (every error reported with the key, the
// value and what is allowed), `--set KEY=VALUE` text, and load/save of the file (saved through
// app/common/atomic_file.hpp).
#include <pwd.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "app/common/atomic_file.hpp"
#include "app/config/config.hpp"
#include "app/config/config_detail.hpp"

namespace riftlab::app {

namespace {

using config_detail::suggestion;
using config_detail::typeName;
using nlohmann::json;

// A JSON value as text for a message, at most about 40 characters. Containers are walked only as deep and as far as
// the text shown needs (j.dump() of a hostile value nested 100000 deep would exhaust the stack).
void briefJson(const json& j, std::string& out, int depth) {
    constexpr std::size_t kLimit = 40;
    if (out.size() > kLimit) return;
    if (!j.is_structured()) {
        out += j.dump();
        return;
    }
    if (depth >= 8) {
        out += j.is_array() ? "[...]" : "{...}";
        return;
    }
    out += j.is_array() ? "[" : "{";
    bool first = true;
    for (auto it = j.begin(); it != j.end() && out.size() <= kLimit; ++it) {
        if (!first) out += ",";
        first = false;
        if (j.is_object()) out += json(it.key()).dump() + ":";
        briefJson(it.value(), out, depth + 1);
    }
    out += j.is_array() ? "]" : "}";
}

std::string describeJson(const json& j) {
    std::string shown;
    briefJson(j, shown, 0);
    if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
    return std::string(j.type_name()) + " " + shown;
}

std::string sectionOf(const std::string& key) { return key.substr(0, key.find('.')); }
std::string nameOf(const std::string& key) { return key.substr(key.find('.') + 1); }

// JSON value -> ParamValue of the descriptor's type, or an error message.
bool isRetiredKey(const std::string& key) {
    static const char* const kRetired[] = {"fusion.rest_bias_tau_s"};  // replaced by the bias Kalman filter (issue 26)
    for (const char* k : kRetired) {
        if (key == k) return true;
    }
    return false;
}

Expected<ParamValue> fromJson(const ParamDescriptor& d, const json& j) {
    auto wrongType = [&] {
        return makeError(
            ErrorCode::kInvalidArgument,
            d.key + " must be " + typeName(d.type) +
                (d.type == ParamType::kDoubleArray ? " (" + std::to_string(d.size) + " of them)" : std::string()) +
                ", got " + describeJson(j));
    };
    switch (d.type) {
        case ParamType::kBool:
            if (!j.is_boolean()) return wrongType();
            return validateValue(d, j.get<bool>());
        case ParamType::kInt:
            // 2^63 and above: checked as the number it is, never wrapped to a negative one (issue 27, low items).
            if (j.is_number_unsigned() &&
                j.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
                return validateValue(d, j.get<double>());
            }
            if (j.is_number_integer()) return validateValue(d, j.get<std::int64_t>());
            if (j.is_number_float()) return validateValue(d, j.get<double>());  // rejected there unless integral
            return wrongType();
        case ParamType::kDouble:
            if (!j.is_number()) return wrongType();
            return validateValue(d, j.get<double>());
        case ParamType::kChoice:
        case ParamType::kString:
            if (!j.is_string()) return wrongType();
            return validateValue(d, j.get<std::string>());
        case ParamType::kDoubleArray: {
            if (!j.is_array()) return wrongType();
            std::vector<double> v;
            for (const json& e : j) {
                if (!e.is_number()) return wrongType();
                v.push_back(e.get<double>());
            }
            return validateValue(d, v);
        }
    }
    return wrongType();
}

json toJson(const ParamValue& v) {
    return std::visit([](const auto& x) -> json { return json(x); }, v);
}

// Byte offset -> "line L, column C" (1-based), for JSON syntax errors.
std::string lineColumn(std::string_view text, std::size_t byte) {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
        if (text[i] == '\n') {
            ++line;
            col = 1;
        } else {
            ++col;
        }
    }
    return std::to_string(line) + ":" + std::to_string(col);
}

// Text from the user (a key, a value) as messages show it: control characters as \xNN (no escape sequence reaches
// the terminal), cut after 80 characters (issue 27, low items).
std::string printable(std::string_view s) {
    constexpr std::size_t kMax = 80;
    std::string out;
    for (char c : s.substr(0, kMax)) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 32 || u == 127) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02x", u);
            out += hex;
        } else {
            out += c;
        }
    }
    if (s.size() > kMax) out += "...";
    return out;
}

std::mutex& noteMutex() {
    static std::mutex m;
    return m;
}
ConfigNoteSink& noteSink() {
    static ConfigNoteSink sink;
    return sink;
}

// A key of an older riftlab: the note naming the new key. `where` is the file or "--set".
void noteRenamed(const std::string& where, const std::string& old_key, const std::string& key) {
    const std::string note = "riftlab: note: " + where + ": '" + old_key + "' is an old key, read as '" + key +
                             "' (use the new key; --save-config writes it)";
    const std::lock_guard<std::mutex> lock(noteMutex());
    if (noteSink()) {
        noteSink()(note);
    } else {
        std::cerr << note << "\n";
    }
}

}  // namespace

ConfigNoteSink setConfigNoteSink(ConfigNoteSink sink) {
    const std::lock_guard<std::mutex> lock(noteMutex());
    std::swap(noteSink(), sink);
    return sink;
}

Expected<void> setFromText(AppConfig& config, std::string_view assignment) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string_view::npos) {
        // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on "'" + std::string(...).
        std::string message(1, '\'');
        message.append(printable(assignment)).append("' is not KEY=VALUE (e.g. app.frame_rate_hz=30)");
        return makeError(ErrorCode::kInvalidArgument, std::move(message));
    }
    const std::string given(assignment.substr(0, eq));
    const std::string key = currentKey(given);
    const std::string text(assignment.substr(eq + 1));
    const ParamDescriptor* d = findParam(key);
    if (d && key != given) noteRenamed("--set", given, key);
    if (!d) return makeError(ErrorCode::kInvalidArgument, "unknown key '" + printable(key) + "'" + suggestion(key));
    json j;
    if (d->type == ParamType::kString || d->type == ParamType::kChoice) {
        j = text;
    } else if (d->type == ParamType::kDoubleArray) {
        j = json::parse("[" + text + "]", nullptr, false);
    } else {
        j = json::parse(text, nullptr, false);
    }
    if (j.is_discarded()) {
        return makeError(ErrorCode::kInvalidArgument, key + ": '" + printable(text) + "' is not " + typeName(d->type) +
                                                          " (allowed: " + rangeText(*d) + ")");
    }
    Expected<ParamValue> v = fromJson(*d, j);
    if (!v) return v.error();
    d->set(config, *v);
    return {};
}

std::string defaultConfigPath() {
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    if (xdg && *xdg) return std::string(xdg) + "/riftlab/config.json";
    const char* home = std::getenv("HOME");
    if (home && *home) return std::string(home) + "/.config/riftlab/config.json";
    // Neither set: the user's home from the password database, not the current folder (issue 27, low items).
    const passwd* pw = ::getpwuid(::getuid());
    return std::string(pw && pw->pw_dir && *pw->pw_dir ? pw->pw_dir : ".") + "/.config/riftlab/config.json";
}

Expected<AppConfig> parseConfig(std::string_view json_text, std::string_view origin) {
    const std::string where(origin);
    json doc;
    // A key given twice in one object (a section, a parameter): JSON keeps the last silently; refused here.
    std::vector<std::set<std::string>> seen;
    std::string twice;
    const json::parser_callback_t watch = [&](int, json::parse_event_t event, json& parsed) {
        if (event == json::parse_event_t::object_start) {
            seen.emplace_back();
        } else if (event == json::parse_event_t::object_end) {
            if (!seen.empty()) seen.pop_back();
        } else if (event == json::parse_event_t::key && !seen.empty() && twice.empty()) {
            const std::string k = parsed.get<std::string>();
            if (!seen.back().insert(k).second) twice = k;
        }
        return true;
    };
    try {
        doc = json::parse(json_text, watch);
    } catch (const json::parse_error& e) {
        // e.what() reads "[json.exception.parse_error.101] parse error at line L, column C: ..."; keep the reason.
        std::string what = e.what();
        const std::size_t colon = what.find(": ");
        const std::string reason = colon == std::string::npos ? what : what.substr(colon + 2);
        return makeError(ErrorCode::kParse, where + ":" + lineColumn(json_text, e.byte == 0 ? 0 : e.byte - 1) +
                                                ": not valid JSON: " + reason);
    } catch (const json::exception& e) {
        // out_of_range.406: a number too large for a double (1e999); nlohmann throws it outside parse_error.
        return makeError(ErrorCode::kParse, where + ": not valid JSON: " + std::string(e.what()));
    }
    if (!twice.empty()) {
        return makeError(ErrorCode::kParse, where + ": '" + printable(twice) +
                                                "' is given twice in one object (only one may be): refusing to guess");
    }
    if (!doc.is_object()) {
        return makeError(ErrorCode::kParse,
                         where + ": the top level must be an object {\"section\": {...}}, got " + describeJson(doc));
    }
    AppConfig config;
    std::vector<std::string> problems;
    std::map<std::string, bool> sections;
    for (const ParamDescriptor& d : paramDescriptors()) sections[sectionOf(d.key)] = true;
    for (const RenamedKey& r : renamedKeys()) sections[sectionOf(r.old_key)] = true;
    std::map<std::string, std::string> given_as;  // key -> the key the file gave it under (an old one, or itself)
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        const std::string& section = it.key();
        if (section == "version") {
            if (!it.value().is_number_integer() || it.value().get<std::int64_t>() != 1) {
                problems.push_back("version must be 1, got " + describeJson(it.value()));
            }
            continue;
        }
        if (!sections.count(section)) {
            problems.push_back("unknown section '" + printable(section) + "'" + suggestion(section + "."));
            continue;
        }
        if (!it.value().is_object()) {
            problems.push_back("section '" + printable(section) + "' must be an object, got " +
                               describeJson(it.value()));
            continue;
        }
        for (auto f = it.value().begin(); f != it.value().end(); ++f) {
            const std::string given = section + "." + f.key();
            const std::string key = currentKey(given);
            const ParamDescriptor* d = findParam(key);
            // Keys of parameters riftlab no longer has, which configs saved by older versions still hold: read and
            // dropped (docs/app.md, "Retired keys").
            if (!d && isRetiredKey(key)) continue;
            if (!d) {
                problems.push_back("unknown key '" + printable(key) + "'" + suggestion(key));
                continue;
            }
            if (const auto [it_given, first] = given_as.emplace(key, given); !first) {
                problems.push_back("'" + it_given->second + "' and '" + given +
                                   "' are the same parameter (one an old key): refusing to guess, keep '" + key + "'");
                continue;
            }
            if (key != given) noteRenamed(where, given, key);
            Expected<ParamValue> v = fromJson(*d, f.value());
            if (!v) {
                problems.push_back(v.error().message);
                continue;
            }
            d->set(config, *v);
        }
    }
    if (problems.empty()) {
        if (Expected<void> ok = validateConfig(config); !ok) problems.push_back(ok.error().message);
    }
    if (!problems.empty()) {
        std::string msg;
        constexpr std::size_t kShown = 20;  // bounded output for a file of a million bad keys (issue 27, low items)
        for (std::size_t i = 0; i < problems.size() && i < kShown; ++i) {
            msg += (i ? "\n" : "") + where + ": " + problems[i];
        }
        if (problems.size() > kShown) {
            msg += "\n" + where + ": ... and " + std::to_string(problems.size() - kShown) + " more problems";
        }
        return makeError(ErrorCode::kInvalidArgument, msg);
    }
    return config;
}

std::string serializeConfig(const AppConfig& config) {
    json doc = json::object();
    doc["version"] = 1;
    for (const ParamDescriptor& d : paramDescriptors()) {
        doc[sectionOf(d.key)][nameOf(d.key)] = toJson(d.get(config));
    }
    return doc.dump(2) + "\n";
}

Expected<AppConfig> loadConfig(const std::string& path, bool missing_ok) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        if (missing_ok) return AppConfig{};
        return makeError(ErrorCode::kNotFound, path +
                                                   ": config file not found (write one with --save-config, or "
                                                   "leave --config out to use the defaults)");
    }
    Expected<std::string> text = readInputFile(path, "config file", kMaxConfigBytes);
    if (!text) return text.error();
    return parseConfig(*text, path);
}

Expected<void> saveConfig(const std::string& path, const AppConfig& config) {
    namespace fs = std::filesystem;
    if (Expected<void> ok = validateConfig(config); !ok) {
        return makeError(ErrorCode::kInvalidArgument, path + ": not saved: " + ok.error().message);
    }
    if (!path.empty() && path.back() == '/') {  // not a folder to create (issue 27, low items)
        return makeError(ErrorCode::kInvalidArgument, path + ": ends with '/': the config must be a file name");
    }
    std::error_code ec;
    const fs::path target(path);
    if (target.has_parent_path()) {
        fs::create_directories(target.parent_path(), ec);
        if (ec) {
            return makeError(ErrorCode::kIo, path + ": cannot create the folder " + target.parent_path().string() +
                                                 ": " + ec.message());
        }
    }
    return writeFileAtomic(path, serializeConfig(config));
}

}  // namespace riftlab::app
