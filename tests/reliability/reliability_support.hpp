// Helpers shared by the reliability tests: temporary files and the finite / unit-length orientation check that
// every fault-injection test ends with.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace riftlab::test {

// A file path in the system temp folder, unique per process and name; the file is removed at scope exit.
class TempFile {
public:
    explicit TempFile(const std::string& name)
        : path_(std::filesystem::temp_directory_path() /
                ("riftlab_reliability_" + std::to_string(::getpid()) + "_" + name)) {}
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
    std::string path() const { return path_.string(); }
    void write(std::string_view bytes) const {
        std::ofstream out(path_, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    std::string read() const {
        std::ifstream in(path_, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }

private:
    std::filesystem::path path_;
};

// A whole file's bytes ("" when it cannot be read), and a file made of `bytes` (replacing it).
inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}
inline void spit(const std::filesystem::path& p, std::string_view bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Starts `argv` (argv[0] the executable) in a child process: in `dir`, stderr (and stdout, unless `stdout_path` names
// where it goes instead) to `capture`, XDG_CONFIG_HOME = dir/xdg, HOME = dir, no display; `in_child` runs last
// (limits, signals). Returns the child's pid (the caller waits).
inline pid_t spawnInDir(std::vector<std::string> argv, const std::filesystem::path& dir,
                        const std::filesystem::path& capture, const std::string& stdout_path = "",
                        const std::function<void()>& in_child = {}) {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        if (::chdir(dir.c_str()) != 0) ::_exit(126);
        const int fd = ::open(capture.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int out = stdout_path.empty() ? fd : ::open(stdout_path.c_str(), O_WRONLY);
        ::dup2(out, 1);
        ::dup2(fd, 2);
        ::setenv("XDG_CONFIG_HOME", (dir / "xdg").c_str(), 1);
        ::setenv("HOME", dir.c_str(), 1);
        ::unsetenv("DISPLAY");
        ::unsetenv("WAYLAND_DISPLAY");
        if (in_child) in_child();
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    return pid;
}

// True when q is a finite unit quaternion (|norm - 1| <= tol).
inline bool isFiniteUnit(const Eigen::Quaterniond& q, double tol = 1e-9) {
    return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) <= tol;
}

}  // namespace riftlab::test
