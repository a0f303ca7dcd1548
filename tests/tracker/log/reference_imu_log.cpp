// The IMU log reader as it was before the block reader (commit b28426b), kept only as the reference that
// test_imu_log_reference.cpp compares the reader with, bit for bit and message for message. Not built into riftlab.

#include "tests/tracker/log/reference_imu_log.hpp"

#include <zlib.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace riftlab::tracker::log::reference {

namespace {

// Columns the reader understands; everything else in a header is ignored.
// clang-format off
enum Col : int {
    kT, kGx, kGy, kGz, kAx, kAy, kAz, kMx, kMy, kMz, kTemp, kMagValid, kHostT,
    kQw, kQx, kQy, kQz, kPx, kPy, kPz, kMovement, kColCount
};

struct ColName {
    const char* name;
    Col col;
    bool broad;  // a BROAD spelling (marks the file as BROAD: uT, ENU ground truth)
};

constexpr std::array<ColName, 27> kColNames{{
    {"t_s", kT, false},
    {"gyro_x", kGx, false}, {"gyro_y", kGy, false}, {"gyro_z", kGz, false},
    {"accel_x", kAx, false}, {"accel_y", kAy, false}, {"accel_z", kAz, false},
    {"gyr_x", kGx, true}, {"gyr_y", kGy, true}, {"gyr_z", kGz, true},
    {"acc_x", kAx, true}, {"acc_y", kAy, true}, {"acc_z", kAz, true},
    {"mag_x", kMx, false}, {"mag_y", kMy, false}, {"mag_z", kMz, false},
    {"temperature_c", kTemp, false}, {"mag_valid", kMagValid, false}, {"host_t_s", kHostT, false},
    {"gt_qw", kQw, false}, {"gt_qx", kQx, false}, {"gt_qy", kQy, false}, {"gt_qz", kQz, false},
    {"gt_px", kPx, false}, {"gt_py", kPy, false}, {"gt_pz", kPz, false},
    {"movement", kMovement, false},
}};

constexpr const char* kCanonicalNames[kColCount] = {
    "t_s", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z", "mag_x", "mag_y", "mag_z",
    "temperature_c", "mag_valid", "host_t_s", "gt_qw", "gt_qx", "gt_qy", "gt_qz", "gt_px", "gt_py", "gt_pz",
    "movement"};
// clang-format on

constexpr std::size_t kMaxInflatedBytes = std::size_t{1} << 31;  // 2 GiB: refuse gzip bombs

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

// Parses one number (from_chars accepts nan and inf; a leading '+' is allowed here too). False when not a number.
bool parseDouble(std::string_view s, double& out) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, out);
    return r.ec == std::errc() && r.ptr == end;
}

std::string baseName(const std::string& path) {
    std::string n = path;
    const auto slash = n.find_last_of('/');
    if (slash != std::string::npos) n = n.substr(slash + 1);
    for (const char* ext : {".gz", ".csv", ".txt"}) {
        const std::size_t len = std::strlen(ext);
        if (n.size() > len && n.compare(n.size() - len, len, ext) == 0) n.resize(n.size() - len);
    }
    return n;
}

std::string quoted(std::string_view s) {
    constexpr std::size_t kMax = 40;
    std::string out = "'";
    for (char c : s.substr(0, kMax)) out += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
    if (s.size() > kMax) out += "...";
    return out + "'";
}

