// The bad-input suite (issue 18, docs/reliability.md): the real riftlab binary run over bad inputs and faults made at
// test time -- logs, raw report files, configs, options, a full disk (RLIMIT_FSIZE always; a 64 kB tmpfs when mount
// is permitted), signals. Each row states the exit code and a fragment of the output it expects; after every row no
// temporary file of app/common/atomic_file.hpp may be left, no crash (a signal) and no hang (a 60 s limit). Files a row
// marks precious must be byte-identical afterwards. Each group prints its case count.
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/reliability/reliability_support.hpp"
#include "tracker/log/log_reader.hpp"
#include "tracker/log/log_writer.hpp"

namespace fs = std::filesystem;

namespace {

using riftlab::test::slurp;
using riftlab::test::spit;

struct Case {
    std::string name;
    std::vector<std::string> args;  // "{D}" is the case's folder, "{F}" the shared fixtures' folder
    int want_rc = 0;
    std::string want_text;  // must appear in stdout + stderr
    std::function<void(const fs::path&)> setup;
    // Extra checks after the run: "" when fine, else what is wrong.
    std::function<std::string(const fs::path&, const std::string&)> check;
    std::vector<std::string> precious;  // files (in the case folder) that must not change
    long fsize_limit = 0;               // RLIMIT_FSIZE for the child: writes past it fail with EFBIG
    int signal = 0;                     // sent once `signal_when` (a file in the case folder) has grown
    std::string signal_when;
    long signal_min_bytes = 1;
};

struct RunResult {
    int rc = 0;  // exit status, or -signal when killed by one
    bool timed_out = false;
    std::string output;
};

fs::path suiteRoot() {
    static const fs::path root = [] {
        fs::path p = fs::temp_directory_path() / ("riftlab_bad_inputs_" + std::to_string(::getpid()));
        fs::remove_all(p);
        fs::create_directories(p);
        return p;
    }();
    return root;
}
fs::path fixtures() { return suiteRoot() / "fixtures"; }

std::string expand(std::string a, const fs::path& dir) {
    for (auto [key, val] : {std::pair<std::string, std::string>{"{D}", dir.string()}, {"{F}", fixtures().string()}}) {
        for (std::size_t i; (i = a.find(key)) != std::string::npos;) a.replace(i, key.size(), val);
    }
    return a;
}

RunResult run(const std::vector<std::string>& args, const fs::path& dir, long fsize_limit = 0, int sig = 0,
              const std::string& sig_when = "", long sig_min_bytes = 1) {
    const fs::path out_file = dir / ".riftlab_output";
    std::vector<std::string> full = {RIFTLAB_APP_EXE};
    for (const auto& a : args) full.push_back(expand(a, dir));
    const pid_t pid = riftlab::test::spawnInDir(full, dir, out_file, "", [fsize_limit] {
        if (fsize_limit > 0) {
            ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG, as on a full disk
            rlimit rl{static_cast<rlim_t>(fsize_limit), static_cast<rlim_t>(fsize_limit)};
            ::setrlimit(RLIMIT_FSIZE, &rl);
        }
    });
    RunResult r;
    const auto start = std::chrono::steady_clock::now();
    bool sent = false;
    int status = 0;
    for (;;) {
        const pid_t w = ::waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (sig && !sent) {
            std::error_code ec;
            const auto size = fs::file_size(dir / sig_when, ec);
            if ((!ec && static_cast<long>(size) >= sig_min_bytes) || elapsed > 30.0) {
                ::kill(pid, sig);
                sent = true;
            }
        }
        if (elapsed > 60.0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            r.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(sig ? 2 : 5));
    }
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    r.output = slurp(out_file);
    fs::remove(out_file);
    return r;
}

// A temporary file of AtomicFile ("NAME.tmp-XXXXXX") left anywhere under dir: a half-written output.
std::string leftoverTemp(const fs::path& dir) {
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it) {
        const std::string name = it->path().filename().string();
        if (name.find(".tmp-") != std::string::npos) return it->path().string();
    }
    return "";
}

// Runs every case; returns the failures (one line each) and prints the count.
std::vector<std::string> runCases(const std::string& group, const std::vector<Case>& cases) {
    std::vector<std::string> failures;
    const auto t0 = std::chrono::steady_clock::now();
    int index = 0;
    for (const Case& c : cases) {
        const fs::path dir = suiteRoot() / (group + "_" + std::to_string(index++));
        fs::create_directories(dir / "xdg");
        if (c.setup) c.setup(dir);
        std::vector<std::string> before;
        for (const auto& p : c.precious) before.push_back(slurp(dir / p));
        const RunResult r = run(c.args, dir, c.fsize_limit, c.signal, c.signal_when, c.signal_min_bytes);
        std::string why;
        if (r.timed_out)
            why = "hung (killed after 60 s)";
        else if (r.rc < 0)
            why = "crashed with signal " + std::to_string(-r.rc);
        else if (r.rc != c.want_rc)
            why = "exit " + std::to_string(r.rc) + ", expected " + std::to_string(c.want_rc);
        else if (r.output.find(expand(c.want_text, dir)) == std::string::npos) {
            why = "output lacks '" + expand(c.want_text, dir) + "'";
        } else if (const std::string t = leftoverTemp(dir); !t.empty()) {
            why = "half-written temporary file left: " + t;
        }
        for (std::size_t i = 0; why.empty() && i < c.precious.size(); ++i) {
            if (slurp(dir / c.precious[i]) != before[i]) why = c.precious[i] + " was changed";
        }
        if (why.empty() && c.check) why = c.check(dir, r.output);
        if (!why.empty()) {
            std::string out = r.output.substr(0, 600);
            failures.push_back(group + " #" + std::to_string(index - 1) + " '" + c.name + "': " + why +
                               "\n    output: " + out);
        }
        fs::remove_all(dir);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "bad-input suite [" << group << "]: " << cases.size() << " cases, " << failures.size() << " failed, "
              << s << " s" << std::endl;
    return failures;
}

void report(const std::vector<std::string>& failures) {
    for (const auto& f : failures) UNSCOPED_INFO(f);
    CHECK(failures.empty());
}

// --- fixtures, made once: a simulated log, a raw report recording, a log in uT for calibrate ---

void makeFixtures() {
    static bool made = false;
    if (made) return;
    made = true;
    fs::create_directories(fixtures());
    RunResult r =
        run({"sim", "--scenario", "fast_back_and_forth", "--seconds", "3", "--out", "{F}/good.csv"}, fixtures());
    REQUIRE(r.rc == 0);
    r = run({"record", "--source", "emulator", "--seconds", "1", "--raw", "--out", "{F}/base.csv"}, fixtures());
    REQUIRE(r.rc == 0);
    // 120 s at 200 Hz turning through every direction, magnetometer in uT: 50 uT field, hard iron (20, -10, 5) uT.
    riftlab::tracker::log::ImuLogWriter w;
    REQUIRE(w.open((fixtures() / "ut.csv").string(), "uT", riftlab::tracker::log::GroundTruthFrame::kNone));
    for (int i = 0; i < 24000; ++i) {
        const double t = i / 200.0;
        const double az = 0.7 * t, el = std::asin(std::sin(0.13 * t) * 0.97);
        riftlab::tracker::log::LogRecord rec;
        rec.sample.t_s = t;
        rec.sample.gyro_imu = Eigen::Vector3d(0.1, 0.2, 0.0);
        rec.sample.accel_imu = Eigen::Vector3d(0, 9.81, 0);
        rec.sample.mag_imu =
            50.0 * Eigen::Vector3d(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az)) +
            Eigen::Vector3d(20, -10, 5);
        REQUIRE(w.append(rec));
    }
    REQUIRE(w.close());
}

