// What made an evaluation's results (issue 29, point 3), for every eval command: the riftlab version, the command
// line, every parameter the command used, each input's name, size and SHA-256; the check that --set names only
// parameters the command uses; the check that an output folder is not replaced silently.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/common/run_identity.hpp"
#include "app/config/config.hpp"
#include "base/expected.hpp"

namespace riftlab::app {

// The parameters of `config` whose keys start with one of `prefixes` ("prediction.", "fusion."), in table order.
nlohmann::json parametersJson(const AppConfig& config, const std::vector<std::string>& prefixes);
// The same as text: a heading with their number, the config file (or the defaults) and how many differ from the
// defaults, then one "  key = value unit" line for each of those (all of them are in the JSON provenance).
std::string parametersText(const AppConfig& config, const std::vector<std::string>& prefixes,
                           const std::string& config_path);
// Every --set KEY=VALUE must name a parameter with one of `prefixes`: kInvalidArgument naming the key and what the
// command uses otherwise (a known key the command ignores would be a silent no-op).
Expected<void> checkSetKeys(const std::vector<std::string>& sets, const std::vector<std::string>& prefixes,
                            const std::string& command);
// The configuration an eval command runs with: --config FILE (empty: the defaults), then each --set, whose keys are
// checked with checkSetKeys first. kInvalidArgument / kParse / kNotFound with the reason (the caller exits 2).
Expected<AppConfig> evalConfig(const std::string& config_path, const std::vector<std::string>& sets,
                               const std::vector<std::string>& prefixes, const std::string& command);
// [{name, size_bytes, sha256}] of the input files (reads each once). kNotFound / kIo naming the file.
Expected<nlohmann::json> inputsJson(const std::vector<std::string>& files);
// The provenance object: version, command line, config file, parameters, the command's own options, inputs.
nlohmann::json provenanceJson(const RunIdentity& id, const std::string& config_path, const nlohmann::json& parameters,
                              const nlohmann::json& options, const nlohmann::json& inputs);
// An existing, non-empty output folder is replaced only with force: kInvalidArgument otherwise, naming it.
Expected<void> checkOutFolder(const std::string& out, bool force);

// What an eval command does once it has its figures: when it will write files, checkOutFolder(out, force) (exit 2
// after a message), then inputsJson(files) into `inputs` (exit 1 after a message); messages start with `who`.
// Returns 0 (kExitOk) when both went through.
int checkOutAndHashInputs(const std::string& who, bool write, const std::string& out, bool force,
                          const std::vector<std::string>& files, nlohmann::json& inputs);

}  // namespace riftlab::app