Expected<std::string> inflateGzip(std::string_view in, const std::string& name) {
    z_stream zs{};
    if (inflateInit2(&zs, 15 + 32) != Z_OK) return makeError(ErrorCode::kInternal, name + ": zlib init failed");
    std::string out;
    out.resize(std::max<std::size_t>(in.size() * 4, 1 << 16));
    std::size_t in_pos = 0;
    std::size_t out_pos = 0;
    int ret = Z_OK;
    for (;;) {
        if (out_pos == out.size()) {
            if (out.size() >= kMaxInflatedBytes) {
                inflateEnd(&zs);
                return makeError(ErrorCode::kParse, name + ": gzip content larger than 2 GiB; refusing to read it");
            }
            out.resize(std::min(out.size() * 2, kMaxInflatedBytes));
        }
        const std::size_t in_chunk = std::min<std::size_t>(in.size() - in_pos, 1u << 30);
        const std::size_t out_chunk = std::min<std::size_t>(out.size() - out_pos, 1u << 30);
        zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + in_pos));
        zs.avail_in = static_cast<uInt>(in_chunk);
        zs.next_out = reinterpret_cast<Bytef*>(out.data() + out_pos);
        zs.avail_out = static_cast<uInt>(out_chunk);
        ret = inflate(&zs, Z_NO_FLUSH);
        in_pos += in_chunk - zs.avail_in;
        out_pos += out_chunk - zs.avail_out;
        if (ret == Z_STREAM_END) {
            // Concatenated gzip members are legal: continue when another member follows.
            if (in.size() - in_pos >= 2 && static_cast<unsigned char>(in[in_pos]) == 0x1f &&
                static_cast<unsigned char>(in[in_pos + 1]) == 0x8b) {
                inflateReset(&zs);
                continue;
            }
            break;
        }
        if (ret == Z_NEED_DICT || ret == Z_DATA_ERROR || ret == Z_MEM_ERROR || ret == Z_STREAM_ERROR) {
            const std::string msg = zs.msg ? zs.msg : "corrupt data";
            inflateEnd(&zs);
            return makeError(ErrorCode::kParse, name + ": corrupt gzip data (" + msg + ")");
        }
        if (ret == Z_BUF_ERROR && in_pos >= in.size() && out_pos < out.size()) {
            inflateEnd(&zs);
            return makeError(ErrorCode::kParse, name + ": truncated gzip file (the compressed stream ends early; " +
                                                    std::to_string(out_pos) + " bytes decompressed)");
        }
        if (in_pos >= in.size() && zs.avail_out != 0) {
            inflateEnd(&zs);
            return makeError(ErrorCode::kParse, name + ": truncated gzip file (the compressed stream ends early; " +
                                                    std::to_string(out_pos) + " bytes decompressed)");
        }
    }
    inflateEnd(&zs);
    out.resize(out_pos);
    return out;
}

