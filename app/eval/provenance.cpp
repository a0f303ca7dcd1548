#include "app/eval/provenance.hpp"

#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/common/exit_codes.hpp"
#include "app/common/sha256.hpp"

namespace riftlab::app {

namespace {

bool hasPrefix(const std::string& key, const std::vector<std::string>& prefixes) {
    for (const std::string& p : prefixes) {
        if (key.rfind(p, 0) == 0) return true;
    }
    return false;
}

nlohmann::json valueJson(const ParamValue& v) {
    return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

std::string joined(const std::vector<std::string>& prefixes) {
    std::string s;
    for (const std::string& p : prefixes) s += (s.empty() ? "" : ", ") + p + "*";
    return s;
}

}  // namespace

nlohmann::json parametersJson(const AppConfig& config, const std::vector<std::string>& prefixes) {
    nlohmann::json j = nlohmann::json::object();
    for (const ParamDescriptor& d : paramDescriptors()) {
        if (hasPrefix(d.key, prefixes)) j[d.key] = valueJson(d.get(config));
    }
    return j;
}

std::string parametersText(const AppConfig& config, const std::vector<std::string>& prefixes,
                           const std::string& config_path) {
    const AppConfig defaults;
    std::ostringstream changed;
    int n = 0, n_changed = 0;
    for (const ParamDescriptor& d : paramDescriptors()) {
        if (!hasPrefix(d.key, prefixes)) continue;
        ++n;
        const std::string v = formatValue(d.get(config));
        if (v == formatValue(d.get(defaults))) continue;
        ++n_changed;
        changed << "  " << d.key << " = " << v << (d.unit.empty() ? "" : " " + d.unit) << "\n";
    }
    std::ostringstream s;
    s << "parameters: " << n << " (" << joined(prefixes) << "; "
      << (config_path.empty() ? std::string("defaults") : "config " + config_path) << ", then --set), " << n_changed
      << " not at their defaults (every value is in the provenance: --json, and the results files)"
      << (n_changed > 0 ? ":" : "") << "\n"
      << changed.str();
    return s.str();
}

Expected<void> checkSetKeys(const std::vector<std::string>& sets, const std::vector<std::string>& prefixes,
                            const std::string& command) {
    for (const std::string& s : sets) {
        const std::string key = currentKey(s.substr(0, s.find('=')));  // an old key as its new one
        if (!hasPrefix(key, prefixes)) {
            return makeError(ErrorCode::kInvalidArgument, "--set " + s + ": " + command + " does not use '" + key +
                                                              "' (it uses the " + joined(prefixes) + " parameters)");
        }
    }
    return {};
}

Expected<AppConfig> evalConfig(const std::string& config_path, const std::vector<std::string>& sets,
                               const std::vector<std::string>& prefixes, const std::string& command) {
    AppConfig config;
    if (!config_path.empty()) {
        auto loaded = loadConfig(config_path, false);
        if (!loaded) return loaded.error();
        config = *loaded;
    }
    if (auto ok = checkSetKeys(sets, prefixes, command); !ok) return ok.error();
    if (auto ok = applySettings(config, sets); !ok) return ok.error();
    return config;
}

Expected<nlohmann::json> inputsJson(const std::vector<std::string>& files) {
    nlohmann::json j = nlohmann::json::array();
    for (const std::string& f : files) {
        auto d = sha256File(f);
        if (!d) return d.error();
        j.push_back({{"name", f}, {"size_bytes", d->size_bytes}, {"sha256", d->sha256}});
    }
    return j;
}

nlohmann::json provenanceJson(const RunIdentity& id, const std::string& config_path, const nlohmann::json& parameters,
                              const nlohmann::json& options, const nlohmann::json& inputs) {
    nlohmann::json j;
    j["riftlab_version"] = id.version;
    j["command_line"] = id.command_line;
    j["config_file"] = config_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(config_path);
    j["parameters"] = parameters;
    j["options"] = options;
    j["inputs"] = inputs;
    return j;
}

Expected<void> checkOutFolder(const std::string& out, bool force) {
    std::error_code ec;
    if (force || !std::filesystem::exists(out, ec)) return {};
    if (std::filesystem::is_directory(out, ec) && std::filesystem::is_empty(out, ec)) return {};
    return makeError(ErrorCode::kInvalidArgument,
                     "--out " + out +
                         " exists and is not empty (an earlier run's results?): nothing was replaced; "
                         "pass --force to replace its files, or give another --out");
}

int checkOutAndHashInputs(const std::string& who, bool write, const std::string& out, bool force,
                          const std::vector<std::string>& files, nlohmann::json& inputs) {
    if (write) {
        if (auto free = checkOutFolder(out, force); !free) {
            std::cerr << who << free.error().message << "\n";
            return kExitUsage;
        }
    }
    auto hashed = inputsJson(files);
    if (!hashed) {
        std::cerr << who << hashed.error().message << "\n";
        return kExitFailure;
    }
    inputs = std::move(*hashed);
    return kExitOk;
}

}  // namespace riftlab::app
