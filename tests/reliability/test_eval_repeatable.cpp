// Issue 29, points 3-4, through the binary: eval prediction refuses a horizon over prediction.max_horizon_s (naming
// it) and honours it when the limit is raised; warns with the rate on a log too sparse for its horizons; takes
// --config, prints its parameters, writes provenance (version, command line, every parameter, each input's name,
// size and SHA-256) and per-file figures; two runs give the same bytes; an existing --out folder is not replaced
// without --force; --set keys the command does not use are errors.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "tests/app/run_command.hpp"

namespace fs = std::filesystem;

namespace {

fs::path dir() {
    static const fs::path d = [] {
        fs::path p = fs::temp_directory_path() / ("riftlab_eval_repeatable_" + std::to_string(::getpid()));
        fs::remove_all(p);
        fs::create_directories(p);
        return p;
    }();
    return d;
}

riftlab::test::Run rl(const std::string& args) {
    return riftlab::test::runShell("cd '" + dir().string() + "' && " + RIFTLAB_APP_EXE + " " + args);
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A 4 s simulated log (made once).
const std::string& simLog() {
    static const std::string log = [] {
        const auto r = rl("sim --scenario look_around --seconds 4 --seed 2 --out sim4.csv");
        REQUIRE(r.exit_code == 0);
        return std::string("sim4.csv");
    }();
    return log;
}

}  // namespace

TEST_CASE("eval prediction: a horizon over prediction.max_horizon_s is an error naming it, or honoured when raised",
          "[eval][horizon]") {
    const auto over = rl("eval prediction " + simLog() + " --horizon-ms 1000 --no-files");
    INFO(over.output);
    CHECK(over.exit_code == 2);
    CHECK(over.output.find("--horizon-ms 1000 is over prediction.max_horizon_s (200 ms)") != std::string::npos);
    const auto raised = rl("eval prediction " + simLog() +
                           " --horizon-ms 1000 --set prediction.max_horizon_s=1 --no-files --predictors none");
    INFO(raised.output);
    CHECK(raised.exit_code == 0);
    CHECK(raised.output.find("1000") != std::string::npos);
}

TEST_CASE("eval prediction: a log with fewer than 2 samples per horizon gets a warning with its rate",
          "[eval][horizon]") {
    // t_s written in ms: one sample per "second".
    std::ifstream in(dir() / simLog());
    std::ofstream out(dir() / "ms.csv");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("t_s", 0) == 0) {
            out << line << "\n";
            continue;
        }
        const std::size_t comma = line.find(',');
        out << std::stod(line.substr(0, comma)) * 1000.0 << line.substr(comma) << "\n";
    }
    out.close();
    const auto r = rl("eval prediction ms.csv --horizon-ms 20,40 --no-files");
    INFO(r.output);
    CHECK(r.output.find("warning: ms: median sample rate 1 Hz (one sample every 1000 ms) is implausible for a 20 ms "
                        "horizon") != std::string::npos);
    const auto fine = rl("eval prediction " + simLog() + " --horizon-ms 20 --no-files");
    CHECK(fine.exit_code == 0);
    CHECK(fine.output.find("warning") == std::string::npos);
}

namespace {

// The leaves of a nested config object as "a.b.c" keys.
void flatten(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
        if (it->is_object())
            flatten(*it, key, out);
        else
            out.insert(key);
    }
}

}  // namespace

