#include "tracker/log/log_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace riftlab::tracker::log {

using detail::quoted;

namespace {
Expected<void> checkMagUnit(const std::string& mag_unit) {
    for (char c : mag_unit) {
        if (c == ' ' || c == ',' || c == '\n' || c == '\r' || c == '\t' || c == '=') {
            return makeError(ErrorCode::kInvalidArgument,
                             "ImuLogWriter: mag_unit must be one word: " + quoted(mag_unit));
        }
    }
    return {};
}
}  // namespace

ImuLogWriter::~ImuLogWriter() { (void)close(); }

ImuLogWriter::ImuLogWriter(ImuLogWriter&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)), path_(std::move(other.path_)), records_(other.records_) {}

ImuLogWriter& ImuLogWriter::operator=(ImuLogWriter&& other) noexcept {
    if (this != &other) {
        (void)close();
        file_ = std::exchange(other.file_, nullptr);
        path_ = std::move(other.path_);
        records_ = other.records_;
    }
    return *this;
}

Expected<void> ImuLogWriter::open(const std::string& path, const std::string& mag_unit, GroundTruthFrame gt_frame) {
    if (file_) return makeError(ErrorCode::kInvalidArgument, "ImuLogWriter: already open on " + path_);
    if (auto ok = checkMagUnit(mag_unit); !ok) return ok;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        return makeError(ErrorCode::kIo,
                         path + ": cannot create the log file (" + std::string(std::strerror(errno)) + ")");
    }
    return start(f, path, mag_unit, gt_frame);
}

Expected<void> ImuLogWriter::open(int fd, const std::string& name, const std::string& mag_unit,
                                  GroundTruthFrame gt_frame) {
    if (file_) return makeError(ErrorCode::kInvalidArgument, "ImuLogWriter: already open on " + path_);
    if (auto ok = checkMagUnit(mag_unit); !ok) return ok;
    const int own = fd >= 0 ? ::fcntl(fd, F_DUPFD_CLOEXEC, 0) : -1;
    std::FILE* f = own >= 0 ? ::fdopen(own, "wb") : nullptr;
    if (!f) {
        const std::string why = std::strerror(errno);
        if (own >= 0) ::close(own);
        return makeError(ErrorCode::kIo, name + ": cannot write the log file (" + why + ")");
    }
    return start(f, name, mag_unit, gt_frame);
}

Expected<void> ImuLogWriter::start(std::FILE* file, const std::string& path, const std::string& mag_unit,
                                   GroundTruthFrame gt_frame) {
    file_ = file;
    path_ = path;
    records_ = 0;
    const std::string head =
        "# riftlab_log_version=1 mag_unit=" + (mag_unit.empty() ? std::string("gauss") : mag_unit) +
        " gt_frame=" + groundTruthFrameName(gt_frame) + "\n" + riftlabCsvHeader() + "\n";
    if (std::fwrite(head.data(), 1, head.size(), file_) != head.size() || std::fflush(file_) != 0) {
        const std::string why = std::strerror(errno);
        std::fclose(file_);
        file_ = nullptr;
        return makeError(ErrorCode::kIo, path + ": write failed (" + why + ")");
    }
    return {};
}

namespace {
void appendNumber(std::string& out, double x) {
    char buf[32];
    if (std::isnan(x)) {
        out += "nan";
        return;
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, r.ptr);
}
}  // namespace

Expected<void> ImuLogWriter::append(const LogRecord& r) {
    if (!file_) return makeError(ErrorCode::kInvalidArgument, "ImuLogWriter: append() on a closed writer");
    const ImuSample& s = r.sample;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::string& l = line_;
    l.clear();
    auto num = [&](double x) {
        appendNumber(l, x);
        l += ',';
    };
    num(s.t_s);
    for (int i = 0; i < 3; ++i) num(s.gyro_imu[i]);
    for (int i = 0; i < 3; ++i) num(s.accel_imu[i]);
    for (int i = 0; i < 3; ++i) num(s.mag_valid ? s.mag_imu[i] : nan);
    num(s.temperature_c);
    num(s.mag_valid ? 1.0 : 0.0);
    num(s.host_t_s);
    if (r.gt_orientation) {
        const Eigen::Quaterniond& q = *r.gt_orientation;
        num(q.w());
        num(q.x());
        num(q.y());
        num(q.z());
    } else {
        for (int i = 0; i < 4; ++i) num(nan);
    }
    for (int i = 0; i < 3; ++i) num(r.gt_position_m ? (*r.gt_position_m)[i] : nan);
    l += r.movement ? "1\n" : "0\n";
    if (std::fwrite(l.data(), 1, l.size(), file_) != l.size() || std::fflush(file_) != 0) {
        return makeError(ErrorCode::kIo, path_ + ": write failed after " + std::to_string(records_) + " records (" +
                                             std::string(std::strerror(errno)) + ")");
    }
    ++records_;
    return {};
}

Expected<void> ImuLogWriter::close() {
    if (!file_) return {};
    const bool ok = std::fflush(file_) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || !closed) return makeError(ErrorCode::kIo, path_ + ": flush/close failed");
    return {};
}

Expected<void> writeImuLog(const std::string& path, const ImuLog& log) {
    ImuLogWriter w;
    if (auto r = w.open(path, log.mag_unit, log.gt_frame); !r) return r;
    for (const LogRecord& rec : log.records) {
        if (auto r = w.append(rec); !r) return r;
    }
    return w.close();
}

}  // namespace riftlab::tracker::log
