// Outputs no one can hijack, tear or lose (issue 27; docs/reliability.md, "Outputs"): the output primitive
// (app/common/atomic_file.hpp) over generated paths -- missing, regular, symlinked, dangling, device, FIFO, folder,
// read-only folder, names up to NAME_MAX -- as this user and, when run as root, as `nobody`; then the real binary:
// planted links, leftover and locked partials, `riftlab recover`, stdout on a full device, signals.
#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "tests/reliability/reliability_support.hpp"
#include "tracker/log/log_reader.hpp"

namespace fs = std::filesystem;
using riftlab::app::AtomicFile;
using riftlab::app::StreamOutput;
using riftlab::app::writeFileAtomic;

namespace {

using riftlab::test::slurp;
using riftlab::test::spit;

struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name)
        : path(fs::temp_directory_path() / ("riftlab_outputs_" + std::to_string(::getpid()) + "_" + name)) {
        fs::remove_all(path);
        fs::create_directories(path);
        ::chmod(path.c_str(), 0777);  // `nobody` writes here too
    }
    ~TempDir() {
        std::error_code ec;
        fs::permissions(path, fs::perms::all, ec);
        for (auto& e : fs::recursive_directory_iterator(path, ec)) fs::permissions(e.path(), fs::perms::owner_all, ec);
        fs::remove_all(path, ec);
    }
};

// A temporary file of the primitive (NAME.tmp-XXXXXXXXXXXX) left under dir.
std::string leftoverTemp(const fs::path& dir) {
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it) {
        if (it->path().filename().string().find(".tmp-") != std::string::npos) return it->path().string();
    }
    return "";
}

bool isRoot() { return ::geteuid() == 0; }

// fn() in a child process running as nobody:nogroup; its return value is the exit code (-1: could not switch).
int asNobody(const std::function<int()>& fn) {
    const passwd* pw = ::getpwnam("nobody");
    if (pw == nullptr) return -1;
    const uid_t uid = pw->pw_uid;
    const group* gr = ::getgrnam("nogroup");
    const gid_t gid = gr != nullptr ? gr->gr_gid : pw->pw_gid;
    const pid_t pid = ::fork();
    if (pid == 0) {
        if (::setgroups(0, nullptr) != 0 || ::setresgid(gid, gid, gid) != 0 || ::setresuid(uid, uid, uid) != 0) {
            ::_exit(99);
        }
        ::_exit(fn());
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// What a path is before the write, for the property below.
enum class Kind { kMissing, kRegular, kLinkToRegular, kDangling, kLinkToDir, kFolder, kDevNull, kFifo, kReadOnlyDir };
const char* kindName(Kind k) {
    switch (k) {
        case Kind::kMissing:
            return "missing";
        case Kind::kRegular:
            return "regular";
        case Kind::kLinkToRegular:
            return "link to regular";
        case Kind::kDangling:
            return "dangling link";
        case Kind::kLinkToDir:
            return "link to folder";
        case Kind::kFolder:
            return "folder";
        case Kind::kDevNull:
            return "/dev/null";
        case Kind::kFifo:
            return "FIFO";
        case Kind::kReadOnlyDir:
            return "in a read-only folder";
    }
    return "?";
}

// The property: after writeFileAtomic(target, content), whatever the target was --
// - no temporary file is left, and a symbolic link is still the same link;
// - on success the content is where the target leads (the file, or the file the link names), with an existing
//   file's mode kept and a new one's 0666 less the umask;
// - on failure the message names the target, and nothing that existed changed, nothing new appeared.
std::string checkOne(const fs::path& dir, Kind kind, std::size_t name_len, const std::string& content) {
    const std::string name = std::string(name_len - 4, 'n') + ".csv";
    fs::path target = dir / name;
    const fs::path other = dir / "other.csv";
    const std::string old = "old content\n";
    std::thread reader;
    std::string fifo_got;
    switch (kind) {
        case Kind::kMissing:
            break;
        case Kind::kRegular:
            spit(target, old);
            ::chmod(target.c_str(), 0604);
            break;
        case Kind::kLinkToRegular:
            spit(other, old);
            ::chmod(other.c_str(), 0640);
            fs::create_symlink(other, target);
            break;
        case Kind::kDangling:
            fs::create_symlink(dir / "nowhere.csv", target);
            break;
        case Kind::kLinkToDir:
            fs::create_directory(dir / "sub");
            fs::create_symlink(dir / "sub", target);
            break;
        case Kind::kFolder:
            fs::create_directory(target);
            break;
        case Kind::kDevNull:
            target = "/dev/null";
            break;
        case Kind::kFifo:
            ::mkfifo(target.c_str(), 0600);
            reader = std::thread([&] { fifo_got = slurp(target); });
            break;
        case Kind::kReadOnlyDir:
            fs::create_directory(dir / "ro");
            target = dir / "ro" / name;
            ::chmod((dir / "ro").c_str(), 0555);
            break;
    }
    const auto before = fs::symlink_status(target);
    const mode_t mask = ::umask(027);
    const auto r = writeFileAtomic(target.string(), content);
    ::umask(mask);
    if (reader.joinable()) reader.join();
    std::string why;
    if (const std::string t = leftoverTemp(dir); !t.empty()) why = "temporary file left: " + t;
    if (why.empty() && fs::is_symlink(before) && !fs::is_symlink(fs::symlink_status(target))) why = "link replaced";
    struct stat st {};
    if (!why.empty()) {
    } else if (r) {
        const fs::path lands = kind == Kind::kLinkToRegular ? other : target;
        if (kind == Kind::kFifo) {
            if (fifo_got != content) why = "the FIFO's reader did not get the content";
        } else if (kind != Kind::kDevNull && slurp(lands) != content) {
            why = "content not at " + lands.string();
        }
        const mode_t want = kind == Kind::kRegular ? 0604 : kind == Kind::kLinkToRegular ? 0640 : 0640;
        if (why.empty() && (kind == Kind::kMissing || kind == Kind::kRegular || kind == Kind::kLinkToRegular) &&
            (::stat(lands.c_str(), &st) != 0 || (st.st_mode & 07777) != want)) {
            why = "mode " + std::to_string(st.st_mode & 07777) + " != " + std::to_string(want);
        }
        if (why.empty() && (kind == Kind::kDangling || kind == Kind::kLinkToDir || kind == Kind::kFolder)) {
            why = "should have been refused";
        }
        if (why.empty() && kind == Kind::kReadOnlyDir && !isRoot()) why = "wrote into a read-only folder";
    } else {
        if (r.error().message.find(target.string()) == std::string::npos) why = "message lacks the path: ";
        if (kind == Kind::kLinkToRegular && slurp(other) != old) why += "the linked file changed; ";
        if (kind == Kind::kRegular && slurp(target) != old) why += "the file changed; ";
        if (kind == Kind::kDangling && fs::exists(dir / "nowhere.csv")) why += "a file appeared through the link; ";
        if (kind == Kind::kMissing || kind == Kind::kRegular || kind == Kind::kLinkToRegular ||
            kind == Kind::kDevNull || kind == Kind::kFifo) {
            why += "refused: " + r.error().message;
        }
    }
    if (!why.empty()) {
        return std::string(kindName(kind)) + ", name of " + std::to_string(name_len) + ", " +
               std::to_string(content.size()) + " bytes: " + why;
    }
    return "";
}

std::vector<std::string> runProperty(const fs::path& root) {
    std::vector<std::string> failures;
    int n = 0;
    for (Kind kind : {Kind::kMissing, Kind::kRegular, Kind::kLinkToRegular, Kind::kDangling, Kind::kLinkToDir,
                      Kind::kFolder, Kind::kDevNull, Kind::kFifo, Kind::kReadOnlyDir}) {
        for (std::size_t len : {5, 100, 238, 239, 244, 250, 255}) {
            for (const std::string& content : {std::string(), std::string("x\n"), std::string(100000, 'y')}) {
                const fs::path dir = root / ("p" + std::to_string(n++));
                fs::create_directories(dir);
                ::chmod(dir.c_str(), 0777);
                if (std::string f = checkOne(dir, kind, len, content); !f.empty()) failures.push_back(f);
                std::error_code ec;
                fs::permissions(dir / "ro", fs::perms::owner_all, ec);
                fs::remove_all(dir, ec);
            }
        }
    }
    return failures;
}

}  // namespace

TEST_CASE("outputs: the primitive over generated paths keeps its promises (issue 27 items 1, 2, low)",
          "[reliability][outputs]") {
    TempDir t("property");
    const auto failures = runProperty(t.path);
    for (const auto& f : failures) UNSCOPED_INFO(f);
    CHECK(failures.empty());
    // A name over NAME_MAX is refused by name, never cut.
    const auto r = writeFileAtomic((t.path / std::string(256, 'z')).string(), "x");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::Contains("too long"));
}

