#include "tracker/log/imu_log.hpp"

#include <cmath>
#include <cstddef>
#include <memory>
#include <memory_resource>
#include <type_traits>
#include <utility>

namespace riftlab::tracker::log {

const char* groundTruthFrameName(GroundTruthFrame frame) {
    switch (frame) {
        case GroundTruthFrame::kWorld:
            return "world";
        case GroundTruthFrame::kEnu:
            return "enu";
        case GroundTruthFrame::kNone:
            break;
    }
    return "none";
}

std::string riftlabCsvHeader() {
    std::string h;
    for (std::size_t c = 0; c < kRiftlabCsvColumns.size(); ++c) {
        if (c) h += ',';
        h += kRiftlabCsvColumns[c];
    }
    return h;
}

namespace detail {

std::string quoted(std::string_view s) {
    constexpr std::size_t kMax = 40;
    std::string out = "'";
    for (char c : s.substr(0, kMax)) out += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
    if (s.size() > kMax) out += "...";
    return out + "'";
}

}  // namespace detail

ImuSample ImuLogColumns::sample(std::size_t i) const {
    ImuSample s;
    s.t_s = t_s[i];
    s.gyro_imu = gyro[i];
    s.accel_imu = accel[i];
    if (!mag.empty()) s.mag_imu = mag[i];
    s.mag_valid = mag_valid[i] != 0;
    if (!temperature_c.empty()) s.temperature_c = temperature_c[i];
    if (!host_t_s.empty()) s.host_t_s = host_t_s[i];
    return s;
}

std::optional<Eigen::Quaterniond> ImuLogColumns::gtOrientation(std::size_t i) const {
    if (gt_q.empty() || std::isnan(gt_q[i].w())) return std::nullopt;
    return gt_q[i];
}

std::optional<Eigen::Vector3d> ImuLogColumns::gtPosition(std::size_t i) const {
    if (gt_p.empty() || !gt_p[i].allFinite()) return std::nullopt;
    return gt_p[i];
}

LogRecord ImuLogColumns::record(std::size_t i) const {
    LogRecord r;
    r.sample = sample(i);
    r.gt_orientation = gtOrientation(i);
    r.gt_position_m = gtPosition(i);
    r.movement = movementAt(i);
    return r;
}

std::vector<ImuSample> ImuLogColumns::samples() const {
    std::vector<ImuSample> out;
    out.reserve(size());
    for (std::size_t i = 0; i < size(); ++i) out.push_back(sample(i));
    return out;
}

std::vector<bool> ImuLogColumns::movementFlags() const {
    std::vector<bool> out(size());
    for (std::size_t i = 0; i < size(); ++i) out[i] = movementAt(i);
    return out;
}

void ImuLogColumns::useMemory(std::shared_ptr<std::pmr::memory_resource> m) {
    std::pmr::memory_resource* r = m ? m.get() : std::pmr::get_default_resource();
    auto place = [r](auto& column) {
        using Column = std::remove_reference_t<decltype(column)>;
        std::destroy_at(&column);
        std::construct_at(&column, Column(r));
    };
    place(t_s);
    place(gyro);
    place(accel);
    place(mag);
    place(mag_valid);
    place(temperature_c);
    place(host_t_s);
    place(gt_q);
    place(gt_p);
    place(movement);
    memory = std::move(m);
}

ImuLog toImuLog(ImuLogColumns&& c) {
    ImuLog log;
    log.records.reserve(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) log.records.push_back(c.record(i));
    log.name = std::move(c.name);
    log.gt_frame = c.gt_frame;
    log.mag_unit = std::move(c.mag_unit);
    log.dropped_truncated_lines = c.dropped_truncated_lines;
    log.metadata = std::move(c.metadata);
    return log;
}
}  // namespace riftlab::tracker::log
