// Fuzz harness of the IMU log reader (riftlab CSV and BROAD, plain and gzip) through readImuLogFromMemory, and
// readImuLogColumnsFromMemory, which must agree with it.
#include <zlib.h>

#include <cmath>
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_targets.hpp"
#include "tracker/log/log_reader.hpp"

namespace riftlab::fuzz {

namespace {

void checkLog(const tracker::log::ImuLog& log) {
    double last_t = -INFINITY;
    for (const tracker::log::LogRecord& r : log.records) {
        const tracker::ImuSample& s = r.sample;
        fuzzCheck(std::isfinite(s.t_s), "log sample time is not finite");
        fuzzCheck(s.t_s >= last_t, "log time goes backwards in a log that was accepted");
        last_t = s.t_s;
        fuzzCheck(s.gyro_imu.allFinite(), "log gyro is not finite");
        fuzzCheck(s.accel_imu.allFinite(), "log accel is not finite");
        if (s.mag_valid) fuzzCheck(s.mag_imu.allFinite(), "log mag marked valid is not finite");
        if (r.gt_orientation) fuzzCheck(r.gt_orientation->coeffs().allFinite(), "log ground truth not finite");
        if (r.gt_position_m) fuzzCheck(r.gt_position_m->allFinite(), "log ground-truth position not finite");
    }
    fuzzCheck(log.dropped_truncated_lines >= 0, "negative dropped line count");
}

}  // namespace

std::string gzipBytes(std::string_view in) {
    z_stream zs{};
    if (deflateInit2(&zs, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return {};
    std::string out(deflateBound(&zs, static_cast<uLong>(in.size())) + 32, '\0');
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    zs.avail_in = static_cast<uInt>(in.size());
    zs.next_out = reinterpret_cast<Bytef*>(out.data());
    zs.avail_out = static_cast<uInt>(out.size());
    const int ret = deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return ret == Z_STREAM_END ? out : std::string{};
}

int fuzzImuLog(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        fuzzCheck(!tracker::log::readImuLogFromMemory({}, "fuzz").ok(), "an empty log was accepted");
        return 0;
    }
    const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
    // Bit 0 of the first byte: pass the rest as it is (plain text or raw gzip bytes), or gzip it first.
    std::string bytes = (data[0] & 1) ? gzipBytes(rest) : std::string(rest);
    const auto log = tracker::log::readImuLogFromMemory(bytes, "fuzz");
    if (log.ok()) {
        checkLog(*log);
    } else {
        fuzzCheck(!log.error().message.empty(), "a log error without a message");
    }
    // The column form reads the same: the same error, or the same number of samples and the same flags.
    const auto columns = tracker::log::readImuLogColumnsFromMemory(bytes, "fuzz");
    fuzzCheck(columns.ok() == log.ok(), "the column reader and the record reader disagree on success");
    if (!log.ok()) {
        fuzzCheck(columns.error().message == log.error().message, "the column reader's error differs");
    } else {
        fuzzCheck(columns->size() == log->records.size(), "the column reader's sample count differs");
        for (std::size_t i = 0; i < columns->size(); ++i) {
            const tracker::log::LogRecord& r = log->records[i];
            fuzzCheck(columns->movementAt(i) == r.movement &&
                          columns->gtOrientation(i).has_value() == r.gt_orientation.has_value() &&
                          columns->sample(i).mag_valid == r.sample.mag_valid,
                      "the column reader's sample differs");
        }
    }
    return 0;
}

}  // namespace riftlab::fuzz
