// Issue 29, points 3-4, through the binary: eval prediction refuses a horizon over prediction.max_horizon_s (naming
// it) and honours it when the limit is raised; warns with the rate on a log too sparse for its horizons; takes
// --config, prints its parameters, writes provenance (version, command line, every parameter, each input's name,
// size and SHA-256) and per-file figures; two runs give the same bytes; an existing --out folder is not replaced
// without --force; --set keys the command does not use are errors. The same rules for eval stability (its JSON,
// results.json and results.csv), and eval orientation's per-file PNG of the absolute and the displayed error.
#include <stb_image.h>
#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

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

// The keys of a saved config file that start with one of the prefixes.
std::set<std::string> configKeys(const std::string& file, const std::vector<std::string>& prefixes) {
    std::set<std::string> keys, used;
    flatten(nlohmann::json::parse(slurp(dir() / file)), "", keys);
    for (const auto& k : keys) {
        for (const auto& p : prefixes) {
            if (k.rfind(p, 0) == 0) used.insert(k);
        }
    }
    return used;
}

// A run that must succeed.
riftlab::test::Run runOk(const std::string& args) {
    auto r = rl(args);
    INFO(args << "\n" << r.output);
    REQUIRE(r.exit_code == 0);
    return r;
}

// The file the UI saves (`demo --save-config`), with one parameter changed.
void saveConfig(const std::string& file, const std::string& set) {
    const auto saved = rl("demo --config " + file + " --set " + set + " --save-config");
    INFO(saved.output);
    REQUIRE(saved.exit_code == 0);
}

// The provenance names a version, the command line and the config file.
void checkProvenanceHead(const nlohmann::json& prov, const std::string& config) {
    CHECK_FALSE(prov.at("riftlab_version").get<std::string>().empty());
    CHECK(prov.at("command_line").size() > 5);
    CHECK(prov.at("config_file") == config);
}

// A --set of a key the command does not use is an error (exit 2) saying so.
void checkUnusedKey(const std::string& command, const std::string& set, const std::string& message) {
    const auto unused = rl(command + " --set " + set);
    INFO(unused.output);
    CHECK(unused.exit_code == 2);
    CHECK(unused.output.find(message) != std::string::npos);
}

std::set<std::string> keysOf(const nlohmann::json& object) {
    std::set<std::string> keys;
    for (auto it = object.begin(); it != object.end(); ++it) keys.insert(it.key());
    return keys;
}

// `first` writes results.csv into a new --out folder; `changed`, a different run, into the same folder is refused
// (exit 2 naming it, the file kept) and goes through with --force (the file replaced).
void checkOutFolderKept(const std::string& first, const std::string& changed, const std::string& out) {
    REQUIRE(rl(first + " --out " + out).exit_code == 0);
    const std::string before = slurp(dir() / out / "results.csv");
    auto again = rl(changed + " --out " + out);
    INFO(again.output);
    CHECK(again.exit_code == 2);
    CHECK(again.output.find("--out " + out + " exists and is not empty") != std::string::npos);
    CHECK(slurp(dir() / out / "results.csv") == before);
    CHECK(rl(changed + " --out " + out + " --force").exit_code == 0);
    CHECK(slurp(dir() / out / "results.csv") != before);
}

}  // namespace