std::string goodLog() { return slurp(fixtures() / "good.csv"); }
std::vector<std::string> rawLines() {
    std::vector<std::string> lines;
    std::istringstream in(slurp(fixtures() / "base.csv.raw"));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
}
std::string joinLines(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
}
// The log's text up to and including the header line (metadata + column names), and its data lines.
std::pair<std::string, std::vector<std::string>> splitLog(const std::string& text) {
    std::istringstream in(text);
    std::string head;
    std::vector<std::string> data;
    for (std::string l; std::getline(in, l);) {
        if (data.empty() && (l.empty() || l[0] == '#' || l[0] == 't')) {
            head += l + "\n";
        } else {
            data.push_back(l);
        }
    }
    return {head, data};
}
// The log with column `col` (0-based) of data line `line` replaced by `value`.
std::string logWithValue(std::size_t line, int col, const std::string& value) {
    auto [head, data] = splitLog(goodLog());
    std::string& l = data.at(line);
    std::size_t b = 0;
    for (int c = 0; c < col; ++c) b = l.find(',', b) + 1;
    const std::size_t e = l.find(',', b);
    l.replace(b, e - b, value);
    return head + joinLines(data);
}

auto writes(const std::string& name, std::function<std::string()> content) {
    return [name, content](const fs::path& d) { spit(d / name, content()); };
}
auto exists(const std::string& name, bool want) {
    return [name, want](const fs::path& d, const std::string&) -> std::string {
        return fs::exists(d / name) == want ? "" : name + (want ? " is missing" : " exists and should not");
    };
}

}  // namespace

TEST_CASE("bad inputs: numeric options refuse NaN, infinity and overflow with exit 2 (item 14)",
          "[reliability][bad-inputs]") {
    makeFixtures();
    std::vector<Case> cases;
    const std::vector<std::vector<std::string>> options = {
        {"record", "--source", "emulator", "--out", "r.csv", "--seconds"},
        {"record", "--source", "raw:{F}/base.csv.raw", "--out", "r.csv", "--seconds"},
        {"sim", "--out", "s.csv", "--seconds"},
        {"sim", "--out", "s.csv", "--start-heading-deg"},
        {"demo", "--headless", "--frames", "1", "--seconds"},
        {"calibrate", "--source", "sim", "--dry-run", "--seconds"},
        {"eval", "prediction", "{F}/good.csv", "--no-files", "--skip-start-s"},
        {"eval", "prediction", "{F}/good.csv", "--no-files", "--rest-speed"},
        {"eval", "prediction", "{F}/good.csv", "--no-files", "--plot-window-s"},
        {"eval", "prediction", "{F}/good.csv", "--no-files", "--horizon-ms"},
        {"eval", "stability", "sim:rest:1", "--seconds", "2", "--world-window-ms"},
        {"render", "--headless", "--out", "x.png", "--ipd"},
        {"render", "--headless", "--out", "x.png", "--render-scale"},
    };
    for (const auto& o : options) {
        for (const char* v : {"nan", "-inf", "1e999"}) {
            Case c;
            c.args = o;
            c.args.push_back(v);
            c.name = o[0] + " " + o.back() + " " + v;
            c.want_rc = 2;
            c.check = exists(o[0] == "record" ? "r.csv" : o[0] == "sim" ? "s.csv" : "x.png", false);
            cases.push_back(c);
        }
    }
    // Numbers that overflow their type or leave the allowed range.
    cases.push_back({"--frames overflow", {"demo", "--headless", "--frames", "99999999999"}, 2, "--frames"});
    cases.push_back({"--png-every negative", {"demo", "--headless", "--png-every", "-1"}, 2, "--png-every"});
    cases.push_back({"--width overflow", {"render", "--headless", "--out", "x.png", "--width", "1e9"}, 2, "--width"});
    cases.push_back({"record --seconds over the cap",
                     {"record", "--source", "emulator", "--out", "r.csv", "--seconds", "1e7"},
                     2,
                     "1e6"});
    // Issue 27 item 8: a part over an hour would give a log over the reader's 2 GiB limit.
    cases.push_back({"record --part-seconds over an hour",
                     {"record", "--source", "emulator", "--out", "r.csv", "--seconds", "10", "--part-seconds", "3601"},
                     2,
                     "in [1, 3600] s"});
    cases.push_back({"sim --seconds 1e300", {"sim", "--out", "s.csv", "--seconds", "1e300"}, 2, "3600"});
    // Issue 27 item 8 for sim too: over an hour its log would pass the reader's 2 GiB.
    cases.push_back({"sim --seconds over an hour", {"sim", "--out", "s.csv", "--seconds", "3601"}, 2, "3600"});
    cases.push_back({"--seconds 0", {"sim", "--out", "s.csv", "--seconds", "0"}, 2, "--seconds"});
    cases.push_back({"--seed not a number", {"sim", "--out", "s.csv", "--seed", "x"}, 2, "--seed"});
    // Issue 27: seeds neither wrap nor clamp.
    cases.push_back({"--seed -1", {"sim", "--out", "s.csv", "--seed", "-1"}, 2, "not a seed"});
    cases.push_back({"--seed 2^64", {"sim", "--out", "s.csv", "--seed", "18446744073709551616"}, 2, "not a seed"});
    cases.push_back({"demo --seed 1e3", {"demo", "--headless", "--frames", "1", "--seed", "1e3"}, 2, "not a seed"});
    report(runCases("options", cases));
}

