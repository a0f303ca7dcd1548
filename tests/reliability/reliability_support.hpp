// Helpers shared by the reliability tests: temporary files and the finite / unit-length orientation check that
// every fault-injection test ends with.
#pragma once

#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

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

// True when q is a finite unit quaternion (|norm - 1| <= tol).
inline bool isFiniteUnit(const Eigen::Quaterniond& q, double tol = 1e-9) {
    return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) <= tol;
}

}  // namespace riftlab::test