TEST_CASE("outputs: the property again as an unprivileged user (read-only folders bite)", "[reliability][outputs]") {
    if (!isRoot()) {
        WARN("not root: the run as nobody is skipped");
        return;
    }
    TempDir t("property_nobody");
    const int rc = asNobody([&] { return runProperty(t.path).empty() ? 0 : 1; });
    if (rc == 99 || rc == -1) {
        WARN("cannot switch to nobody: skipped");
        return;
    }
    CHECK(rc == 0);
    // And the read-only folder's message.
    fs::create_directory(t.path / "ro");
    ::chmod((t.path / "ro").c_str(), 0555);
    const int rc2 = asNobody([&] {
        const auto r = writeFileAtomic((t.path / "ro" / "a.csv").string(), "x");
        return !r && r.error().message.find("Permission denied") != std::string::npos ? 0 : 1;
    });
    CHECK(rc2 == 0);
    // Root replacing nobody's file leaves it nobody's, with its mode.
    const passwd* pw = ::getpwnam("nobody");
    REQUIRE(pw != nullptr);
    const fs::path theirs = t.path / "theirs.csv";
    spit(theirs, "old");
    REQUIRE(::chown(theirs.c_str(), pw->pw_uid, pw->pw_gid) == 0);
    ::chmod(theirs.c_str(), 0640);
    REQUIRE(writeFileAtomic(theirs.string(), "new"));
    struct stat st {};
    REQUIRE(::stat(theirs.c_str(), &st) == 0);
    CHECK(st.st_uid == pw->pw_uid);
    CHECK((st.st_mode & 0777) == 0640);
    CHECK(slurp(theirs) == "new");
}

TEST_CASE("outputs: temporary names are random, exclusive and removed on SIGTERM (items 2, 12)",
          "[reliability][outputs]") {
    TempDir t("signal");
    const fs::path target = t.path / "out.csv";
    // Two temporaries of one target never share a name.
    auto a = AtomicFile::create(target.string());
    auto b = AtomicFile::create(target.string());
    REQUIRE(a);
    REQUIRE(b);
    int temps = 0;
    for (const auto& e : fs::directory_iterator(t.path)) {
        temps += e.path().filename().string().find(".tmp-") != std::string::npos ? 1 : 0;
    }
    CHECK(temps == 2);
    a = AtomicFile::create(target.string());  // the old one is discarded
    REQUIRE(a->write("hello"));
    REQUIRE(a->commit());
    CHECK(slurp(target) == "hello");
    b = AtomicFile::create((t.path / "other").string());  // the first of b's discarded
    REQUIRE(b->commit());
    CHECK(leftoverTemp(t.path).empty());
    // A process ended by a signal while writing leaves no temporary file.
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
        const pid_t pid = ::fork();
        if (pid == 0) {
            ::signal(sig, SIG_DFL);  // Catch2's own handlers off: as in the binary
            auto f = AtomicFile::create((t.path / "killed.csv").string());
            if (!f || !f->write(std::string(1 << 20, 'k'))) ::_exit(3);
            ::raise(sig);
            ::_exit(4);
        }
        int status = 0;
        ::waitpid(pid, &status, 0);
        CHECK(WIFSIGNALED(status));
        CHECK(WTERMSIG(status) == sig);
        CHECK(leftoverTemp(t.path).empty());
        CHECK_FALSE(fs::exists(t.path / "killed.csv"));
    }
}

TEST_CASE("outputs: a stream never overwrites a leftover partial and refuses a second writer (items 3, 4)",
          "[reliability][outputs]") {
    TempDir t("stream");
    const fs::path target = t.path / "rec.csv";
    spit(t.path / "rec.csv.partial", "leftover data\n");
    {
        auto s = StreamOutput::open(target.string());
        REQUIRE(s);
        CHECK(s->path() == (t.path / "rec.csv.partial.1").string());
        // A second writer of the same target while the first runs: refused, nothing touched.
        auto second = StreamOutput::open(target.string());
        REQUIRE_FALSE(second);
        CHECK_THAT(second.error().message, Catch::Contains("another process is writing"));
        REQUIRE(::write(s->fd(), "new\n", 4) == 4);
        REQUIRE(s->commit());
    }
    CHECK(slurp(target) == "new\n");
    CHECK(slurp(t.path / "rec.csv.partial") == "leftover data\n");
    fs::remove(t.path / "rec.csv.partial");
    // The first writer holds NAME.partial: a writer in another process is refused.
    auto s = StreamOutput::open(target.string());
    REQUIRE(s);
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(StreamOutput::open(target.string()) ? 1 : 0);
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(WEXITSTATUS(status) == 0);
    // A link planted at NAME.partial is never followed.
    fs::create_symlink(t.path / "victim", t.path / "x.csv.partial");
    spit(t.path / "victim", "precious\n");
    auto planted = StreamOutput::open((t.path / "x.csv").string());
    REQUIRE_FALSE(planted);
    CHECK_THAT(planted.error().message, Catch::Contains("symbolic link"));
    CHECK(slurp(t.path / "victim") == "precious\n");
}