TEST_CASE("bad inputs: commands, sources and conflicting options (items 9, 16)", "[reliability][bad-inputs]") {
    makeFixtures();
    std::vector<Case> cases = {
        {"unknown subcommand named", {"frobnicate"}, 2, "unknown subcommand 'frobnicate'"},
        {"unknown eval subcommand named", {"eval", "frob"}, 2, "unknown subcommand 'frob'"},
        {"sim:nonexistent",
         {"demo", "--headless", "--frames", "1", "--source", "sim:nonexistent"},
         2,
         "unknown scenario"},
        {"unknown source", {"demo", "--headless", "--frames", "1", "--source", "bogus"}, 2, "unknown source"},
        {"replay: without a file",
         {"demo", "--headless", "--frames", "1", "--source", "replay:"},
         2,
         "needs a file name"},
        {"--replay with --source",
         {"demo", "--headless", "--replay", "{F}/good.csv", "--source", "sim"},
         2,
         "excludes"},
        {"--print-config with --save-config", {"demo", "--print-config", "--save-config"}, 2, "excludes"},
        {"record --raw-out without --raw",
         {"record", "--source", "emulator", "--seconds", "1", "--out", "r.csv", "--raw-out", "r.raw"},
         2,
         "--raw-out needs --raw"},
        {"record unknown source",
         {"record", "--source", "bogus", "--seconds", "1", "--out", "r.csv"},
         2,
         "--source must be"},
        {"record --raw with raw:FILE",
         {"record", "--source", "raw:{F}/base.csv.raw", "--raw", "--seconds", "1", "--out", "r.csv"},
         2,
         "--raw needs a device"},
        {"item 9: demo --headless --frames 0", {"demo", "--headless", "--frames", "0"}, 2, "--frames 0"},
        {"item 9: render --headless --frames 0",
         {"render", "--headless", "--source", "sim", "--frames", "0", "--out", "o"},
         2,
         "--frames 0"},
        {"low item: an eye buffer over the GL's largest texture names the limit, not a raw status",
         {"render", "--headless", "--width", "8192", "--height", "8192", "--render-scale", "4", "--out", "big.png"},
         1,
         "over this OpenGL's largest"},
        {"eval orientation: tilt+yaw with --mag off",
         {"eval", "orientation", "{F}/good.csv", "--mag", "off", "--correction", "tilt+yaw"},
         2,
         "needs the magnetometer"},
        {"unknown predictor",
         {"eval", "prediction", "{F}/good.csv", "--predictors", "psychic", "--no-files"},
         2,
         "unknown predictor"},
        {"horizon 0 ms", {"eval", "prediction", "{F}/good.csv", "--horizon-ms", "0", "--no-files"}, 2, "horizons"},
    };
    report(runCases("commands", cases));
}

TEST_CASE("bad inputs: config files and --set (items 1, 8, 11)", "[reliability][bad-inputs]") {
    makeFixtures();
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const std::string deep_arg = std::string(50000, '[') + std::string(50000, ']');
    std::vector<Case> cases = {
        {"item 1: config nested 100000 deep",
         {"demo", "--config", "d.json", "--print-config"},
         2,
         "must be an object",
         writes("d.json", [&] { return "{\"neck\": " + deep + "}"; })},
        {"item 1: value nested 100000 deep",
         {"demo", "--config", "d.json", "--print-config"},
         2,
         "neck.ipd_m",
         writes("d.json", [&] { return "{\"neck\": {\"ipd_m\": " + deep + "}}"; })},
        {"item 1: --set nested 50000 deep",
         {"demo", "--set", "neck.ipd_m=" + deep_arg, "--print-config"},
         2,
         "neck.ipd_m"},
        {"item 1: top level nested",
         {"demo", "--config", "d.json", "--print-config"},
         2,
         "top level",
         writes("d.json", [&] { return deep; })},
        {"item 8: --config /dev/zero", {"demo", "--config", "/dev/zero", "--print-config"}, 2, "not a regular file"},
        {"item 8: --config /dev/full --save-config",
         {"demo", "--config", "/dev/full", "--save-config"},
         2,
         "not a regular file"},
        {"config is a folder", {"demo", "--config", "{D}", "--print-config"}, 2, "a folder"},
        {"config is a FIFO",
         {"demo", "--config", "p.json", "--print-config"},
         2,
         "FIFO",
         [](const fs::path& d) { ::mkfifo((d / "p.json").c_str(), 0644); }},
        {"config over 1 MiB",
         {"demo", "--config", "big.json", "--print-config"},
         2,
         "over the limit",
         writes("big.json", [] { return "{" + std::string(1100000, ' ') + "}"; })},
        {"config missing", {"demo", "--config", "missing.json", "--print-config"}, 2, "not found"},
        {"config empty",
         {"demo", "--config", "e.json", "--print-config"},
         2,
         "not valid JSON",
         writes("e.json", [] { return ""; })},
        {"config truncated",
         {"demo", "--config", "t.json", "--print-config"},
         2,
         "not valid JSON",
         writes("t.json", [] { return "{\"app\": {\"frame_rate_hz\": 6"; })},
        {"config array",
         {"demo", "--config", "a.json", "--print-config"},
         2,
         "top level",
         writes("a.json", [] { return "[1,2]"; })},
        {"config invalid UTF-8",
         {"demo", "--config", "u.json", "--print-config"},
         2,
         "not valid JSON",
         writes("u.json", [] { return "{\"app\": {\"sim_scenario\": \"\xff\xfe\"}}"; })},
        {"config NUL byte",
         {"demo", "--config", "n.json", "--print-config"},
         2,
         "not valid JSON",
         writes("n.json", [] { return std::string("{\"app\"\0: {}}", 12); })},
        {"config 1e999",
         {"demo", "--config", "o.json", "--print-config"},
         2,
         "overflow",
         writes("o.json", [] { return "{\"app\": {\"frame_rate_hz\": 1e999}}"; })},
        {"config cross-field in the file",
         {"demo", "--config", "x.json", "--print-config"},
         2,
         "Savitzky-Golay",
         writes("x.json", [] { return "{\"predict\": {\"velocity_window\": 2, \"velocity_order\": 4}}"; })},
        {"item 11: --set window 2 order 4",
         {"demo", "--set", "prediction.velocity_window=2", "--set", "prediction.velocity_order=4", "--print-config"},
         2,
         "Savitzky-Golay"},
        {"item 11: --set window 3 order 5",
         {"demo", "--set", "prediction.velocity_window=3", "--set", "prediction.velocity_order=5", "--print-config"},
         2,
         "Savitzky-Golay"},
        {"item 11: --save-config refuses the cross-field error",
         {"demo", "--config", "c.json", "--set", "prediction.velocity_window=2", "--set", "prediction.velocity_order=4",
          "--save-config"},
         2,
         "Savitzky-Golay",
         {},
         exists("c.json", false)},
        {"--set nan", {"demo", "--set", "app.frame_rate_hz=nan", "--print-config"}, 2, "app.frame_rate_hz"},
        {"--set inf", {"demo", "--set", "app.frame_rate_hz=inf", "--print-config"}, 2, "app.frame_rate_hz"},
        {"--set 1e999", {"demo", "--set", "app.frame_rate_hz=1e999", "--print-config"}, 2, "app.frame_rate_hz"},
        {"--set out of range", {"demo", "--set", "app.frame_rate_hz=0", "--print-config"}, 2, "out of range"},
        {"--set unknown key", {"demo", "--set", "app.frame_rate=30", "--print-config"}, 2, "did you mean"},
        {"--set not KEY=VALUE", {"demo", "--set", "app.frame_rate_hz", "--print-config"}, 2, "KEY=VALUE"},
        {"--set int overflow",
         {"demo", "--set", "app.headless_frames=99999999999999999999999", "--print-config"},
         2,
         "app.headless_frames"},
        {"--set wrong array size", {"demo", "--set", "mag_calibration.offset=1,2", "--print-config"}, 2, "needs 3"},
        {"--save-config to a folder", {"demo", "--config", "{D}", "--save-config"}, 2, "a folder"},
        {"issue 27: a config another program wrote (byte-order mark, CRLF) reads",
         {"demo", "--config", "w.json", "--print-config"},
         0,
         "37 Hz",
         writes("w.json", [] { return "\xEF\xBB\xBF{\r\n  \"app\": {\"frame_rate_hz\": 37}\r\n}\r\n"; })},
        {"--save-config keeps the old file when the write fails",
         {"demo", "--config", "keep.json", "--set", "app.frame_rate_hz=30", "--save-config"},
         1,
         "keep.json",
         [](const fs::path& d) {
             spit(d / "keep.json", "{\"app\": {\"frame_rate_hz\": 50}}\n");
             ::chmod(d.c_str(), 0555);  // the folder is read-only: no temporary file can be made
         },
         [](const fs::path& d, const std::string&) -> std::string {
             ::chmod(d.c_str(), 0755);
             return slurp(d / "keep.json") == "{\"app\": {\"frame_rate_hz\": 50}}\n" ? "" : "keep.json changed";
         }},
    };
    if (::geteuid() == 0) cases.pop_back();  // root writes into a read-only folder: that row cannot fail there
    report(runCases("config", cases));
}