// Parses one `# key=value key=value` line into log.metadata and applies the known keys.
Expected<void> parseMetadata(std::string_view line, const std::string& where, ImuLog& log, bool& unit_set,
                             bool& frame_set) {
    line.remove_prefix(1);
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',' || line[i] == '\r')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',' && line[j] != '\r') ++j;
        const std::string_view tok = line.substr(i, j - i);
        i = j;
        const auto eq = tok.find('=');
        if (tok.empty() || eq == std::string_view::npos || eq == 0) continue;  // free text: a plain comment
        std::string key(tok.substr(0, eq));
        std::string value(tok.substr(eq + 1));
        if (key == "mag_unit") {
            log.mag_unit = value;
            unit_set = true;
        } else if (key == "gt_frame") {
            if (value == "world")
                log.gt_frame = GroundTruthFrame::kWorld;
            else if (value == "enu")
                log.gt_frame = GroundTruthFrame::kEnu;
            else if (value == "none")
                log.gt_frame = GroundTruthFrame::kNone;
            else
                return makeError(ErrorCode::kParse,
                                 where + ": gt_frame must be world, enu or none, not " + quoted(value));
            frame_set = true;
        }
        log.metadata.emplace_back(std::move(key), std::move(value));
    }
    return {};
}

}  // namespace
Expected<ImuLog> readImuLogFromMemory(std::string_view bytes, const std::string& name) {
    std::string inflated;
    std::string_view text = bytes;
    if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
        static_cast<unsigned char>(bytes[1]) == 0x8b) {
        auto r = inflateGzip(bytes, name);
        if (!r) return r.error();
        inflated = std::move(r.value());
        text = inflated;
    }

    ImuLog log;
    log.name = baseName(name);
    bool unit_set = false;
    bool frame_set = false;

    std::array<int, kColCount> col_field;  // field index of each known column, -1 when absent
    col_field.fill(-1);
    std::vector<int> field_col;  // column id of each field, -1 for ignored columns
    std::vector<std::string> header_names;
    bool have_header = false;
    bool broad = false;
    bool riftlab_writer = false;  // the file starts with ImuLogWriter's `# riftlab_log_version=` line
    double prev_t = -std::numeric_limits<double>::infinity();
    std::vector<std::string_view> fields;
    std::array<double, kColCount> v{};

    std::size_t pos = 0;
    long line_no = 0;
    while (pos < text.size()) {
        ++line_no;
        const std::size_t nl = text.find('\n', pos);
        const bool terminated = nl != std::string_view::npos;
        const std::string_view raw = text.substr(pos, terminated ? nl - pos : std::string_view::npos);
        pos = terminated ? nl + 1 : text.size();
        const std::string_view line = trim(raw);
        auto where = [&] { return name + ":" + std::to_string(line_no); };
        if (line.empty()) continue;
        if (line.find('\0') != std::string_view::npos) {
            if (!terminated && have_header) {
                ++log.dropped_truncated_lines;
                break;
            }
            return makeError(ErrorCode::kParse, where() + ": binary data (NUL byte) in a text log");
        }
        if (line.front() == '#') {
            if (!terminated) break;  // an unterminated comment carries nothing
            auto m = parseMetadata(line, where(), log, unit_set, frame_set);
            if (!m) return m.error();
            for (const auto& kv : log.metadata) riftlab_writer = riftlab_writer || kv.first == "riftlab_log_version";
            continue;
        }
        // ImuLogWriter ends every line with '\n': in its files an unterminated last line was cut off mid-write, even
        // when what is left still parses ("-0.25" cut to "-0.2"), so it is dropped and counted, never read.
        if (!terminated && have_header && riftlab_writer) {
            ++log.dropped_truncated_lines;
            break;
        }

        fields.clear();
        std::size_t f0 = 0;
        for (;;) {
            const std::size_t comma = line.find(',', f0);
            fields.push_back(
                trim(line.substr(f0, comma == std::string_view::npos ? std::string_view::npos : comma - f0)));
            if (comma == std::string_view::npos) break;
            f0 = comma + 1;
        }

        if (!have_header) {
            have_header = true;
            field_col.assign(fields.size(), -1);
            for (std::size_t i = 0; i < fields.size(); ++i) {
                header_names.emplace_back(fields[i]);
                for (const ColName& cn : kColNames) {
                    if (fields[i] != cn.name) continue;
                    if (col_field[cn.col] >= 0) {
                        return makeError(ErrorCode::kParse, where() + ": column " + std::to_string(i + 1) + " " +
                                                                quoted(fields[i]) + " duplicates column " +
                                                                std::to_string(col_field[cn.col] + 1));
                    }
                    col_field[cn.col] = static_cast<int>(i);
                    field_col[i] = cn.col;
                    broad = broad || cn.broad;
                }
            }
            for (int c : {kT, kGx, kGy, kGz, kAx, kAy, kAz}) {
                if (col_field[c] < 0) {
                    return makeError(ErrorCode::kParse,
                                     where() + ": missing column '" + std::string(kCanonicalNames[c]) +
                                         "' in the header (needs t_s, gyro_x..z or gyr_x..z, accel_x..z or acc_x..z; "
                                         "see docs/log-format.md)");
                }
            }
            const bool has_mag = col_field[kMx] >= 0 || col_field[kMy] >= 0 || col_field[kMz] >= 0;
            if (has_mag && (col_field[kMx] < 0 || col_field[kMy] < 0 || col_field[kMz] < 0)) {
                return makeError(ErrorCode::kParse, where() + ": the header has only some of mag_x, mag_y, mag_z");
            }
            const int nq =
                (col_field[kQw] >= 0) + (col_field[kQx] >= 0) + (col_field[kQy] >= 0) + (col_field[kQz] >= 0);
            if (nq != 0 && nq != 4) {
                return makeError(ErrorCode::kParse,
                                 where() + ": the header has only some of gt_qw, gt_qx, gt_qy, gt_qz");
            }
            const int np = (col_field[kPx] >= 0) + (col_field[kPy] >= 0) + (col_field[kPz] >= 0);
            if (np != 0 && np != 3) {
                return makeError(ErrorCode::kParse, where() + ": the header has only some of gt_px, gt_py, gt_pz");
            }
            if (!unit_set) log.mag_unit = broad ? "uT" : "gauss";
            if (!frame_set) {
                log.gt_frame = (nq == 4 || np == 3) ? (broad ? GroundTruthFrame::kEnu : GroundTruthFrame::kWorld)
                                                    : GroundTruthFrame::kNone;
            }
            continue;
        }

        // A data line. Any failure on an unterminated last line means a writer was cut off: drop it and count it.
        if (fields.size() != field_col.size()) {
            if (!terminated) {
                ++log.dropped_truncated_lines;
                break;
            }
            return makeError(ErrorCode::kParse, where() + ": expected " + std::to_string(field_col.size()) +
                                                    " comma-separated fields as in the header, found " +
                                                    std::to_string(fields.size()));
        }
        bool bad = false;
        std::string bad_msg;
        for (std::size_t i = 0; i < fields.size() && !bad; ++i) {
            const int c = field_col[i];
            if (c < 0) continue;
            if (!parseDouble(fields[i], v[c])) {
                bad = true;
                bad_msg = "column " + std::to_string(i + 1) + " (" + header_names[i] + "): " + quoted(fields[i]) +
                          " is not a number";
                break;
            }
            const bool finite = std::isfinite(v[c]);
            const bool required = c <= kAz;
            if (!finite && (required || std::isinf(v[c]))) {
                // NaN is allowed only where it means "no value" (mag, temperature, host time, ground truth, flags).
                bad = true;
                bad_msg = "column " + std::to_string(i + 1) + " (" + header_names[i] + "): " + quoted(fields[i]) +
                          " is not finite; sensor columns must hold finite numbers";
            }
        }
        if (!bad && v[kT] < prev_t) {
            bad = true;
            bad_msg = "column " + std::to_string(col_field[kT] + 1) + " (" + header_names[col_field[kT]] +
                      "): time goes backwards (" + std::string(fields[col_field[kT]]) + " after " +
                      std::to_string(prev_t) + ")";
        }
        LogRecord rec;
        if (!bad && col_field[kQw] >= 0) {
            if (!std::isnan(v[kQw]) && !std::isnan(v[kQx]) && !std::isnan(v[kQy]) && !std::isnan(v[kQz])) {
                Eigen::Quaterniond q(v[kQw], v[kQx], v[kQy], v[kQz]);
                const double n = q.norm();
                if (!(n > 0.5 && n < 2.0)) {
                    bad = true;
                    bad_msg = "column " + std::to_string(col_field[kQw] + 1) +
                              " (gt_qw): the ground-truth quaternion is not a unit quaternion (norm " +
                              std::to_string(n) + ")";
                } else {
                    rec.gt_orientation =
                        std::abs(n - 1.0) > 1e-9 ? q.normalized() : q;  // keep written values bit-exact
                }
            }
        }
        if (bad) {
            if (!terminated) {
                ++log.dropped_truncated_lines;
                break;
            }
            return makeError(ErrorCode::kParse, where() + ": " + bad_msg);
        }
        ImuSample& s = rec.sample;
        s.t_s = v[kT];
        s.gyro_imu = Eigen::Vector3d(v[kGx], v[kGy], v[kGz]);
        s.accel_imu = Eigen::Vector3d(v[kAx], v[kAy], v[kAz]);
        if (col_field[kMx] >= 0) {
            s.mag_imu = Eigen::Vector3d(v[kMx], v[kMy], v[kMz]);
            s.mag_valid = s.mag_imu.allFinite();
            if (!s.mag_valid) s.mag_imu.setZero();
        } else {
            s.mag_valid = false;
        }
        if (col_field[kMagValid] >= 0 && !(v[kMagValid] != 0.0 && !std::isnan(v[kMagValid]))) s.mag_valid = false;
        if (col_field[kTemp] >= 0) s.temperature_c = v[kTemp];
        if (col_field[kHostT] >= 0) s.host_t_s = v[kHostT];
        if (col_field[kPx] >= 0) {
            const Eigen::Vector3d p(v[kPx], v[kPy], v[kPz]);
            if (p.allFinite()) rec.gt_position_m = p;
        }
        if (col_field[kMovement] >= 0) rec.movement = v[kMovement] != 0.0 && !std::isnan(v[kMovement]);
        prev_t = s.t_s;
        log.records.push_back(std::move(rec));
    }
    if (!have_header) {
        return makeError(ErrorCode::kParse, name + ": empty file (no header line; see docs/log-format.md)");
    }
    return log;
}

}  // namespace riftlab::tracker::log::reference