TEST_CASE("eval prediction: --config, the parameters printed, provenance, per-file figures, same bytes twice",
          "[eval][provenance]") {
    // The file the UI saves, with one predictor parameter changed.
    auto saved = rl("demo --config ui.json --set prediction.adaptive.jerk_gain=0.3 --save-config");
    INFO(saved.output);
    REQUIRE(saved.exit_code == 0);
    const std::string log = simLog();
    REQUIRE(rl("sim --scenario nod --seconds 3 --seed 4 --out nod3.csv").exit_code == 0);
    const std::string cmd = "eval prediction " + log + " nod3.csv --config ui.json --horizon-ms 20,40 --json --out r";
    auto first = rl(cmd + " --force");
    INFO(first.output);
    REQUIRE(first.exit_code == 0);
    const auto j = nlohmann::json::parse(first.output);
    const auto& prov = j.at("provenance");
    CHECK_FALSE(prov.at("riftlab_version").get<std::string>().empty());
    CHECK(prov.at("command_line").size() > 5);
    CHECK(prov.at("config_file") == "ui.json");
    CHECK(prov.at("parameters").at("prediction.adaptive.jerk_gain") == 0.3);
    // Every prediction.*, fusion.* and mag_calibration.* parameter of the saved config, and nothing else.
    std::set<std::string> keys, used;
    flatten(nlohmann::json::parse(slurp(dir() / "ui.json")), "", keys);
    for (const auto& k : keys) {
        if (k.rfind("prediction.", 0) == 0 || k.rfind("fusion.", 0) == 0 || k.rfind("mag_calibration.", 0) == 0)
            used.insert(k);
    }
    std::set<std::string> listed;
    for (auto it = prov.at("parameters").begin(); it != prov.at("parameters").end(); ++it) listed.insert(it.key());
    CHECK(listed == used);
    CHECK(used.size() > 50);
    // Each input's name, size and SHA-256 (checked against sha256sum).
    REQUIRE(prov.at("inputs").size() == 2);
    for (const auto& in : prov.at("inputs")) {
        const std::string name = in.at("name");
        CHECK(in.at("size_bytes") == fs::file_size(dir() / name));
        const auto sum = riftlab::test::runShell("cd '" + dir().string() + "' && sha256sum " + name);
        CHECK(sum.output.substr(0, 64) == in.at("sha256").get<std::string>());
    }
    // Per-file figures beside the pooled ones.
    REQUIRE(j.at("files").size() == 2);
    CHECK(j.at("files")[1].at("name") == "nod3.csv");
    CHECK(j.at("files")[0].at("results").size() == j.at("results").size());
    // The files carry the same; a second identical run gives the same bytes.
    const std::string csv = slurp(dir() / "r/results.csv"), json = slurp(dir() / "r/results.json");
    CHECK(csv.rfind("# provenance {", 0) == 0);
    CHECK(csv.find("\npooled,adaptive,20,") != std::string::npos);
    CHECK(csv.find("\nnod3.csv,adaptive,40,") != std::string::npos);
    CHECK(nlohmann::json::parse(json).at("provenance") == prov);
    auto second = rl(cmd + " --force");
    REQUIRE(second.exit_code == 0);
    CHECK(second.output == first.output);
    CHECK(slurp(dir() / "r/results.csv") == csv);
    CHECK(slurp(dir() / "r/results.json") == json);
    // The table mode prints how many parameters it used and those not at their defaults, naming the config file.
    auto table = rl("eval prediction " + log + " --config ui.json --horizon-ms 20 --no-files");
    const std::string heading = "parameters: " + std::to_string(used.size()) +
                                " (prediction.*, fusion.*, mag_calibration.*; config ui.json, then --set), 1 not at "
                                "their defaults (";
    CHECK(table.output.find(heading) != std::string::npos);
    CHECK(table.output.find("  prediction.adaptive.jerk_gain = 0.3\n") != std::string::npos);
    CHECK(table.output.find("  fusion.mag_enabled") == std::string::npos);
}

TEST_CASE("eval prediction: an existing --out folder is not replaced without --force, unused --set keys are errors",
          "[eval][provenance]") {
    const std::string log = simLog();
    REQUIRE(rl("eval prediction " + log + " --horizon-ms 20 --out kept").exit_code == 0);
    const std::string before = slurp(dir() / "kept/results.csv");
    auto again = rl("eval prediction " + log + " --horizon-ms 40 --out kept");
    INFO(again.output);
    CHECK(again.exit_code == 2);
    CHECK(again.output.find("--out kept exists and is not empty") != std::string::npos);
    CHECK(slurp(dir() / "kept/results.csv") == before);
    CHECK(rl("eval prediction " + log + " --horizon-ms 40 --out kept --force").exit_code == 0);
    CHECK(slurp(dir() / "kept/results.csv") != before);

    auto unused = rl("eval prediction " + log + " --no-files --set display.correction_max_deg_s=30");
    INFO(unused.output);
    CHECK(unused.exit_code == 2);
    CHECK(unused.output.find("eval prediction does not use 'display.correction_max_deg_s' (it uses the prediction.*, "
                             "fusion.*, mag_calibration.* parameters)") != std::string::npos);
    auto unknown = rl("eval prediction " + log + " --no-files --set fusion.x=1");
    CHECK(unknown.exit_code == 2);
    CHECK(rl("eval prediction " + log + " --no-files --horizon-ms 20 --set fusion.mag_enabled=false").exit_code == 0);
}