TEST_CASE("bad inputs: logs (items 3, 6, 7, 15)", "[reliability][bad-inputs]") {
    makeFixtures();
    struct Bad {
        std::string name;
        std::function<void(const fs::path&)> setup;
        std::string fragment;
    };
    const auto header_only = [] { return splitLog(goodLog()).first; };
    const auto one_sample = [] {
        auto [h, d] = splitLog(goodLog());
        return h + d.at(0) + "\n";
    };
    const std::vector<Bad> bad = {
        {"item 7: header only", writes("l.csv", header_only), ""},
        {"item 6: gyro 1e155", writes("l.csv", [] { return logWithValue(100, 1, "1e155"); }), "beyond any"},
        {"item 6: gyro -1e300", writes("l.csv", [] { return logWithValue(5, 2, "-1e300"); }), "beyond any"},
        {"item 6: accel 1e200", writes("l.csv", [] { return logWithValue(50, 4, "1e200"); }), "beyond any"},
        {"time gap of 1e7 s",
         writes("l.csv",
                [] {
                    auto [h, d] = splitLog(goodLog());
                    std::string last = d.back();
                    last.replace(0, last.find(','), "10000000");
                    return h + joinLines(d) + last + "\n";
                }),
         "time gap"},
        {"item 8: /dev/zero", [](const fs::path& d) { fs::create_symlink("/dev/zero", d / "l.csv"); },
         "not a regular file"},
        {"a folder", [](const fs::path& d) { fs::create_directory(d / "l.csv"); }, ""},
        {"a FIFO", [](const fs::path& d) { ::mkfifo((d / "l.csv").c_str(), 0644); }, "FIFO"},
        {"binary garbage", writes("l.csv", [] { return std::string("\x89PNG\r\n\x1a\n\0\0\0", 11); }), "l.csv"},
        {"gyro nan", writes("l.csv", [] { return logWithValue(10, 1, "nan"); }), "not finite"},
        {"time backwards", writes("l.csv", [] { return logWithValue(10, 0, "0.0001"); }), "backwards"},
    };
    std::vector<Case> cases;
    const std::vector<std::vector<std::string>> commands = {
        {"eval", "prediction", "--out", "ep", "l.csv"},
        {"eval", "orientation", "l.csv"},
        {"eval", "position", "--out", "pos", "l.csv"},
        {"demo", "--headless", "--frames", "2", "--png-every", "0", "--out", "dm", "--source", "replay:l.csv"},
        {"calibrate", "--log", "l.csv", "--config", "c.json"},
    };
    for (const auto& cmd : commands) {
        for (const Bad& b : bad) {
            Case c;
            c.name = cmd[0] + " " + cmd[1] + ": " + b.name;
            c.args = cmd;
            c.want_rc = 1;
            c.want_text = b.fragment;
            c.setup = b.setup;
            c.check = [](const fs::path& d, const std::string& out) -> std::string {
                if (fs::exists(d / "ep/results.csv")) return "ep/results.csv written";
                if (fs::exists(d / "c.json")) return "c.json written";
                if (out.find("wrote") != std::string::npos) return "says 'wrote'";
                return "";
            };
            cases.push_back(c);
        }
    }
    // Item 15: one sample, or a window with nothing to plot: no all-zero results.csv left behind.
    cases.push_back({"item 15: one-sample log",
                     {"eval", "prediction", "--out", "ep", "one.csv"},
                     1,
                     "no samples to score",
                     writes("one.csv", one_sample),
                     exists("ep/results.csv", false)});
    cases.push_back({"item 15: --plot-window-s -3",
                     {"eval", "prediction", "--out", "ep", "--plot-window-s", "-3", "{F}/good.csv"},
                     2,
                     "--plot-window-s",
                     {},
                     exists("ep/results.csv", false)});
    // Item 7: one file without anything scored turns a multi-file mean into NaN: an error naming that file.
    cases.push_back({"item 7: a header-only file among good ones",
                     {"eval", "orientation", "{F}/good.csv", "h.csv"},
                     1,
                     "h.csv",
                     writes("h.csv", header_only)});
    // Issue 27: a log another program wrote with Windows line endings reads, every sample scored.
    cases.push_back({"issue 27: a log with CRLF line endings",
                     {"eval", "orientation", "crlf.csv", "--json"},
                     0,
                     "\"samples\": 3000",
                     writes("crlf.csv", [] {
                         std::string text;
                         for (const char ch : goodLog()) text += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
                         return text;
                     })});
    // Item 3: an old results.csv survives a failed evaluation.
    cases.push_back({"item 3: old results.csv kept",
                     {"eval", "prediction", "--out", "ep", "one.csv"},
                     1,
                     "no samples",
                     [&](const fs::path& d) {
                         spit(d / "one.csv", one_sample());
                         fs::create_directory(d / "ep");
                         spit(d / "ep/results.csv", "precious\n");
                     },
                     {},
                     {"ep/results.csv"}});
    report(runCases("logs", cases));
}