TEST_CASE("eval prediction: --config, the parameters printed, provenance, per-file figures, same bytes twice",
          "[eval][provenance]") {
    saveConfig("ui.json", "prediction.adaptive.jerk_gain=0.3");
    const std::string log = simLog();
    REQUIRE(rl("sim --scenario nod --seconds 3 --seed 4 --out nod3.csv").exit_code == 0);
    const std::string cmd = "eval prediction " + log + " nod3.csv --config ui.json --horizon-ms 20,40 --json --out r";
    const auto first = runOk(cmd + " --force");
    const auto j = nlohmann::json::parse(first.output);
    const auto& prov = j.at("provenance");
    checkProvenanceHead(prov, "ui.json");
    CHECK(prov.at("parameters").at("prediction.adaptive.jerk_gain") == 0.3);
    // Every prediction.*, fusion.* and mag_calibration.* parameter of the saved config, and nothing else.
    const std::set<std::string> used = configKeys("ui.json", {"prediction.", "fusion.", "mag_calibration."});
    CHECK(keysOf(prov.at("parameters")) == used);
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
    checkOutFolderKept("eval prediction " + log + " --horizon-ms 20", "eval prediction " + log + " --horizon-ms 40",
                       "kept");

    checkUnusedKey("eval prediction " + log + " --no-files", "display.correction_max_deg_s=30",
                   "eval prediction does not use 'display.correction_max_deg_s' (it uses the prediction.*, fusion.*, "
                   "mag_calibration.* parameters)");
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

TEST_CASE("eval stability: its config passes the checks across keys, as on every other path (issue 30)",
          "[eval][provenance]") {
    // A config file whose SG order is not below its window: refused as by the demo, though stability does not use it.
    {
        std::ofstream f(dir() / "bad_order.json");
        f << R"({"prediction": {"velocity_window": 3, "velocity_order": 5}})";
    }
    const auto bad = rl("eval stability sim:rest:1 --seconds 2 --config bad_order.json");
    INFO(bad.output);
    CHECK(bad.exit_code == 2);
    CHECK(bad.output.find("prediction") != std::string::npos);
    CHECK(rl("demo --config bad_order.json --print-config").exit_code == 2);
    // An old key is named by its new key, and refused as a key stability does not use.
    const auto old_key = rl("eval stability sim:rest:1 --seconds 2 --set predict.velocity_window=9");
    INFO(old_key.output);
    CHECK(old_key.exit_code == 2);
    CHECK(old_key.output.find("does not use 'prediction.velocity_window'") != std::string::npos);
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

namespace {

// Pixels of exactly this colour in rows [y0, y1) of an RGB image.
long countColour(const unsigned char* rgb, int w, int y0, int y1, std::array<unsigned char, 3> c) {
    long n = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < w; ++x) {
            const unsigned char* p = rgb + (static_cast<std::size_t>(y) * w + x) * 3;
            n += p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
        }
    }
    return n;
}

}  // namespace

TEST_CASE("eval orientation --out: per file a PNG of the absolute and the displayed error over time",
          "[eval][orientation]") {
    REQUIRE(rl("sim --scenario look_around --seconds 12 --seed 1 --out la12.csv").exit_code == 0);
    REQUIRE(rl("sim --scenario nod --seconds 6 --seed 4 --ideal --out nod6.csv").exit_code == 0);
    const auto r = rl("eval orientation la12.csv nod6.csv --out o --json");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.output);
    CHECK(j.at("provenance").at("options").at("out") == "o");
    CHECK(j.at("provenance").at("parameters").contains("display.correction_max_deg_s"));  // the display's too
    CHECK(nlohmann::json::parse(slurp(dir() / "o/results.json")) == j);
    // Two panels of 960 x 540: the absolute error (blue) above, the displayed error (orange) below. A series that is
    // empty or all off the plot leaves only its legend swatch (30 x 4 px) in its colour.
    for (const char* name : {"la12", "nod6"}) {
        const fs::path png = dir() / "o" / (std::string("orientation_error_") + name + ".png");
        INFO(png);
        REQUIRE(fs::exists(png));
        int w = 0, h = 0, n = 0;
        unsigned char* px = stbi_load(png.c_str(), &w, &h, &n, 3);
        REQUIRE(px != nullptr);
        CHECK(w == 960);
        CHECK(h == 1080);
        if (w == 960 && h == 1080) {
            CHECK(countColour(px, w, 0, 540, {31, 119, 180}) > 600);
            CHECK(countColour(px, w, 540, 1080, {255, 127, 14}) > 600);
            CHECK(countColour(px, w, 0, 540, {255, 127, 14}) == 0);
            CHECK(countColour(px, w, 540, 1080, {31, 119, 180}) == 0);
        }
        stbi_image_free(px);
    }
    // With ideal sensors what the wearer sees stays within a fraction of a degree of the truth.
    REQUIRE(j.at("files").size() == 2);
    CHECK(j.at("files")[1].at("name") == "nod6");
    CHECK(j.at("files")[1].at("plot") == "o/orientation_error_nod6.png");
    CHECK(j.at("files")[1].at("display_error_rms_deg").get<double>() < 0.5);
    CHECK(j.at("files")[0].at("display_error_rms_deg").get<double>() > 0.0);
    // The folder is not replaced without --force; without --out nothing is written (as before).
    const std::string before = slurp(dir() / "o/orientation_error_la12.png");
    const auto again = rl("eval orientation nod6.csv --out o");
    CHECK(again.exit_code == 2);
    CHECK(again.output.find("--out o exists and is not empty") != std::string::npos);
    CHECK(slurp(dir() / "o/orientation_error_la12.png") == before);
    CHECK(rl("eval orientation nod6.csv --out o --force").exit_code == 0);
    CHECK_FALSE(fs::exists(dir() / "eval-orientation"));
    // Without --out, display.* is not used (a --set of it is an error); with it, it is.
    CHECK(rl("eval orientation nod6.csv --set display.correction_max_deg_s=2").exit_code == 2);
    CHECK(rl("eval orientation nod6.csv --out o2 --set display.correction_max_deg_s=2").exit_code == 0);
}