TEST_CASE("eval orientation: prints its parameters, provenance in the JSON, unused --set keys are errors",
          "[eval][provenance]") {
    const std::string log = simLog();
    const auto table = rl("eval orientation " + log + " --set fusion.mag_tau_s=25");
    INFO(table.output);
    REQUIRE(table.exit_code == 0);
    CHECK(table.output.find("(fusion.*, mag_calibration.*; defaults, then --set), 1 not at their defaults (") !=
          std::string::npos);
    CHECK(table.output.find("  fusion.mag_tau_s = 25 s\n") != std::string::npos);
    const auto j = nlohmann::json::parse(rl("eval orientation " + log + " --json").output);
    CHECK(j.at("provenance").at("inputs")[0].at("name") == log);
    CHECK(j.at("provenance").at("inputs")[0].at("sha256").get<std::string>().size() == 64);
    CHECK(j.at("provenance").at("parameters").contains("fusion.mag_enabled"));
    // An old key (issue 30: predict.method is now prediction.kind) is named by its new key.
    const auto unused = rl("eval orientation " + log + " --set predict.method=none");
    CHECK(unused.exit_code == 2);
    CHECK(unused.output.find("eval orientation does not use 'prediction.kind'") != std::string::npos);
}

TEST_CASE("eval stability: --set values pass the checks across keys, as on every other path (issue 30)",
          "[eval][provenance]") {
    const auto bad =
        rl("eval stability sim:rest:1 --seconds 2 --set prediction.velocity_window=3 --set "
           "prediction.velocity_order=5");
    INFO(bad.output);
    CHECK(bad.exit_code == 2);
    CHECK(bad.output.find("(after the --set values)") != std::string::npos);
    const auto old_key = rl("eval stability sim:rest:1 --seconds 2 --set predict.velocity_window=9");
    INFO(old_key.output);
    CHECK(old_key.exit_code == 0);
    CHECK(old_key.output.find("'predict.velocity_window' is an old key, read as 'prediction.velocity_window'") !=
          std::string::npos);
}

TEST_CASE("eval orientation --skip-start-s: the first seconds of each log are not scored, the filter still runs",
          "[eval][orientation]") {
    REQUIRE(rl("sim --scenario look_around --seconds 12 --seed 1 --out la12.csv").exit_code == 0);
    const auto all = nlohmann::json::parse(rl("eval orientation la12.csv --json").output);
    const auto skipped = nlohmann::json::parse(rl("eval orientation la12.csv --json --skip-start-s 6").output);
    const long n_all = all.at("files")[0].at("samples"), n_skipped = skipped.at("files")[0].at("samples");
    CHECK(n_skipped < n_all);
    CHECK(n_skipped > 0);
    CHECK(skipped.at("skip_start_s") == 6.0);
    CHECK(skipped.at("provenance").at("options").at("skip_start_s") == 6.0);
    // The start-up (north not found yet) is what is left out: the heading error after 6 s is smaller.
    CHECK(skipped.at("files")[0].at("heading_deg").get<double>() < all.at("files")[0].at("heading_deg").get<double>());
    const auto too_long = rl("eval orientation la12.csv --skip-start-s 100");
    CHECK(too_long.exit_code == 1);
    CHECK(too_long.output.find("after --skip-start-s") != std::string::npos);
    CHECK(rl("eval orientation la12.csv --skip-start-s -1").exit_code == 2);
}

TEST_CASE("eval position: --config and --set (unused keys are errors), provenance, the --out folder kept",
          "[eval][provenance]") {
    REQUIRE(rl("sim --scenario seated --seconds 4 --seed 1 --out seated4.csv").exit_code == 0);
    const auto j = nlohmann::json::parse(rl("eval position seated4.csv --no-files --json").output);
    CHECK(j.at("provenance").at("inputs")[0].at("name") == "seated4.csv");
    CHECK(j.at("provenance").at("parameters").contains("torso.torso_length_m"));
    const auto set = rl("eval position seated4.csv --no-files --set torso.torso_length_m=0.5");
    INFO(set.output);
    CHECK(set.exit_code == 0);
    CHECK(set.output.find("  torso.torso_length_m = 0.5 m\n") != std::string::npos);
    const auto unused = rl("eval position seated4.csv --no-files --set prediction.kind=none");
    CHECK(unused.exit_code == 2);
    CHECK(unused.output.find("eval position does not use 'prediction.kind'") != std::string::npos);
    REQUIRE(rl("eval position seated4.csv --out pos").exit_code == 0);
    CHECK(rl("eval position seated4.csv --out pos").exit_code == 2);
    CHECK(rl("eval position seated4.csv --out pos --force").exit_code == 0);
}