TEST_CASE("bad inputs: raw report files and record (items 3, 4, 5, 8, 13)", "[reliability][bad-inputs]") {
    makeFixtures();
    const auto raw_with = [](std::function<void(std::vector<std::string>&)> change) {
        return [change](const fs::path& d) {
            auto lines = rawLines();
            change(lines);
            spit(d / "in.raw", joinLines(lines));
        };
    };
    const auto hexOf = [](std::string& line) -> std::string& {
        static std::string dummy;
        (void)dummy;
        return line;
    };
    (void)hexOf;
    // Replaces hex characters [from, from + len) of the report in line i (the third column).
    const auto setHex = [](std::string& line, std::size_t from, const std::string& hex) {
        const std::size_t c = line.find(',', line.find(',') + 1) + 1;
        line.replace(c + from, hex.size(), hex);
    };
    const std::string precious = "precious recording\n";
    const auto with_precious = [&](std::function<void(const fs::path&)> more) {
        return [more, precious](const fs::path& d) {
            spit(d / "out.csv", precious);
            if (more) more(d);
        };
    };
    const std::vector<std::string> rec = {"record", "--seconds", "5", "--out", "out.csv", "--source", "raw:in.raw"};
    std::vector<Case> cases = {
        {"item 4: count 0xff in two reports records a readable log", rec, 0, "recorded", raw_with([&](auto& l) {
             setHex(l[100], 2, "ff");
             setHex(l[400], 2, "ff");
         }),
         [](const fs::path& d, const std::string&) -> std::string {
             auto log = riftlab::tracker::log::readImuLog((d / "out.csv").string());
             return log ? "" : "out.csv does not read back: " + log.error().message;
         }},
        {"low item: every report twice in a row records the log and says so", rec, 0, "duplicate reports skipped",
         raw_with([](auto& l) {
             std::vector<std::string> doubled(l.begin(), l.begin() + 2);
             for (std::size_t i = 2; i < l.size(); ++i) {
                 doubled.push_back(l[i]);
                 doubled.push_back(l[i]);
             }
             l = doubled;
         }),
         [](const fs::path& d, const std::string&) -> std::string {
             auto log = riftlab::tracker::log::readImuLog((d / "out.csv").string());
             if (!log) return "out.csv does not read back: " + log.error().message;
             const std::size_t reports = rawLines().size() - 2;  // one sample per report (the emulator's 1 kHz)
             return log->records.size() + 2 >= reports
                        ? ""
                        : std::to_string(log->records.size()) + " samples from " + std::to_string(reports) + " reports";
         }},
        {"issue 27: a raw file another program wrote with CRLF line endings records", rec, 0, "recorded",
         writes("in.raw",
                [] {
                    std::string text;
                    for (const auto& l : rawLines()) text += l + "\r\n";
                    return text;
                }),
         exists("out.csv", true)},
        {"issue 27: a raw file with a byte-order mark records", rec, 0, "recorded",
         writes("in.raw", [] { return "\xEF\xBB\xBF" + joinLines(rawLines()); }), exists("out.csv", true)},
        {"item 13: all device timestamps zero",
         rec,
         1,
         "do not advance",
         with_precious(raw_with([&](auto& l) {
             for (std::size_t i = 2; i < l.size(); ++i) setHex(l[i], 4, "0000");
         })),
         {},
         {"out.csv"}},
        {"item 8: raw:/dev/zero",
         {"record", "--seconds", "5", "--out", "out.csv", "--source", "raw:/dev/zero"},
         1,
         "not a regular file",
         with_precious({}),
         {},
         {"out.csv"}},
        {"item 3: raw file missing, old recording kept", rec, 1, "in.raw", with_precious({}), {}, {"out.csv"}},
        {"raw: a folder",
         {"record", "--seconds", "5", "--out", "out.csv", "--source", "raw:{D}"},
         1,
         "a folder",
         with_precious({}),
         {},
         {"out.csv"}},
        {"raw: header only",
         rec,
         1,
         "no reports",
         with_precious(raw_with([](auto& l) { l.resize(2); })),
         {},
         {"out.csv"}},
        {"raw: not a raw file",
         rec,
         1,
         "not a riftlab raw",
         with_precious(writes("in.raw", [] { return "x\n"; })),
         {},
         {"out.csv"}},
        {"raw: bad hex",
         rec,
         1,
         "bad hex",
         with_precious(raw_with([&](auto& l) { setHex(l[5], 0, "zz"); })),
         {},
         {"out.csv"}},
        {"raw: odd hex length",
         rec,
         1,
         "hex bytes",
         with_precious(raw_with([](auto& l) { l[5] += "0"; })),
         {},
         {"out.csv"}},
        {"raw: session overflow",
         rec,
         1,
         "bad session",
         with_precious(
             raw_with([](auto& l) { l[5] = "0.01,99999999999999999999," + l[5].substr(l[5].rfind(',') + 1); })),
         {},
         {"out.csv"}},
        {"raw: time nan",
         rec,
         1,
         "bad time",
         with_precious(raw_with([](auto& l) { l[5] = "nan" + l[5].substr(l[5].find(',')); })),
         {},
         {"out.csv"}},
        {"raw: time 1e300",
         rec,
         1,
         "outside",
         with_precious(raw_with([](auto& l) { l.back() = "1e300" + l.back().substr(l.back().find(',')); })),
         {},
         {"out.csv"}},
        {"raw: time negative",
         rec,
         1,
         "outside",
         with_precious(raw_with([](auto& l) { l[2] = "-1" + l[2].substr(l[2].find(',')); })),
         {},
         {"out.csv"}},
        {"raw: time backwards",
         rec,
         1,
         "backwards",
         with_precious(raw_with([](auto& l) { l[50] = "0.0001" + l[50].substr(l[50].find(',')); })),
         {},
         {"out.csv"}},
        {"raw: truncated last line is dropped", rec, 0, "recorded", raw_with([](auto& l) { l.back().resize(20); }),
         exists("out.csv", true)},
        {"raw file over the size limit", rec, 1, "over the limit",
         [](const fs::path& d) {
             spit(d / "in.raw", "# riftlab-dk1-raw 1\n");
             ::truncate((d / "in.raw").c_str(), (off_t(1) << 30) + 1);  // sparse: no disk used
         }},
        {"item 5: --out and --raw-out the same file",
         {"record", "--source", "emulator", "--seconds", "1", "--out", "same.csv", "--raw", "--raw-out", "same.csv"},
         2,
         "same file",
         {},
         exists("same.csv", false)},
        {"item 5: the same file through ./",
         {"record", "--source", "emulator", "--seconds", "1", "--out", "same.csv", "--raw", "--raw-out", "./same.csv"},
         2,
         "same file"},
        {"--out is the raw input",
         {"record", "--seconds", "1", "--out", "in.raw", "--source", "raw:in.raw"},
         2,
         "raw file being read",
         raw_with([](auto&) {}),
         {},
         {"in.raw"}},
        {"--out is a folder",
         {"record", "--source", "emulator", "--seconds", "1", "--out", "{D}"},
         2,
         "not a regular file"},
        {"--out is /dev/null: written directly, not replaced (issue 27 item 1)",
         {"record", "--source", "emulator", "--seconds", "1", "--out", "/dev/null"},
         0,
         "recorded",
         {},
         [](const fs::path&, const std::string&) -> std::string {
             return fs::is_character_file("/dev/null") ? "" : "/dev/null replaced";
         }},
        {"--out in a missing folder",
         {"record", "--source", "emulator", "--seconds", "1", "--out", "no/such.csv"},
         1,
         "no/such.csv"},
        {"item 3: record from the device with no Rift keeps the old file",
         {"record", "--source", "device", "--seconds", "1", "--out", "out.csv"},
         1,
         "",
         with_precious({}),
         {},
         {"out.csv"}},
    };
    report(runCases("raw", cases));
}