namespace riftlab::tracker::log::reference {

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class V>
bool sameBits(const Eigen::MatrixBase<V>& a, const Eigen::MatrixBase<V>& b) {
    for (Eigen::Index i = 0; i < a.size(); ++i) {
        if (!sameBits(a[i], b[i])) return false;
    }
    return true;
}

}  // namespace

std::string firstDifference(const ImuLog& a, const ImuLog& b) {
    if (a.name != b.name) return "name " + a.name + " vs " + b.name;
    if (a.gt_frame != b.gt_frame) return "gt_frame";
    if (a.mag_unit != b.mag_unit) return "mag_unit " + a.mag_unit + " vs " + b.mag_unit;
    if (a.dropped_truncated_lines != b.dropped_truncated_lines) return "dropped_truncated_lines";
    if (a.metadata != b.metadata) return "metadata";
    if (a.records.size() != b.records.size()) {
        return "record count " + std::to_string(a.records.size()) + " vs " + std::to_string(b.records.size());
    }
    for (std::size_t i = 0; i < a.records.size(); ++i) {
        const LogRecord& x = a.records[i];
        const LogRecord& y = b.records[i];
        const ImuSample& s = x.sample;
        const ImuSample& t = y.sample;
        const bool same = sameBits(s.t_s, t.t_s) && sameBits(s.gyro_imu, t.gyro_imu) &&
                          sameBits(s.accel_imu, t.accel_imu) && sameBits(s.mag_imu, t.mag_imu) &&
                          sameBits(s.temperature_c, t.temperature_c) && s.mag_valid == t.mag_valid &&
                          sameBits(s.host_t_s, t.host_t_s) && x.movement == y.movement &&
                          x.gt_orientation.has_value() == y.gt_orientation.has_value() &&
                          (!x.gt_orientation || sameBits(x.gt_orientation->coeffs(), y.gt_orientation->coeffs())) &&
                          x.gt_position_m.has_value() == y.gt_position_m.has_value() &&
                          (!x.gt_position_m || sameBits(*x.gt_position_m, *y.gt_position_m));
        if (!same) return "record " + std::to_string(i);
    }
    return {};
}

std::string firstDifference(const Expected<ImuLog>& a, const Expected<ImuLog>& b) {
    if (a.ok() != b.ok()) {
        return std::string("one read failed: ") + (a.ok() ? b.error().message : a.error().message);
    }
    if (!a.ok()) {
        if (a.error().code != b.error().code) return "error codes differ: " + a.error().message;
        if (a.error().message != b.error().message) return "'" + a.error().message + "' vs '" + b.error().message + "'";
        return {};
    }
    return firstDifference(a.value(), b.value());
}

}  // namespace riftlab::tracker::log::reference
