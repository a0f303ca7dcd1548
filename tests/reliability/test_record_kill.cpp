// Crash-safe recording: `riftlab record --source emulator` is killed with SIGKILL in the middle of a run, several
// times at different moments. The recording streams into OUT.partial (app/common/atomic_file.hpp): after the kill OUT
// is still the file that was there before, and everything up to the last completed sample in OUT.partial must read back
// (the reader drops at most the one line the kill cut), with finite samples in strictly increasing time.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/reliability/reliability_support.hpp"
#include "tracker/log/log_reader.hpp"

extern char** environ;

namespace {

long completeLines(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    long n = 0;
    for (char c; in.get(c);) n += c == '\n';
    return n;
}

}  // namespace

TEST_CASE("record: SIGKILL mid-run leaves a log readable up to the last completed sample", "[reliability][record]") {
    for (long kill_after_lines : {50L, 1500L, 4000L}) {
        INFO("killed after at least " << kill_after_lines << " lines");
        riftlab::test::TempFile out("killed_record_" + std::to_string(kill_after_lines) + ".csv");
        const std::string exe = RIFTLAB_APP_EXE;
        const std::string final_path = out.path();
        out.write("precious earlier recording\n");  // must survive the killed recorder untouched
        riftlab::test::TempFile partial("killed_record_" + std::to_string(kill_after_lines) + ".csv.partial");
        REQUIRE(partial.path() == final_path + ".partial");
        const std::string out_path = partial.path();
        std::vector<std::string> args = {exe,         "record", "--source", "emulator",
                                         "--seconds", "3600",   "--out",    final_path};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
        posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
        pid_t pid = 0;
        REQUIRE(posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ) == 0);
        posix_spawn_file_actions_destroy(&fa);

        // Wait (up to 60 s) for the recorder to have written enough lines, then kill it without warning.
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        long lines = 0;
        int status = 0;
        bool exited = false;
        while (std::chrono::steady_clock::now() < deadline) {
            lines = completeLines(out_path);
            if (lines >= kill_after_lines + 2) break;  // + metadata and header lines
            if (waitpid(pid, &status, WNOHANG) == pid) {
                exited = true;
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        REQUIRE_FALSE(exited);
        REQUIRE(kill(pid, SIGKILL) == 0);
        REQUIRE(waitpid(pid, &status, 0) == pid);
        CHECK(WIFSIGNALED(status));
        CHECK(WTERMSIG(status) == SIGKILL);

        const long lines_at_end = completeLines(out_path);
        CHECK(lines_at_end >= kill_after_lines + 2);
        CHECK(out.read() == "precious earlier recording\n");
        auto log = riftlab::tracker::log::readImuLog(out_path);
        INFO((log.ok() ? std::string("read ok") : log.error().message));
        REQUIRE(log.ok());
        // Every completed line is a sample: nothing written and flushed was lost.
        CHECK(static_cast<long>(log->records.size()) == lines_at_end - 2);
        CHECK(log->dropped_truncated_lines <= 1);
        double last = -1e300;
        long not_increasing = 0, non_finite = 0;
        for (const auto& r : log->records) {
            if (!(r.sample.t_s > last)) ++not_increasing;
            if (!r.sample.gyro_imu.allFinite() || !r.sample.accel_imu.allFinite()) ++non_finite;
            last = r.sample.t_s;
        }
        CHECK(not_increasing == 0);
        CHECK(non_finite == 0);
    }
}