TEST_CASE("bad inputs: a full disk (item 2)", "[reliability][bad-inputs]") {
    makeFixtures();
    // RLIMIT_FSIZE: a write past 4 kB fails with EFBIG, exactly as on a full disk (the error text differs).
    const long limit = 4096;
    std::vector<Case> cases = {
        {"demo --headless PNG frames",
         {"demo", "--headless", "--frames", "3", "--out", "dm"},
         1,
         "File too large",
         {},
         exists("dm/frame_0000.png", false),
         {},
         limit},
        {"demo --headless frames.csv",
         {"demo", "--headless", "--frames", "300", "--png-every", "0", "--out", "dm"},
         1,
         "frames.csv",
         {},
         exists("dm/frames.csv", false),
         {},
         limit},
        {"eval prediction --out",
         {"eval", "prediction", "--out", "ep", "{F}/good.csv"},
         1,
         "File too large",
         {},
         exists("ep/results.csv", false),
         {},
         limit},
        {"eval position --out",
         {"eval", "position", "--out", "pos", "{F}/good.csv"},
         1,
         "File too large",
         {},
         {},
         {},
         limit},
        {"render --out",
         {"render", "--headless", "--out", "r.png"},
         1,
         "File too large",
         {},
         exists("r.png", false),
         {},
         limit},
        {"sim --out keeps the old file",
         {"sim", "--seconds", "2", "--out", "s.csv"},
         1,
         "s.csv",
         writes("s.csv", [] { return "precious\n"; }),
         {},
         {"s.csv"},
         limit},
        {"record keeps the old file",
         {"record", "--source", "emulator", "--seconds", "2", "--out", "out.csv"},
         1,
         "out.csv",
         writes("out.csv", [] { return "precious\n"; }),
         {},
         {"out.csv"},
         limit},
        {"record --raw keeps the old files",
         {"record", "--source", "emulator", "--seconds", "2", "--raw", "--out", "out.csv"},
         1,
         "out.csv",
         [](const fs::path& d) {
             spit(d / "out.csv", "precious\n");
             spit(d / "out.csv.raw", "precious raw\n");
         },
         {},
         {"out.csv", "out.csv.raw"},
         limit},
        {"--save-config keeps the old file",
         {"demo", "--config", "c.json", "--set", "app.frame_rate_hz=30", "--save-config"},
         1,
         "c.json",
         writes("c.json", [] { return "{\"app\": {\"frame_rate_hz\": 50}}\n" + std::string(900, ' '); }),
         {},
         {"c.json"},
         1000},
        {"calibrate keeps the old config",
         {"calibrate", "--log", "{F}/ut.csv", "--quiet", "--config", "c.json"},
         1,
         "c.json",
         writes("c.json", [] { return "{\"app\": {\"frame_rate_hz\": 50}}\n" + std::string(900, ' '); }),
         {},
         {"c.json"},
         1000},
    };
    // A real full file system: a 64 kB tmpfs, where mounting is permitted (root in CI); skipped otherwise.
    const fs::path mnt = suiteRoot() / "tmpfs";
    fs::create_directories(mnt);
    const bool mounted = ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") == 0;
    if (mounted) {
        for (const auto& [name, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
                 {"tmpfs: demo --headless", {"demo", "--headless", "--frames", "3", "--out", mnt.string() + "/dm"}},
                 {"tmpfs: eval prediction --out",
                  {"eval", "prediction", "--out", mnt.string() + "/ep", "{F}/good.csv"}},
                 {"tmpfs: render --out", {"render", "--headless", "--out", mnt.string() + "/r.png"}},
                 {"tmpfs: sim --out", {"sim", "--seconds", "3", "--out", mnt.string() + "/s.csv"}},
                 {"tmpfs: record",
                  {"record", "--source", "emulator", "--seconds", "3", "--out", mnt.string() + "/r.csv"}}}) {
            // Every writer (the log writer of sim and record too) names the reason.
            Case c{name, args, 1, "No space left"};
            c.check = [mnt](const fs::path&, const std::string& out) -> std::string {
                const std::string t = leftoverTemp(mnt);
                for (const auto& e : fs::directory_iterator(mnt)) fs::remove_all(e.path());
                if (!t.empty()) return "temporary file left on the full tmpfs: " + t;
                return out.find("wrote") == std::string::npos ? "" : "says 'wrote'";
            };
            cases.push_back(c);
        }
    } else {
        std::cout << "bad-input suite [disk]: tmpfs rows skipped: mount -t tmpfs not permitted here ("
                  << std::strerror(errno) << "); the RLIMIT_FSIZE rows cover the full disk" << std::endl;
    }
    report(runCases("disk", cases));
    if (mounted) ::umount(mnt.c_str());
}