TEST_CASE("outputs: unique folders (items 11, 12)", "[reliability][outputs]") {
    TempDir t("dirs");
    auto a = riftlab::app::makeUniqueDir(t.path.string(), "run-");
    auto b = riftlab::app::makeUniqueDir(t.path.string(), "run-");
    REQUIRE(a);
    REQUIRE(b);
    CHECK(*a != *b);
    CHECK(fs::is_directory(*a));
    spit(t.path / "file", "");
    auto bad = riftlab::app::makeUniqueDir((t.path / "file" / "x").string(), "run-");
    CHECK_FALSE(bad);
}

// ---- the binary ----

#ifdef RIFTLAB_APP_EXE

namespace {

struct Run {
    int rc = 0;  // exit status, or 128 + signal
    std::string out;
};

// The binary in `dir` with stdout to `stdout_path` ("" : the captured output file) and stderr captured; `sig` sent
// once `sig_when` exists with at least `min_bytes`.
Run runApp(const std::vector<std::string>& args, const fs::path& dir, const std::string& stdout_path = "", int sig = 0,
           const fs::path& sig_when = {}, long min_bytes = 1) {
    const fs::path cap = dir / ".captured";
    std::vector<std::string> full = {RIFTLAB_APP_EXE};
    full.insert(full.end(), args.begin(), args.end());
    const pid_t pid = riftlab::test::spawnInDir(full, dir, cap, stdout_path);
    const auto start = std::chrono::steady_clock::now();
    bool sent = false;
    int status = 0;
    for (;;) {
        if (::waitpid(pid, &status, WNOHANG) == pid) break;
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::error_code ec;
        if (sig && !sent &&
            ((fs::exists(sig_when, ec) && static_cast<long>(fs::file_size(sig_when, ec)) >= min_bytes) || s > 30)) {
            ::kill(pid, sig);
            sent = true;
        }
        if (s > 90) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(cap)};
}

bool readsAsLog(const fs::path& p) {
    std::ifstream in(p);
    std::string first;
    return std::getline(in, first) && first.rfind("# riftlab_log_version=1", 0) == 0;
}

}  // namespace

TEST_CASE("outputs: --out through links, devices and planted partials (items 1, 2)", "[reliability][outputs]") {
    TempDir t("app_links");
    fs::create_directories(t.path / "xdg");
    // /dev/stdout (redirected to a file here): the log lands in that file, the link is untouched.
    const fs::path so = t.path / "stdout.txt";
    spit(so, "");
    Run r = runApp({"sim", "--seconds", "0.2", "--out", "/dev/stdout"}, t.path, so.string());
    CHECK(r.rc == 0);
    CHECK(fs::is_symlink("/dev/stdout"));
    CHECK(readsAsLog(so));
    // /dev/null: written directly, not renamed over.
    r = runApp({"sim", "--seconds", "0.2", "--out", "/dev/null"}, t.path);
    CHECK(r.rc == 0);
    CHECK(fs::is_character_file("/dev/null"));
    // A link planted at OUT.partial: refused, its target untouched.
    spit(t.path / "victim", "precious\n");
    fs::create_symlink(t.path / "victim", t.path / "o.csv.partial");
    r = runApp({"sim", "--seconds", "0.2", "--out", "o.csv"}, t.path);
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("symbolic link"));
    CHECK(slurp(t.path / "victim") == "precious\n");
    CHECK_FALSE(fs::exists(t.path / "o.csv"));
    // The same planted at OUT.raw.partial (record --raw): refused, its target untouched, no log either.
    fs::create_symlink(t.path / "victim", t.path / "rr.csv.raw.partial");
    r = runApp({"record", "--source", "emulator", "--seconds", "0.2", "--raw", "--out", "rr.csv"}, t.path);
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("rr.csv.raw.partial") && Catch::Contains("symbolic link"));
    CHECK(slurp(t.path / "victim") == "precious\n");
    CHECK_FALSE(fs::exists(t.path / "rr.csv"));
    CHECK_FALSE(fs::exists(t.path / "rr.csv.raw"));
    // A dangling link as --out: refused, nothing created through it.
    fs::create_symlink(t.path / "made_by_link.csv", t.path / "d.csv");
    r = runApp({"sim", "--seconds", "0.2", "--out", "d.csv"}, t.path);
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("does not exist"));
    CHECK_FALSE(fs::exists(t.path / "made_by_link.csv"));
    // A link to a regular file: that file is replaced, the link kept.
    spit(t.path / "real.csv", "old\n");
    fs::create_symlink("real.csv", t.path / "l.csv");
    r = runApp({"sim", "--seconds", "0.2", "--out", "l.csv"}, t.path);
    CHECK(r.rc == 0);
    CHECK(fs::is_symlink(t.path / "l.csv"));
    CHECK(readsAsLog(t.path / "real.csv"));
    CHECK(leftoverTemp(t.path).empty());
}

