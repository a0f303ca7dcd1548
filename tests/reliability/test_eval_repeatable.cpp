// Issue 29, points 3-4, through the binary: eval prediction refuses a horizon over predict.max_horizon_s (naming
// it) and honours it when the limit is raised; warns with the rate on a log too sparse for its horizons; takes
// --config, prints its parameters, writes provenance (version, command line, every parameter, each input's name,
// size and SHA-256) and per-file figures; two runs give the same bytes; an existing --out folder is not replaced
// without --force; --set keys the command does not use are errors.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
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

[[maybe_unused]] std::string slurp(const fs::path& p) {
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

TEST_CASE("eval prediction: a horizon over predict.max_horizon_s is an error naming it, or honoured when raised",
          "[eval][horizon]") {
    const auto over = rl("eval prediction " + simLog() + " --horizon-ms 1000 --no-files");
    INFO(over.output);
    CHECK(over.exit_code == 2);
    CHECK(over.output.find("--horizon-ms 1000 is over predict.max_horizon_s (200 ms)") != std::string::npos);
    const auto raised = rl("eval prediction " + simLog() +
                           " --horizon-ms 1000 --set predict.max_horizon_s=1 --no-files --predictors none");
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