TEST_CASE("bad inputs: SIGINT / SIGTERM keep the data (item 10) and calibrate in uT (item 12)",
          "[reliability][bad-inputs]") {
    makeFixtures();
    const auto csv_rows = [](const std::string& file, long min_rows) {
        return [file, min_rows](const fs::path& d, const std::string& out) -> std::string {
            const std::string text = slurp(d / file);
            const long lines = static_cast<long>(std::count(text.begin(), text.end(), '\n'));
            if (lines < min_rows + 1) return file + " has " + std::to_string(lines) + " lines";
            if (out.find("frames=") == std::string::npos) return "no summary line";
            return "";
        };
    };
    Case demo_int{"demo SIGINT",
                  {"demo", "--headless", "--frames", "100000", "--png-every", "50", "--out", "dm"},
                  130,
                  "interrupted by SIGINT"};
    demo_int.check = csv_rows("dm/frames.csv", 1);
    demo_int.signal = SIGINT;
    demo_int.signal_when = "dm/frame_0050.png";
    Case demo_term = demo_int;
    demo_term.name = "demo SIGTERM";
    demo_term.want_rc = 143;
    demo_term.want_text = "interrupted by SIGTERM";
    demo_term.signal = SIGTERM;
    Case render_int{"render SIGINT",
                    {"render", "--headless", "--source", "sim", "--frames", "100000", "--quiet", "--out", "rd"},
                    130,
                    "interrupted by SIGINT"};
    render_int.signal = SIGINT;
    render_int.signal_when = "rd/frame_0002.png";
    Case record_term{"record --raw SIGTERM: CSV and raw end at the same sample",
                     {"record", "--source", "emulator", "--seconds", "3600", "--raw", "--out", "r.csv"},
                     143,
                     "interrupted by SIGTERM"};
    record_term.signal = SIGTERM;
    record_term.signal_when = "r.csv.partial";
    record_term.signal_min_bytes = 200000;
    record_term.check = [](const fs::path& d, const std::string& out) -> std::string {
        if (fs::exists(d / "r.csv.partial") || fs::exists(d / "r.csv.raw.partial")) return ".partial left";
        auto log = riftlab::tracker::log::readImuLog((d / "r.csv").string());
        if (!log) return "r.csv does not read: " + log.error().message;
        // The raw file replayed through the decoder gives exactly the recorded samples.
        const RunResult again =
            run({"record", "--seconds", "3600", "--source", "raw:r.csv.raw", "--out", "again.csv"}, d);
        auto back = riftlab::tracker::log::readImuLog((d / "again.csv").string());
        if (again.rc != 0 || !back) return "the raw file does not replay: " + again.output;
        if (back->records.size() != log->records.size()) {
            return "CSV has " + std::to_string(log->records.size()) + " samples, the raw file " +
                   std::to_string(back->records.size());
        }
        return out.find("kept") == std::string::npos ? "does not say what was kept" : "";
    };
    Case calibrate{"item 12: calibrate a uT log over its whole length",
                   {"calibrate", "--log", "{F}/ut.csv", "--config", "c.json", "--quiet"},
                   0,
                   "converted to gauss"};
    calibrate.check = [](const fs::path& d, const std::string& out) -> std::string {
        if (out.find("over 120") == std::string::npos) return "did not use the whole 120 s log";
        const RunResult r = run({"demo", "--config", "c.json", "--print-config"}, d);
        if (r.rc != 0) return "the saved config does not load: " + r.output;
        if (r.output.find("mag_calibration.offset") == std::string::npos) return "no offset printed";
        if (out.find("hard iron offset: 0.2") == std::string::npos) return "offset not 0.2 gauss (20 uT)";
        return "";
    };
    // Issue 27, low items: calibrate into a symlinked config writes through to the file it names, link and mode kept.
    Case calibrate_link = calibrate;
    calibrate_link.name = "low item: calibrate through a symlinked config keeps the link and the mode";
    calibrate_link.args = {"calibrate", "--log", "{F}/ut.csv", "--config", "link.json", "--quiet"};
    calibrate_link.setup = [](const fs::path& d) {
        spit(d / "real.json", "{}\n");
        ::chmod((d / "real.json").c_str(), 0600);
        fs::create_symlink("real.json", d / "link.json");
    };
    calibrate_link.check = [](const fs::path& d, const std::string&) -> std::string {
        struct stat st {};
        if (!fs::is_symlink(d / "link.json")) return "the link was replaced by a file";
        if (::stat((d / "real.json").c_str(), &st) != 0 || (st.st_mode & 0777) != 0600) return "mode widened";
        return slurp(d / "real.json").find("mag_calibration") == std::string::npos ? "not written through" : "";
    };
    report(runCases("signals", {demo_int, demo_term, render_int, record_term, calibrate, calibrate_link}));
}