TEST_CASE("outputs: recordings are never lost or torn, riftlab recover (items 3, 4, 5)", "[reliability][outputs]") {
    TempDir t("app_partials");
    fs::create_directories(t.path / "xdg");
    // A leftover partial is kept; the run says where it writes.
    Run r = runApp({"sim", "--seconds", "0.5", "--out", "a.csv"}, t.path);
    REQUIRE(r.rc == 0);
    const std::string log = slurp(t.path / "a.csv");
    spit(t.path / "a.csv.partial", log.substr(0, log.size() - 7));  // a killed run's: its last line cut
    const std::string leftover = slurp(t.path / "a.csv.partial");
    r = runApp({"sim", "--seconds", "0.2", "--out", "a.csv"}, t.path);
    CHECK(r.rc == 0);
    CHECK_THAT(r.out, Catch::Contains("a.csv.partial.1") && Catch::Contains("riftlab recover a.csv.partial"));
    CHECK(slurp(t.path / "a.csv.partial") == leftover);
    // recover: to NAME, which exists here: refused; with --out: a valid log, and how much it holds.
    r = runApp({"recover", "a.csv.partial"}, t.path);
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("exists"));
    r = runApp({"recover", "a.csv.partial", "--out", "b.csv"}, t.path);
    CHECK(r.rc == 0);
    CHECK_THAT(r.out, Catch::Contains("recovered 499 samples") && Catch::Contains("cut last line"));
    CHECK_FALSE(fs::exists(t.path / "a.csv.partial"));
    auto recovered = riftlab::tracker::log::readImuLog((t.path / "b.csv").string());
    REQUIRE(recovered);
    CHECK(recovered->records.size() == 499);
    // A partial that a running writer holds: the second writer is refused, recover too; the partial untouched.
    spit(t.path / "c.csv.partial", leftover);
    const int held = ::open((t.path / "c.csv.partial").c_str(), O_RDONLY);
    REQUIRE(::flock(held, LOCK_EX) == 0);
    r = runApp({"sim", "--seconds", "0.2", "--out", "c.csv"}, t.path);
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("another process is writing"));
    r = runApp({"recover", "c.csv.partial"}, t.path);
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("still writing"));
    ::close(held);
    CHECK(slurp(t.path / "c.csv.partial") == leftover);
    CHECK_FALSE(fs::exists(t.path / "c.csv"));
    // Two records at once to one --out: the second is refused while the first runs; the first ends whole.
    {
        const fs::path sub = t.path / "second";
        fs::create_directories(sub / "xdg");
        const fs::path two = t.path / "two.csv";
        const std::string two_partial = two.string() + ".partial";
        Run second;
        std::thread other([&] {
            std::error_code ec;
            for (int i = 0; i < 20000 && !(fs::exists(two_partial, ec) && fs::file_size(two_partial, ec) > 20000);
                 ++i) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
            second = runApp({"record", "--source", "emulator", "--seconds", "1", "--out", two.string()}, sub);
            spit(sub / "done", "");
        });
        r = runApp({"record", "--source", "emulator", "--seconds", "3600", "--out", "two.csv"}, t.path, "", SIGTERM,
                   sub / "done", 0);
        other.join();
        CHECK(r.rc == 143);
        CHECK(second.rc == 1);
        CHECK_THAT(second.out, Catch::Contains("another process is writing"));
        CHECK(riftlab::tracker::log::readImuLog(two.string()));
    }
    // Names that are each other's partial: refused before anything is touched.
    r = runApp(
        {"record", "--source", "emulator", "--seconds", "0.2", "--raw", "--raw-out", "r.csv.partial", "--out", "r.csv"},
        t.path);
    CHECK(r.rc == 2);
    CHECK_FALSE(fs::exists(t.path / "r.csv"));
    spit(t.path / "o.csv.partial", "# riftlab-dk1-raw 1\n");
    r = runApp({"record", "--source", "raw:o.csv.partial", "--out", "o.csv"}, t.path);
    CHECK(r.rc == 2);
    CHECK(slurp(t.path / "o.csv.partial") == "# riftlab-dk1-raw 1\n");
    CHECK(leftoverTemp(t.path).empty());
}

TEST_CASE("outputs: stdout write errors are errors (item 6)", "[reliability][outputs]") {
    TempDir t("app_stdout");
    fs::create_directories(t.path / "xdg");
    Run r = runApp({"demo", "--print-config"}, t.path, "/dev/full");
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("writing the standard output failed") && Catch::Contains("No space left"));
    REQUIRE(runApp({"sim", "--seconds", "2", "--out", "s.csv"}, t.path).rc == 0);
    r = runApp({"eval", "orientation", "s.csv", "--json"}, t.path, "/dev/full");
    CHECK(r.rc == 1);
    CHECK_THAT(r.out, Catch::Contains("writing the standard output failed"));
    r = runApp({"demo", "--print-config"}, t.path, "/dev/null");
    CHECK(r.rc == 0);
}

TEST_CASE("outputs: signals keep the partial and say so, record on SIGHUP (item 12)", "[reliability][outputs]") {
    TempDir t("app_signals");
    fs::create_directories(t.path / "xdg");
    for (int sig : {SIGINT, SIGTERM}) {
        Run r =
            runApp({"sim", "--seconds", "600", "--out", "s.csv"}, t.path, "", sig, t.path / "s.csv.partial", 200000);
        CHECK(r.rc == 128 + sig);
        CHECK_THAT(r.out, Catch::Contains("kept in") && Catch::Contains("s.csv.partial"));
        CHECK(leftoverTemp(t.path).empty());
        REQUIRE(runApp({"recover", "s.csv.partial"}, t.path).rc == 0);
        fs::remove(t.path / "s.csv");
    }
    Run r = runApp({"record", "--source", "emulator", "--seconds", "3600", "--out", "h.csv"}, t.path, "", SIGHUP,
                   t.path / "h.csv.partial", 20000);
    CHECK(r.rc == 129);
    CHECK_THAT(r.out, Catch::Contains("interrupted by SIGHUP"));
    CHECK(readsAsLog(t.path / "h.csv"));
    CHECK_FALSE(fs::exists(t.path / "h.csv.partial"));
}

TEST_CASE("outputs: the same as an unprivileged user in a folder it may not write", "[reliability][outputs]") {
    if (!isRoot()) {
        WARN("not root: the run as nobody is skipped");
        return;
    }
    TempDir t("app_nobody");
    fs::create_directories(t.path / "xdg");
    fs::create_directories(t.path / "ro");
    ::chmod((t.path / "ro").c_str(), 0555);
    ::chmod((t.path / "xdg").c_str(), 0777);
    const int rc = asNobody([&] {
        if (::access(RIFTLAB_APP_EXE, X_OK) != 0) return 98;
        Run r = runApp({"sim", "--seconds", "0.2", "--out", "ro/x.csv"}, t.path);
        if (r.rc != 1 || r.out.find("Permission denied") == std::string::npos) return 1;
        r = runApp({"sim", "--seconds", "0.2", "--out", "w.csv"}, t.path);
        return r.rc == 0 ? 0 : 2;
    });
    if (rc == 99 || rc == 98) {
        WARN((rc == 99 ? "cannot switch to nobody: skipped" : "nobody cannot run the binary here: skipped"));
        return;
    }
    CHECK(rc == 0);
    CHECK(leftoverTemp(t.path).empty());
}