TEST_CASE("eval stability: --config, parameters printed, provenance in the JSON and the files, same bytes twice",
          "[eval][provenance][stability]") {
    const std::string log = simLog();
    const std::string cmd =
        "eval stability " + log + " sim:rest:1 --seconds 3 --config ui_stab.json --json --quiet --out s";
    saveConfig("ui_stab.json", "display.correction_max_deg_s=2.5");
    const auto first = runOk(cmd + " --force");
    const auto j = nlohmann::json::parse(first.output);
    const auto& prov = j.at("provenance");
    checkProvenanceHead(prov, "ui_stab.json");
    CHECK(prov.at("options").at("seconds") == 3.0);
    CHECK(prov.at("parameters").at("display.correction_max_deg_s") == 2.5);
    // Every fusion.*, display.* and mag_calibration.* parameter of the saved config, and nothing else.
    const std::set<std::string> used = configKeys("ui_stab.json", {"fusion.", "display.", "mag_calibration."});
    CHECK(keysOf(prov.at("parameters")) == used);
    CHECK(used.size() > 50);
    // Each input: a file's name, size and SHA-256 (against sha256sum); a simulated head's name.
    REQUIRE(prov.at("inputs").size() == 2);
    const auto& in = prov.at("inputs")[0];
    CHECK(in.at("name") == log);
    CHECK(in.at("size_bytes") == fs::file_size(dir() / log));
    const auto sum = riftlab::test::runShell("cd '" + dir().string() + "' && sha256sum " + log);
    CHECK(sum.output.substr(0, 64) == in.at("sha256").get<std::string>());
    CHECK(prov.at("inputs")[1].at("name") == "sim:rest:1");
    CHECK(prov.at("inputs")[1].at("sha256").is_null());
    // The files carry the same: results.json is what --json printed, results.csv its provenance and figures.
    const std::string csv = slurp(dir() / "s/results.csv"), json = slurp(dir() / "s/results.json");
    CHECK(nlohmann::json::parse(json) == j);
    CHECK(csv.rfind("# provenance {", 0) == 0);
    CHECK(nlohmann::json::parse(csv.substr(13, csv.find('\n') - 13)) == prov);
    CHECK(csv.find("\nsim4,") != std::string::npos);  // the log's name, as in the table
    CHECK(csv.find("\nsim:rest:1,") != std::string::npos);
    CHECK(csv.find("\npooled,") != std::string::npos);
    const std::string png = slurp(dir() / "s/stability_sim4.png");
    CHECK(png.size() > 1000);
    // A second identical run: the same bytes (there is no time stamp in the results).
    auto second = rl(cmd + " --force");
    REQUIRE(second.exit_code == 0);
    CHECK(second.output == first.output);
    CHECK(slurp(dir() / "s/results.csv") == csv);
    CHECK(slurp(dir() / "s/results.json") == json);
    CHECK(slurp(dir() / "s/stability_sim4.png") == png);
    // The table mode prints how many parameters it used and those not at their defaults, naming the config file.
    auto table = rl("eval stability " + log + " --config ui_stab.json --quiet");
    INFO(table.output);
    CHECK(table.exit_code == 0);
    CHECK(table.output.find("parameters: " + std::to_string(used.size()) +
                            " (fusion.*, display.*, mag_calibration.*; config ui_stab.json, then --set), 1 not at "
                            "their defaults (") != std::string::npos);
    CHECK(table.output.find("  display.correction_max_deg_s = 2.5 deg/s\n") != std::string::npos);
}

TEST_CASE("eval stability: an existing --out folder is not replaced without --force, unused --set keys are errors",
          "[eval][provenance][stability]") {
    const std::string log = simLog();
    checkOutFolderKept("eval stability " + log + " --quiet", "eval stability " + log + " --window-ms 50 --quiet",
                       "kept");
    checkUnusedKey("eval stability " + log, "prediction.kind=none",
                   "eval stability does not use 'prediction.kind' (it uses the fusion.*, display.*, mag_calibration.* "
                   "parameters)");
    CHECK(rl("eval stability " + log + " --set fusion.x=1").exit_code == 2);
    CHECK(rl("eval stability " + log + " --set display.correction_max_deg_s=2 --quiet").exit_code == 0);
}