TEST_CASE("sim --gap: nothing in the gap, the truth goes on, every reader takes the log, bad gaps refused",
          "[reliability][bad-inputs]") {
    makeFixtures();
    // The same run with and without a 2 s gap (an unplug and replug at 3 s).
    const std::vector<std::string> sim = {"sim", "--scenario", "look_around", "--seconds", "8", "--seed", "3"};
    auto with = [&sim](std::vector<std::string> more) {
        std::vector<std::string> a = sim;
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    const fs::path g = suiteRoot() / "gap_fixtures";
    fs::create_directories(g);
    RunResult r = run(with({"--gap", "3:2", "--out", "gap.csv"}), g);
    INFO(r.output);
    REQUIRE(r.rc == 0);
    CHECK(r.output.find("6000 samples") != std::string::npos);
    CHECK(r.output.find("2000 left out in 1 gap") != std::string::npos);
    REQUIRE(run(with({"--out", "whole.csv"}), g).rc == 0);
    auto gap = riftlab::tracker::log::readImuLog((g / "gap.csv").string());
    auto whole = riftlab::tracker::log::readImuLog((g / "whole.csv").string());
    REQUIRE(gap.ok());
    REQUIRE(whole.ok());
    REQUIRE(whole->records.size() == 8000);
    REQUIRE(gap->records.size() == 6000);
    // The gap's log is the whole run's without the samples of [3, 5) s, each kept sample the same to the bit: the
    // sensors (bias drift, noise stream, magnetometer ticks), the head and the truth went on through the gap.
    std::size_t k = 0, before = 0;
    for (const auto& w : whole->records) {
        if (w.sample.t_s >= 3.0 && w.sample.t_s < 5.0) continue;
        REQUIRE(k < gap->records.size());
        const auto& s = gap->records[k++];
        INFO("t " << w.sample.t_s);
        REQUIRE(s.sample.t_s == w.sample.t_s);
        REQUIRE(s.sample.gyro_imu == w.sample.gyro_imu);
        REQUIRE(s.sample.mag_imu == w.sample.mag_imu);
        REQUIRE(s.gt_orientation->coeffs() == w.gt_orientation->coeffs());
        if (s.sample.t_s < 3.0) before = k;
    }
    CHECK(k == gap->records.size());
    REQUIRE(before > 0);
    const auto& last_before = gap->records[before - 1];
    const auto& first_after = gap->records[before];
    CHECK(last_before.sample.t_s == Approx(2.999));
    CHECK(first_after.sample.t_s == Approx(5.0));
    // The head turned during the gap (so the truth after it is not the truth before it).
    CHECK(last_before.gt_orientation->angularDistance(*first_after.gt_orientation) > 0.05);

    const std::string log = (g / "gap.csv").string();
    // The demo's 330 frames at 60 Hz reach 5.5 s, past the gap.
    std::vector<Case> cases = {
        {"demo --headless --replay a log with a 2 s gap",
         {"demo", "--headless", "--replay", log, "--frames", "330", "--png-every", "0", "--quiet", "--out", "dm"},
         0,
         "frames="},
        {"eval stability of a log with a 2 s gap", {"eval", "stability", log, "--json"}, 0, "windows_over_bound"},
        {"eval orientation of a log with a 2 s gap", {"eval", "orientation", log, "--json"}, 0, "total_deg"},
    };
    const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
        {{"--gap", "3"}, "no ':'"},
        {{"--gap", "-1:2"}, "the start must be >= 0 s"},
        {{"--gap", "3:0"}, "the length must be > 0 s"},
        {{"--gap", "3:-1"}, "the length must be > 0 s"},
        {{"--gap", "nan:1"}, "the start is not a finite number"},
        {{"--gap", "3:inf"}, "the length is not a finite number"},
        {{"--gap", "3:x"}, "the length is not a finite number"},
        {{"--gap", "6:2"}, "the gap must end before the run does"},
        {{"--gap", "9:1"}, "the gap must end before the run does"},
        {{"--gap", "1:2", "--gap", "2.5:1"}, "overlap"},
        {{"--gap", "4:1", "--gap", "1:3.5"}, "overlap"},
    };
    for (const auto& [opts, fragment] : bad) {
        Case c;
        c.args = with(opts);
        c.args.insert(c.args.end(), {"--out", "s.csv"});
        c.name = "sim";
        for (const auto& o : opts) c.name += " " + o;
        c.want_rc = 2;
        c.want_text = fragment;
        c.check = exists("s.csv", false);
        cases.push_back(c);
    }
    // Gaps that touch, or start at 0, are fine.
    Case touching{"sim --gap 0:1 --gap 1:1 --gap 2:0.5",
                  with({"--gap", "0:1", "--gap", "1:1", "--gap", "2:0.5", "--out", "s.csv"}), 0,
                  "2499 left out in 3 gap(s)"};  // the first sample is at 1 ms
    touching.check = exists("s.csv", true);
    cases.push_back(touching);
    report(runCases("gaps", cases));
}

TEST_CASE("eval orientation --start-before-movement: a cut log is scored, no movement column is an error",
          "[reliability][bad-inputs]") {
    makeFixtures();
    // good.csv without its movement column (the last one).
    const auto no_movement = [] {
        auto [head, data] = splitLog(goodLog());
        const std::size_t at = head.rfind(",movement");
        REQUIRE(at != std::string::npos);
        head.erase(at, std::string(",movement").size());
        for (std::string& l : data) l.erase(l.rfind(','));
        return head + joinLines(data);
    };
    const auto never_moving = [] {
        auto [head, data] = splitLog(goodLog());
        for (std::string& l : data) l.back() = '0';
        return head + joinLines(data);
    };
    std::vector<Case> cases = {
        {"--start-before-movement 0.5",
         {"eval", "orientation", "{F}/good.csv", "--start-before-movement", "0.5"},
         0,
         "logs cut to start 0.5 s before the first movement, time re-zeroed"},
        {"--start-before-movement 0.5 --json",
         {"eval", "orientation", "{F}/good.csv", "--start-before-movement", "0.5", "--json"},
         0,
         "\"start_before_movement_s\": 0.5"},
        {"no movement column",
         {"eval", "orientation", "{F}/good.csv", "nm.csv", "--start-before-movement", "0.5"},
         1,
         "nm.csv: --start-before-movement: no movement column",
         writes("nm.csv", no_movement)},
        {"no movement sample",
         {"eval", "orientation", "still.csv", "--start-before-movement", "0"},
         1,
         "still.csv: --start-before-movement: no movement sample",
         writes("still.csv", never_moving)},
        {"--start-before-movement -1",
         {"eval", "orientation", "{F}/good.csv", "--start-before-movement", "-1"},
         2,
         "--start-before-movement"},
        {"--start-before-movement nan",
         {"eval", "orientation", "{F}/good.csv", "--start-before-movement", "nan"},
         2,
         "--start-before-movement"},
    };
    // Without the option the log without a movement column is scored as before (all samples are movement).
    cases.push_back({"no movement column, no option",
                     {"eval", "orientation", "nm.csv"},
                     0,
                     "total",
                     writes("nm.csv", no_movement)});
    report(runCases("start_before_movement", cases));
}