// Where permissions matter (issue 27 items 2, 3, 4, 12 and the low --save-config item): a case folder shared like
// /tmp (mode 1777, sticky), files in it made by root, riftlab run as `nobody` -- or, for the demo's folder, the
// other way round: a folder `nobody` made, riftlab run as root.
TEST_CASE("outputs: shared and read-only folders, other users' files, as nobody (items 2, 3, 4, 12, low)",
          "[reliability][outputs]") {
    if (!isRoot()) {
        WARN("not root: the runs as nobody are skipped");
        return;
    }
    const passwd* pw = ::getpwnam("nobody");
    REQUIRE(pw != nullptr);
    const uid_t nobody = pw->pw_uid;
    const gid_t nogroup = pw->pw_gid;
    TempDir t("app_shared");
    struct Row {
        std::string name;
        std::vector<std::string> args;
        int rc;
        std::string text;
        std::function<void(const fs::path&)> setup;  // as root
        std::function<std::string(const fs::path&)> check;
        bool as_root = false;  // the run as root, in a folder nobody prepared
    };
    const std::string leftover = "# riftlab_log_version=1 a killed run's\n";
    const auto readonly = [](const fs::path& d) {
        fs::create_directory(d / "ro");
        ::chmod((d / "ro").c_str(), 0555);
    };
    const auto unchanged = [](const std::string& file, const std::string& want) {
        return [file, want](const fs::path& d) { return slurp(d / file) == want ? "" : file + " changed"; };
    };
    int held = -1;  // a lock a running writer holds (row "item 3")
    const std::vector<Row> rows = {
        {"item 4: root's leftover partial in a sticky folder is kept, the run writes NAME.partial.1",
         {"sim", "--seconds", "0.2", "--out", "x.csv"},
         0,
         "x.csv.partial.1",
         [&](const fs::path& d) {
             spit(d / "x.csv.partial", leftover);
             ::chmod((d / "x.csv.partial").c_str(), 0666);  // writable by nobody: only the code keeps it
         },
         [&](const fs::path& d) -> std::string {
             if (slurp(d / "x.csv.partial") != leftover) return "the leftover was written over";
             return readsAsLog(d / "x.csv") ? "" : "x.csv is not a log";
         }},
        {"item 4: a leftover partial nobody can read is refused with the reason, not written over",
         {"sim", "--seconds", "0.2", "--out", "x.csv"},
         1,
         "cannot be opened (Permission denied)",
         [&](const fs::path& d) {
             spit(d / "x.csv.partial", leftover);
             ::chmod((d / "x.csv.partial").c_str(), 0600);
         },
         [&](const fs::path& d) -> std::string {
             if (slurp(d / "x.csv.partial") != leftover) return "the leftover changed";
             return fs::exists(d / "x.csv") ? "x.csv written" : "";
         }},
        {"item 3: a partial root's running writer holds: nobody's record is refused",
         {"record", "--source", "emulator", "--seconds", "0.2", "--out", "x.csv"},
         1,
         "another process is writing",
         [&](const fs::path& d) {
             spit(d / "x.csv.partial", leftover);
             held = ::open((d / "x.csv.partial").c_str(), O_RDONLY);
             ::flock(held, LOCK_EX);
         },
         [&](const fs::path& d) -> std::string {
             ::close(held);
             if (slurp(d / "x.csv.partial") != leftover) return "the locked partial changed";
             return fs::exists(d / "x.csv") || fs::exists(d / "x.csv.partial.1") ? "written beside the lock" : "";
         }},
        {"item 4: a leftover partial in a folder nobody cannot write: refused, kept",
         {"sim", "--seconds", "0.2", "--out", "ro/x.csv"},
         1,
         "ro/x.csv.partial.1: Permission denied",
         [&](const fs::path& d) {
             fs::create_directory(d / "ro");
             spit(d / "ro" / "x.csv.partial", leftover);
             ::chmod((d / "ro").c_str(), 0555);
         },
         unchanged("ro/x.csv.partial", leftover)},
        {"record --out into a read-only folder",
         {"record", "--source", "emulator", "--seconds", "0.2", "--out", "ro/r.csv"},
         1,
         "Permission denied",
         readonly,
         [](const fs::path& d) { return fs::is_empty(d / "ro") ? "" : "something written in ro"; }},
        {"record --raw --out into a read-only folder",
         {"record", "--source", "emulator", "--seconds", "0.2", "--raw", "--out", "ro/r.csv"},
         1,
         "Permission denied",
         readonly,
         [](const fs::path& d) { return fs::is_empty(d / "ro") ? "" : "something written in ro"; }},
        {"record --raw-out into a read-only folder, --out in a writable one",
         {"record", "--source", "emulator", "--seconds", "0.2", "--raw", "--raw-out", "ro/r.raw", "--out", "r.csv"},
         1,
         "Permission denied",
         readonly,
         [](const fs::path& d) { return fs::is_empty(d / "ro") ? "" : "something written in ro"; }},
        {"low: --save-config to nobody's config in a read-only folder: exit 1, the file kept",
         {"demo", "--config", "ro/keep.json", "--set", "app.frame_rate_hz=30", "--save-config"},
         1,
         "ro/keep.json",
         [&](const fs::path& d) {
             fs::create_directory(d / "ro");
             spit(d / "ro" / "keep.json", "{\"app\": {\"frame_rate_hz\": 50}}\n");
             REQUIRE(::chown((d / "ro" / "keep.json").c_str(), nobody, nogroup) == 0);
             ::chmod((d / "ro").c_str(), 0555);
         },
         unchanged("ro/keep.json", "{\"app\": {\"frame_rate_hz\": 50}}\n")},
        {"low: --save-config through nobody's link to root's config in a sticky folder: refused, link and file kept",
         {"demo", "--config", "link.json", "--set", "app.frame_rate_hz=30", "--save-config"},
         1,
         "Operation not permitted",
         [&](const fs::path& d) {
             spit(d / "real.json", "{}\n");
             ::chmod((d / "real.json").c_str(), 0644);
             fs::create_symlink("real.json", d / "link.json");
             REQUIRE(::lchown((d / "link.json").c_str(), nobody, nogroup) == 0);
         },
         [](const fs::path& d) -> std::string {
             struct stat st {};
             if (!fs::is_symlink(d / "link.json")) return "the link was replaced";
             if (::stat((d / "real.json").c_str(), &st) != 0 || st.st_uid != 0) return "real.json is not root's";
             return slurp(d / "real.json") == "{}\n" ? "" : "real.json changed";
         }},
        {"item 12: demo without --out in a sticky folder where root's riftlab-demo/ is: exit 1 naming it",
         {"demo", "--headless", "--frames", "1", "--png-every", "0", "--quiet"},
         1,
         "riftlab-demo",
         [](const fs::path& d) {
             fs::create_directory(d / "riftlab-demo");
             ::chmod((d / "riftlab-demo").c_str(), 0755);
         },
         [](const fs::path& d) { return fs::is_empty(d / "riftlab-demo") ? "" : "written in root's riftlab-demo"; }},
        {"item 12: demo without --out in a sticky folder: nobody's own random folder",
         {"demo", "--headless", "--frames", "1", "--png-every", "0", "--quiet"},
         0,
         "",
         {},
         [&](const fs::path& d) -> std::string {
             int n = 0;
             for (const auto& e : fs::directory_iterator(d / "riftlab-demo")) {
                 struct stat st {};
                 if (::lstat(e.path().c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != nobody) {
                     return e.path().string() + " is not nobody's folder";
                 }
                 if (e.path().filename().string().size() != std::string("20260101-120000-XXXXXX").size()) {
                     return e.path().string() + " has no random suffix";
                 }
                 ++n;
             }
             return n == 1 ? "" : std::to_string(n) + " folders";
         }},
        {"item 2: root's demo into a folder nobody made, with a link planted at DIR/.riftlab-demo: refused",
         {"demo", "--headless", "--frames", "1", "--png-every", "0", "--quiet", "--out", "dm"},
         1,
         "symbolic link",
         [&](const fs::path& d) {
             spit(d / "victim", "root's precious file\n");
             ::chmod((d / "victim").c_str(), 0600);
             fs::create_directory(d / "dm");
             fs::create_symlink(d / "victim", d / "dm" / ".riftlab-demo");
             REQUIRE(::lchown((d / "dm" / ".riftlab-demo").c_str(), nobody, nogroup) == 0);
             REQUIRE(::chown((d / "dm").c_str(), nobody, nogroup) == 0);
         },
         unchanged("victim", "root's precious file\n"),
         true},
    };
    int i = 0;
    for (const Row& row : rows) {
        const fs::path d = t.path / ("s" + std::to_string(i++));
        fs::create_directories(d / "xdg");
        ::chmod(d.c_str(), 01777);  // a shared folder, like /tmp
        ::chmod((d / "xdg").c_str(), 0777);
        if (row.setup) row.setup(d);
        int rc = 0;
        if (row.as_root) {
            rc = runApp(row.args, d).rc;
        } else {
            rc = asNobody([&] { return ::access(RIFTLAB_APP_EXE, X_OK) != 0 ? 98 : runApp(row.args, d).rc; });
            if (rc == 99 || rc == 98 || rc == -1) {
                WARN("cannot run the binary as nobody: skipped");
                return;
            }
        }
        const std::string out = slurp(d / ".captured");
        INFO(row.name << "\n" << out.substr(0, 800));
        CHECK(rc == row.rc);
        CHECK_THAT(out, Catch::Contains(row.text));
        CHECK(leftoverTemp(d).empty());
        if (row.check) CHECK(row.check(d) == "");
    }
    // Low item: with HOME and XDG_CONFIG_HOME unset the config goes to the user's home from the password database
    // (nobody's: one it cannot write here), never to ./.config in the folder the command runs in.
    const fs::path d = t.path / "no_home";
    fs::create_directories(d / "xdg");
    ::chmod(d.c_str(), 01777);
    const int rc = asNobody([&] {
        const pid_t pid = riftlab::test::spawnInDir(
            {RIFTLAB_APP_EXE, "demo", "--set", "app.frame_rate_hz=30", "--save-config"}, d, d / ".captured", "", [] {
                ::unsetenv("HOME");
                ::unsetenv("XDG_CONFIG_HOME");
            });
        int status = 0;
        ::waitpid(pid, &status, 0);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    });
    const std::string out = slurp(d / ".captured");
    INFO(out);
    CHECK(rc == 1);
    CHECK_THAT(out, Catch::Contains(std::string(pw->pw_dir) + "/.config/riftlab/config.json"));
    CHECK_FALSE(fs::exists(d / ".config"));
}

TEST_CASE("outputs: inputs within limits, writers within the reader's (items 7, 8, 9, 10, low)",
          "[reliability][outputs]") {
    TempDir t("app_limits");
    fs::create_directories(t.path / "xdg");
    struct Row {
        std::string name;
        std::vector<std::string> args;
        int rc;
        std::string text;
        std::function<void(const fs::path&)> setup;
        std::function<std::string(const fs::path&)> check;
    };
    const auto scene = [](const std::string& extra) {
        return [extra](const fs::path& d) {
            spit(d / "scene.txt", slurp(fs::path(RIFTLAB_SOURCE_DIR) / "assets" / "scene.txt") + extra);
        };
    };
    // A raw file of 1 s of emulator reports whose host time jumps by 10 h after its first 300 reports.
    const auto gap_raw = [](const fs::path& d) {
        Run r = runApp({"record", "--source", "emulator", "--seconds", "1", "--raw", "--out", "b.csv"}, d);
        std::string text = slurp(d / "b.csv.raw"), out;
        std::size_t line = 0, pos = 0;
        for (std::size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1, ++line) {
            std::string l = text.substr(pos, nl - pos);
            if (line > 2 + 300 && l[0] != '#') {
                const std::size_t comma = l.find(',');
                l = std::to_string(std::stod(l.substr(0, comma)) + 36000.0) + l.substr(comma);
            }
            out += l + "\n";
        }
        spit(d / "gap.raw", out);
        (void)r;
    };
    const std::vector<Row> rows = {
        {"item 9: render --scene DIR",
         {"render", "--headless", "--scene", "sd", "--out", "x.png"},
         1,
         "is a folder",
         [](const fs::path& d) { fs::create_directories(d / "sd"); },
         {}},
        {"item 9: render --scene /dev/zero",
         {"render", "--headless", "--scene", "/dev/zero", "--out", "x.png"},
         1,
         "not a regular file",
         {},
         {}},
        {"item 9: a scene over 1 MiB",
         {"render", "--headless", "--scene", "big.txt", "--out", "x.png"},
         1,
         "over the limit",
         [](const fs::path& d) { spit(d / "big.txt", std::string(2 << 20, '#')); },
         {}},
        {"item 9: room 1e7",
         {"render", "--headless", "--scene", "scene.txt", "--out", "x.png"},
         1,
         "within 1000 m",
         scene("room 1e7 3.5\n"),
         {}},
        {"item 9: a shader folder with a folder for a shader",
         {"render", "--headless", "--shader-dir", "sh", "--out", "x.png"},
         1,
         "not a regular file",
         [](const fs::path& d) {
             fs::create_directories(d / "sh");
             for (const auto& e : fs::directory_iterator(fs::path(RIFTLAB_SOURCE_DIR) / "shaders")) {
                 fs::create_directory(d / "sh" / e.path().filename());
             }
         },
         {}},
        {"item 10: render --frames into a folder of someone else's frames",
         {"render", "--headless", "--source", "sim", "--frames", "2", "--quiet", "--out", "rd"},
         1,
         "did not write",
         [](const fs::path& d) {
             fs::create_directories(d / "rd");
             spit(d / "rd" / "frame_0000.png", "mine");
         },
         [](const fs::path& d) { return slurp(d / "rd" / "frame_0000.png") == "mine" ? "" : "frame overwritten"; }},
        // --seconds 3600: the log ends before the 10 h gap, within what the reader takes.
        {"item 8: a raw file with a 10 h gap",
         {"record", "--seconds", "3600", "--source", "raw:gap.raw", "--out", "g.csv"},
         0,
         "recorded 302 samples",
         gap_raw,
         [](const fs::path& d) -> std::string {
             auto log = riftlab::tracker::log::readImuLog((d / "g.csv").string());
             if (!log) return "g.csv does not read: " + log.error().message;
             return log->records.back().sample.t_s - log->records.front().sample.t_s < 3600 ? "" : "over the gap";
         }},
        // Writer limits = reader limits for takes over an hour: parts, each a log of its own, none with a gap the
        // reader refuses; the raw reports in parts beside them, part k of both ending at the same report.
        {"item 8: a take over --part-seconds is written as parts",
         {"record", "--source", "emulator", "--seconds", "5", "--part-seconds", "2", "--raw", "--out", "take.csv"},
         0,
         "take.001.csv to take.003.csv (3 parts) and raw reports to take.001.csv.raw to take.003.csv.raw",
         {},
         [](const fs::path& d) -> std::string {
             if (fs::exists(d / "take.csv") || fs::exists(d / "take.004.csv")) return "not 3 parts";
             double last_t = -1.0;
             for (const char* part : {"take.001.csv", "take.002.csv", "take.003.csv"}) {
                 auto log = riftlab::tracker::log::readImuLog((d / part).string());
                 if (!log) return std::string(part) + " does not read: " + log.error().message;
                 const double t0 = log->records.front().sample.t_s, t1 = log->records.back().sample.t_s;
                 // A part ends at the first read step (50 ms) after it has lasted --part-seconds.
                 if (t1 - t0 > 2.0 + 0.06) return std::string(part) + " is longer than a part";
                 if (last_t >= 0.0 && !(t0 - last_t > 0.0 && t0 - last_t < 0.01)) {
                     return std::string(part) + " does not continue the part before it";
                 }
                 last_t = t1;
                 // The raw part replays to the same samples.
                 const std::string raw = std::string(part) + ".raw";
                 Run again = runApp({"record", "--seconds", "3600", "--source", "raw:" + raw, "--out", "x.csv"}, d);
                 auto back = riftlab::tracker::log::readImuLog((d / "x.csv").string());
                 if (again.rc != 0 || !back) return raw + " does not replay: " + again.out;
                 if (back->records.size() != log->records.size()) return raw + " and " + part + " differ";
             }
             return last_t >= 4.9 ? "" : "the parts do not hold the whole take";
         }},
        {"item 8: a raw file with a 10 h gap, whole: two parts",
         {"record", "--seconds", "100000", "--source", "raw:gap.raw", "--out", "g.csv"},
         0,
         "g.001.csv to g.002.csv (2 parts)",
         gap_raw,
         [](const fs::path& d) -> std::string {
             auto a = riftlab::tracker::log::readImuLog((d / "g.001.csv").string());
             auto b = riftlab::tracker::log::readImuLog((d / "g.002.csv").string());
             if (!a || !b) return "a part does not read";
             return a->records.size() == 302 && b->records.size() > 600 ? "" : "the samples are not all there";
         }},
        {"item 7: eval stability --seconds 86400 (would hold ~11 GB)",
         {"eval", "stability", "sim:rest", "--seconds", "86400"},
         2,
         "3600",
         {},
         {}},
        {"low: a config key with an escape sequence is shown escaped",
         {"demo", "--set", "app.\x1b[31mred=1", "--print-config"},
         2,
         "\\x1b[31mred",
         {},
         {}},
        {"low: a section given twice is refused",
         {"demo", "--config", "c.json", "--print-config"},
         2,
         "given twice",
         [](const fs::path& d) { spit(d / "c.json", R"({"app": {}, "app": {"frame_rate_hz": 30}})"); },
         {}},
        {"low: an integer of 2^64 - 1 is out of range, not wrapped to -1",
         {"demo", "--config", "c.json", "--print-config"},
         2,
         "is out of range",
         [](const fs::path& d) { spit(d / "c.json", R"({"app": {"headless_frames": 18446744073709551615}})"); },
         {}},
        {"low: a config of 50000 unknown keys gives a bounded message",
         {"demo", "--config", "c.json", "--print-config"},
         2,
         "and 49980 more problems",
         [](const fs::path& d) {
             std::string j = "{\"app\": {";
             for (int k = 0; k < 50000; ++k) j += (k ? "," : "") + std::string("\"k") + std::to_string(k) + "\": 1";
             spit(d / "c.json", j + "}}");
         },
         {}},
        {"low: --save-config to NAME/ creates no folder",
         {"demo", "--config", "c.json/", "--save-config"},
         1,
         "ends with '/'",
         {},
         [](const fs::path& d) { return fs::exists(d / "c.json") ? "c.json created" : ""; }},
        {"low: --save-config through a link keeps the link and the mode",
         {"demo", "--config", "link.json", "--set", "app.frame_rate_hz=30", "--save-config"},
         0,
         "",
         [](const fs::path& d) {
             spit(d / "real.json", "{}");
             ::chmod((d / "real.json").c_str(), 0600);
             fs::create_symlink("real.json", d / "link.json");
         },
         [](const fs::path& d) -> std::string {
             struct stat st {};
             if (!fs::is_symlink(d / "link.json")) return "the link was replaced";
             if (::stat((d / "real.json").c_str(), &st) != 0 || (st.st_mode & 0777) != 0600) return "mode widened";
             return slurp(d / "real.json").find("frame_rate_hz") == std::string::npos ? "not written through" : "";
         }},
        {"low: record --source emulator:nonexistent",
         {"record", "--source", "emulator:nonexistent", "--seconds", "1", "--out", "r.csv"},
         2,
         "no such scenario",
         {},
         {}},
        {"low: a log with a byte-order mark (another program's) reads",
         {"eval", "orientation", "bom.csv"},
         0,
         "",
         [](const fs::path& d) {
             REQUIRE(runApp({"sim", "--seconds", "2", "--out", "s.csv"}, d).rc == 0);
             spit(d / "bom.csv", "\xEF\xBB\xBF" + slurp(d / "s.csv"));
         },
         {}},
        {"low: a raw report file given as a log says so",
         {"eval", "orientation", "r.raw"},
         1,
         "is a raw report file",
         [](const fs::path& d) { spit(d / "r.raw", "# riftlab-dk1-raw 1\n# host_t_s,session,hex\n0.001,0,01\n"); },
         {}},
        {"low: render --warp without --timewarp",
         {"render", "--headless", "--warp", "yaw=10", "--out", "x.png"},
         2,
         "needs --timewarp",
         {},
         {}},
    };
    int i = 0;
    for (const Row& row : rows) {
        const fs::path d = t.path / ("r" + std::to_string(i++));
        fs::create_directories(d / "xdg");
        if (row.setup) row.setup(d);
        const Run r = runApp(row.args, d);
        INFO(row.name << "\n" << r.out.substr(0, 800));
        CHECK(r.rc == row.rc);
        CHECK_THAT(r.out, Catch::Contains(row.text));
        CHECK(leftoverTemp(d).empty());
        if (row.check) CHECK(row.check(d) == "");
    }
}

TEST_CASE("outputs: a gzip bomb is refused within a memory limit (item 7)", "[reliability][outputs]") {
    TempDir t("app_bomb");
    fs::create_directories(t.path / "xdg");
    // A log header, then one line repeated: over 2 GiB inflated from a few MB.
    const fs::path bomb = t.path / "bomb.csv.gz";
    {
        gzFile gz = gzopen(bomb.c_str(), "wb1");
        REQUIRE(gz != nullptr);
        const std::string head =
            "# riftlab_log_version=1 mag_unit=gauss gt_frame=none\n"
            "t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n";
        gzwrite(gz, head.data(), static_cast<unsigned>(head.size()));
        std::string block;
        for (int k = 0; k < 20000; ++k) block += "0,0,0,0,0,9.81,0\n";
        const std::size_t want = (std::size_t{1} << 31) + (std::size_t{1} << 24);
        for (std::size_t n = 0; n < want; n += block.size())
            gzwrite(gz, block.data(), static_cast<unsigned>(block.size()));
        gzclose(gz);
    }
    // Under a 1.5 GB address-space limit the documented message, not std::bad_alloc.
    const fs::path cap = t.path / ".captured";
    const pid_t pid =
        riftlab::test::spawnInDir({RIFTLAB_APP_EXE, "eval", "orientation", "bomb.csv.gz"}, t.path, cap, "", [] {
    // ASan reserves terabytes of address space: no RLIMIT_AS under it (the message is still checked).
#ifndef __SANITIZE_ADDRESS__
            rlimit rl{std::size_t{1536} << 20, std::size_t{1536} << 20};
            ::setrlimit(RLIMIT_AS, &rl);
#endif
        });
    int status = 0;
    ::waitpid(pid, &status, 0);
    const std::string out = slurp(cap);
    INFO(out);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    CHECK_THAT(out, Catch::Contains("larger than 2 GiB"));
}

#ifdef RIFTLAB_BENCH_EXE
TEST_CASE("outputs: riftlab-bench io in an unusable TMPDIR is an error, in a usable one leaves nothing (item 11)",
          "[reliability][outputs]") {
    TempDir t("bench_io");
    fs::create_directories(t.path / "xdg");
    REQUIRE(runApp({"sim", "--seconds", "1", "--out", "s.csv"}, t.path).rc == 0);
    {
        gzFile gz = gzopen((t.path / "s.csv.gz").c_str(), "wb");
        REQUIRE(gz != nullptr);
        const std::string text = slurp(t.path / "s.csv");
        gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
        gzclose(gz);
    }
    fs::create_directories(t.path / "tmp");
    for (const std::string& tmpdir : {(t.path / "missing").string(), (t.path / "tmp").string()}) {
        const fs::path cap = t.path / ".bench";
        const pid_t pid = riftlab::test::spawnInDir({RIFTLAB_BENCH_EXE, "io", "--passes", "1", "s.csv.gz"}, t.path, cap,
                                                    "", [tmpdir] { ::setenv("TMPDIR", tmpdir.c_str(), 1); });
        int status = 0;
        ::waitpid(pid, &status, 0);
        INFO(slurp(cap));
        REQUIRE(WIFEXITED(status));  // was SIGABRT
        if (tmpdir.ends_with("missing")) {
            CHECK(WEXITSTATUS(status) == 1);
            CHECK_THAT(slurp(cap), Catch::Contains("no temporary folder"));
        } else {
            CHECK(WEXITSTATUS(status) == 0);
            CHECK(fs::is_empty(t.path / "tmp"));  // its random folder removed
        }
    }
}
#endif

#endif

// Item 2 for the frames: links planted at frame_NNNN.png while the demo runs (after its folder was checked) are
// replaced by the frames, never written through.
TEST_CASE("outputs: links planted at the next frames while the demo writes them are replaced, not followed (item 2)",
          "[reliability][outputs]") {
    TempDir t("frame_links");
    spit(t.path / "victim.txt", "victim");
    const fs::path cap = t.path / ".captured";
    const pid_t pid = riftlab::test::spawnInDir(
        {RIFTLAB_APP_EXE, "demo", "--headless", "--source", "sim", "--frames", "40", "--png-every", "1", "--out", "o"},
        t.path, cap, "");
    int planted = 0, status = 0;
    const auto start = std::chrono::steady_clock::now();
    bool exited = false;
    while (!exited && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
        exited = ::waitpid(pid, &status, WNOHANG) == pid;
        std::error_code ec;
        if (planted == 0 && fs::exists(t.path / "o" / "frame_0000.png", ec)) {
            for (int k = 10; k < 40; ++k) {
                char name[32];
                std::snprintf(name, sizeof(name), "frame_%04d.png", k);
                if (::symlink((t.path / "victim.txt").c_str(), (t.path / "o" / name).c_str()) == 0) ++planted;
            }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!exited) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
    }
    INFO(slurp(cap));
    REQUIRE(exited);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    REQUIRE(planted > 0);  // the demo had frames left to write when the links were planted
    CHECK(slurp(t.path / "victim.txt") == "victim");
    for (int k = 10; k < 40; ++k) {
        char name[32];
        std::snprintf(name, sizeof(name), "frame_%04d.png", k);
        const fs::path f = t.path / "o" / name;
        INFO(f.string());
        CHECK_FALSE(fs::is_symlink(f));
        CHECK(fs::is_regular_file(f));
    }
}
