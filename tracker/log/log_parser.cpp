#include "tracker/log/log_parser.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace riftlab::tracker::log {

namespace {

// Columns the reader understands; everything else in a header is ignored.
// clang-format off
enum Col : int {
    kT, kGx, kGy, kGz, kAx, kAy, kAz, kMx, kMy, kMz, kTemp, kMagValid, kHostT,
    kQw, kQx, kQy, kQz, kPx, kPy, kPz, kMovement, kColCount
};
static_assert(kColCount == 21, "ImuLogParser's arrays hold one entry per column");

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

static_assert(kRiftlabCsvColumns.size() == kColCount, "Col lists the riftlab CSV columns in their order");
// clang-format on

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
    while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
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

// ---- The bulk path's pieces ----

#if defined(__SSE2__)
// 16-byte masks: field[n] the last n bytes, before[k] the bytes before index k.
struct Masks16 {
    alignas(16) unsigned char field[17][16];
    alignas(16) unsigned char before[17][16];
};
constexpr Masks16 kMasks16 = [] {
    Masks16 m{};
    for (int n = 0; n <= 16; ++n) {
        for (int i = 0; i < 16; ++i) {
            m.field[n][i] = i >= 16 - n ? 0xFF : 0;
            m.before[n][i] = i < n ? 0xFF : 0;
        }
    }
    return m;
}();
// The divisor of sseDecimal's joined digits by the dot's index: 10^(16 - k), 1 without a dot (k = 16).
constexpr double kScale[17] = {1e16, 1e15, 1e14, 1e13, 1e12, 1e11, 1e10, 1e9, 1e8,
                               1e7,  1e6,  1e5,  1e4,  1e3,  1e2,  1e1,  1e0};

__m128i load16(const unsigned char* p) { return _mm_load_si128(reinterpret_cast<const __m128i*>(p)); }

// The field [s, sep) when it is a plain decimal `-?D+(.D+)?` of at most 16 bytes: its digits, as an integer of at
// most 2^53, and 10^j (j <= 15) are exact doubles, so their correctly rounded quotient is the correctly rounded value
// of the decimal, what std::from_chars gives; false for anything else (from_chars reads it then). The field
// is read in one 16-byte load ending at sep (sep - 16 must be readable), all at once: the parse of one field does not
// wait for the previous one, and nothing in it branches on the digits (signs, zeros and lengths vary from line to
// line, and mispredicted branches are most of what a per-character parse costs).
bool sseDecimal(const char* s, const char* sep, double& out) {
    const long len = sep - s;
    if (len < 1 || len > 16) return false;
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(sep - 16));
    const __m128i d = _mm_sub_epi8(x, _mm_set1_epi8('0'));
    const __m128i is_digit = _mm_cmpeq_epi8(_mm_min_epu8(d, _mm_set1_epi8(9)), d);
    const unsigned field = (0xFFFFu << (16 - len)) & 0xFFFFu;
    const unsigned digits = static_cast<unsigned>(_mm_movemask_epi8(is_digit)) & field;
    const unsigned dot = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(x, _mm_set1_epi8('.')))) & field;
    const unsigned first = 1u << (16 - len);
    const unsigned minus = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(x, _mm_set1_epi8('-')))) & first;
    const unsigned first_digit = first << (minus != 0);
    // Every byte a digit, but one dot and a leading minus; a digit first after the sign, and one after the dot.
    const bool plain = (digits | dot | minus) == field && (dot & (dot - 1)) == 0 && (digits & first_digit) != 0 &&
                       (dot & 0x8000u) == 0;
    if (!plain) return false;
    const int k = std::countr_zero(dot | 0x10000u);  // the dot's index (16: none)
    const __m128i value = _mm_and_si128(_mm_and_si128(d, is_digit), load16(kMasks16.field[len]));
    // The fraction moved one place over the dot: the digits as one 16-digit number, 10 times the mantissa where
    // there is a dot (its last byte then 0), the mantissa where there is none.
    const __m128i int_part = _mm_and_si128(value, load16(kMasks16.before[k]));
    const __m128i joined = _mm_or_si128(int_part, _mm_srli_si128(_mm_xor_si128(value, int_part), 1));
    // Digits (byte 0 most significant) to pairs, fours, eights: two 8-digit halves.
    const __m128i pairs = _mm_add_epi16(
        _mm_mullo_epi16(_mm_and_si128(joined, _mm_set1_epi16(0xFF)), _mm_set1_epi16(10)), _mm_srli_epi16(joined, 8));
    const __m128i fours = _mm_madd_epi16(pairs, _mm_set_epi16(1, 100, 1, 100, 1, 100, 1, 100));
    const __m128i fours16 = _mm_packs_epi32(fours, fours);
    const __m128i eights = _mm_madd_epi16(fours16, _mm_set_epi16(1, 10000, 1, 10000, 1, 10000, 1, 10000));
    const std::uint64_t high = static_cast<std::uint32_t>(_mm_cvtsi128_si32(eights));
    const std::uint64_t low = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_srli_si128(eights, 4)));
    const std::uint64_t joined_value = high * 100000000u + low;
    if (joined_value > (std::uint64_t{1} << 53)) return false;
    const double v = static_cast<double>(static_cast<std::int64_t>(joined_value)) / kScale[k];
    out = std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) | std::uint64_t{minus != 0} << 63);  // -0 stays -0
    return true;
}
#endif

// Bit i set where p[i] is ',' or '\n' (64 bytes from p).
std::uint64_t separatorMask(const char* p) {
    std::uint64_t mask = 0;
#if defined(__SSE2__)
    const __m128i comma = _mm_set1_epi8(','), nl = _mm_set1_epi8('\n');
    for (int k = 0; k < 4; ++k) {
        const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * k));
        const int bits = _mm_movemask_epi8(_mm_or_si128(_mm_cmpeq_epi8(x, comma), _mm_cmpeq_epi8(x, nl)));
        mask |= static_cast<std::uint64_t>(static_cast<unsigned>(bits)) << (16 * k);
    }
#else
    for (int i = 0; i < 64; ++i) mask |= static_cast<std::uint64_t>(p[i] == ',' || p[i] == '\n') << i;
#endif
    return mask;
}

// Parses one `# key=value key=value` line into log.metadata and applies the known keys.
Expected<void> parseMetadata(std::string_view line, const std::string& where, ImuLogColumns& log, bool& unit_set,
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
                                 where + ": gt_frame must be world, enu or none, not " + detail::quoted(value));
            frame_set = true;
        }
        log.metadata.emplace_back(std::move(key), std::move(value));
    }
    return {};
}

}  // namespace

namespace detail {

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

}  // namespace detail

ImuLogParser::ImuLogParser(std::string name, Output output)
    : name_(std::move(name)), output_(output), prev_t_(-std::numeric_limits<double>::infinity()) {
    log_.name = detail::baseName(name_);
    col_field_.fill(-1);
}

Expected<void> ImuLogParser::header(const std::vector<std::string_view>& fields) {
    const std::string where = name_ + ":" + std::to_string(line_no_);
    have_header_ = true;
    field_col_.assign(fields.size(), -1);
    for (std::size_t i = 0; i < fields.size(); ++i) {
        header_names_.emplace_back(fields[i]);
        for (const ColName& cn : kColNames) {
            if (fields[i] != cn.name) continue;
            if (col_field_[cn.col] >= 0) {
                return makeError(ErrorCode::kParse, where + ": column " + std::to_string(i + 1) + " " +
                                                        detail::quoted(fields[i]) + " duplicates column " +
                                                        std::to_string(col_field_[cn.col] + 1));
            }
            col_field_[cn.col] = static_cast<int>(i);
            field_col_[i] = cn.col;
            broad_ = broad_ || cn.broad;
        }
    }
    for (int c : {kT, kGx, kGy, kGz, kAx, kAy, kAz}) {
        if (col_field_[c] < 0) {
            return makeError(ErrorCode::kParse,
                             where + ": missing column '" + std::string(kRiftlabCsvColumns[c]) +
                                 "' in the header (needs t_s, gyro_x..z or gyr_x..z, accel_x..z or acc_x..z; "
                                 "see docs/log-format.md)");
        }
    }
    const bool has_mag = col_field_[kMx] >= 0 || col_field_[kMy] >= 0 || col_field_[kMz] >= 0;
    if (has_mag && (col_field_[kMx] < 0 || col_field_[kMy] < 0 || col_field_[kMz] < 0)) {
        return makeError(ErrorCode::kParse, where + ": the header has only some of mag_x, mag_y, mag_z");
    }
    const int nq = (col_field_[kQw] >= 0) + (col_field_[kQx] >= 0) + (col_field_[kQy] >= 0) + (col_field_[kQz] >= 0);
    if (nq != 0 && nq != 4) {
        return makeError(ErrorCode::kParse, where + ": the header has only some of gt_qw, gt_qx, gt_qy, gt_qz");
    }
    const int np = (col_field_[kPx] >= 0) + (col_field_[kPy] >= 0) + (col_field_[kPz] >= 0);
    if (np != 0 && np != 3) {
        return makeError(ErrorCode::kParse, where + ": the header has only some of gt_px, gt_py, gt_pz");
    }
    bulk_ = std::endian::native == std::endian::little &&
            std::all_of(field_col_.begin(), field_col_.end(), [](int c) { return c >= 0; });
    if (!unit_set_) log_.mag_unit = broad_ ? "uT" : "gauss";
    if (!frame_set_) {
        log_.gt_frame = (nq == 4 || np == 3) ? (broad_ ? GroundTruthFrame::kEnu : GroundTruthFrame::kWorld)
                                             : GroundTruthFrame::kNone;
    }
    return {};
}

// What slowLine accepts of a data line whose fields all parsed: the same conditions, without the messages.
bool ImuLogParser::rowAcceptable(const double* v) const {
    for (int c = 0; c < kColCount; ++c) {
        if (col_field_[c] < 0 || std::isfinite(v[c])) continue;
        if (c <= kAz || std::isinf(v[c])) return false;
    }
    if (v[kT] < prev_t_) return false;
    if (col_field_[kQw] >= 0 && !std::isnan(v[kQw]) && !std::isnan(v[kQx]) && !std::isnan(v[kQy]) &&
        !std::isnan(v[kQz])) {
        const double n = Eigen::Quaterniond(v[kQw], v[kQx], v[kQy], v[kQz]).norm();
        if (!(n > 0.5 && n < 2.0)) return false;
    }
    return true;
}

// rowAcceptable where every value is finite (sseDecimal's).
bool ImuLogParser::plainRowAcceptable(const double* v) const {
    if (v[kT] < prev_t_) return false;
    if (col_field_[kQw] >= 0) {
        const double n = Eigen::Quaterniond(v[kQw], v[kQx], v[kQy], v[kQz]).norm();
        if (!(n > 0.5 && n < 2.0)) return false;
    }
    return true;
}

void ImuLogParser::reserve(std::size_t line_bytes) {
    reserved_ = true;
    if (expected_bytes_ == 0 || line_bytes == 0) return;
    // Lines vary in length: a little spare, then the vectors grow as usual. Reserved pages cost no memory until used.
    const std::size_t n = expected_bytes_ / line_bytes + expected_bytes_ / line_bytes / 8 + 16;
    auto reserve = [&](auto& v, bool used) {
        if (used) v.reserve(n);
    };
    if (output_ == Output::kRecords) {
        records_.reserve(n);
        if (advice_) advice_(records_.data(), records_.capacity() * sizeof(LogRecord));
        return;
    }
    ImuLogColumns& l = log_;
    const bool mag = col_field_[kMx] >= 0, temp = col_field_[kTemp] >= 0, host = col_field_[kHostT] >= 0;
    const bool gt_q = col_field_[kQw] >= 0, gt_p = col_field_[kPx] >= 0, movement = col_field_[kMovement] >= 0;
    if (block_) {
        const std::size_t per_sample = sizeof(double) + 2 * sizeof(Eigen::Vector3d) + 1 +
                                       (mag ? sizeof(Eigen::Vector3d) : 0) + (temp ? sizeof(double) : 0) +
                                       (host ? sizeof(double) : 0) + (gt_q ? sizeof(Eigen::Quaterniond) : 0) +
                                       (gt_p ? sizeof(Eigen::Vector3d) : 0) + (movement ? 1 : 0);
        l.useMemory(block_(n * per_sample + 10 * 64));  // 64: each column's alignment
    }
    reserve(l.t_s, true);
    reserve(l.gyro, true);
    reserve(l.accel, true);
    reserve(l.mag_valid, true);
    reserve(l.mag, mag);
    reserve(l.temperature_c, temp);
    reserve(l.host_t_s, host);
    reserve(l.gt_q, gt_q);
    reserve(l.gt_p, gt_p);
    reserve(l.movement, movement);
}

// LogRecord of a row, as the reader before ImuLogColumns built it.
void ImuLogParser::emitRecord(const double* v) {
    LogRecord& rec = records_.emplace_back();
    if (col_field_[kQw] >= 0 && !std::isnan(v[kQw]) && !std::isnan(v[kQx]) && !std::isnan(v[kQy]) &&
        !std::isnan(v[kQz])) {
        Eigen::Quaterniond q(v[kQw], v[kQx], v[kQy], v[kQz]);
        const double n = q.norm();
        rec.gt_orientation = std::abs(n - 1.0) > 1e-9 ? q.normalized() : q;  // keep written values bit-exact
    }
    ImuSample& s = rec.sample;
    s.t_s = v[kT];
    s.gyro_imu = Eigen::Vector3d(v[kGx], v[kGy], v[kGz]);
    s.accel_imu = Eigen::Vector3d(v[kAx], v[kAy], v[kAz]);
    if (col_field_[kMx] >= 0) {
        s.mag_imu = Eigen::Vector3d(v[kMx], v[kMy], v[kMz]);
        s.mag_valid = s.mag_imu.allFinite();
        if (!s.mag_valid) s.mag_imu.setZero();
    } else {
        s.mag_valid = false;
    }
    if (col_field_[kMagValid] >= 0 && !(v[kMagValid] != 0.0 && !std::isnan(v[kMagValid]))) s.mag_valid = false;
    if (col_field_[kTemp] >= 0) s.temperature_c = v[kTemp];
    if (col_field_[kHostT] >= 0) s.host_t_s = v[kHostT];
    if (col_field_[kPx] >= 0) {
        const Eigen::Vector3d p(v[kPx], v[kPy], v[kPz]);
        if (p.allFinite()) rec.gt_position_m = p;
    }
    if (col_field_[kMovement] >= 0) rec.movement = v[kMovement] != 0.0 && !std::isnan(v[kMovement]);
    prev_t_ = s.t_s;
}

void ImuLogParser::emit(const double* v) {
    if (output_ == Output::kRecords) {
        emitRecord(v);
        return;
    }
    if (placed_ && row_ >= cap_rows_) {
        if (out_ != &log_) {  // a tail: never past the capacity (feedTail then reports it not clean)
            overflow_ = true;
            return;
        }
        unplace();
    }
    if (placed_) {
        if (row_ == first_row_) first_t_ = v[kT];
        emitWith(v, *out_, [i = row_](auto& col, const auto& x) { col[i] = x; });
        ++row_;
        return;
    }
    emitWith(v, log_, [](auto& col, const auto& x) { col.push_back(x); });
}

// One row's values into the columns of `l`, each through put(column, value).
template <class Put>
void ImuLogParser::emitWith(const double* v, ImuLogColumns& l, Put put) {
    put(l.t_s, v[kT]);
    put(l.gyro, Eigen::Vector3d(v[kGx], v[kGy], v[kGz]));
    put(l.accel, Eigen::Vector3d(v[kAx], v[kAy], v[kAz]));
    bool mag_valid = false;
    if (col_field_[kMx] >= 0) {
        Eigen::Vector3d m(v[kMx], v[kMy], v[kMz]);
        mag_valid = m.allFinite();
        if (!mag_valid) m.setZero();
        put(l.mag, m);
    }
    if (col_field_[kMagValid] >= 0 && !(v[kMagValid] != 0.0 && !std::isnan(v[kMagValid]))) mag_valid = false;
    put(l.mag_valid, std::uint8_t{mag_valid ? std::uint8_t{1} : std::uint8_t{0}});
    if (col_field_[kTemp] >= 0) put(l.temperature_c, v[kTemp]);
    if (col_field_[kHostT] >= 0) put(l.host_t_s, v[kHostT]);
    if (col_field_[kQw] >= 0) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        Eigen::Quaterniond q(nan, nan, nan, nan);
        if (!std::isnan(v[kQw]) && !std::isnan(v[kQx]) && !std::isnan(v[kQy]) && !std::isnan(v[kQz])) {
            q = Eigen::Quaterniond(v[kQw], v[kQx], v[kQy], v[kQz]);
            const double n = q.norm();
            if (std::abs(n - 1.0) > 1e-9) q = q.normalized();  // within 1e-9 of unit: kept bit-exact
        }
        put(l.gt_q, q);
    }
    if (col_field_[kPx] >= 0) put(l.gt_p, Eigen::Vector3d(v[kPx], v[kPy], v[kPz]));
    if (col_field_[kMovement] >= 0)
        put(l.movement,
            std::uint8_t{v[kMovement] != 0.0 && !std::isnan(v[kMovement]) ? std::uint8_t{1} : std::uint8_t{0}});
    prev_t_ = v[kT];
}

// f(column, the same column of each of `more`...) for every column of `l` this header fills.
template <class F, class... More>
void ImuLogParser::forEachColumn(ImuLogColumns& l, F&& f, More&... more) {
    f(l.t_s, more.t_s...);
    f(l.gyro, more.gyro...);
    f(l.accel, more.accel...);
    f(l.mag_valid, more.mag_valid...);
    if (col_field_[kMx] >= 0) f(l.mag, more.mag...);
    if (col_field_[kTemp] >= 0) f(l.temperature_c, more.temperature_c...);
    if (col_field_[kHostT] >= 0) f(l.host_t_s, more.host_t_s...);
    if (col_field_[kQw] >= 0) f(l.gt_q, more.gt_q...);
    if (col_field_[kPx] >= 0) f(l.gt_p, more.gt_p...);
    if (col_field_[kMovement] >= 0) f(l.movement, more.movement...);
}

bool ImuLogParser::placeRows() {
    if (output_ != Output::kColumns || placed_ || !have_header_ || !reserved_) return false;
    ImuLogColumns& l = log_;
    std::size_t cap = l.t_s.capacity();
    forEachColumn(l, [&](auto& col) { cap = std::min(cap, col.capacity()); });
    if (cap <= l.t_s.size()) return false;
    row_ = l.t_s.size();
    forEachColumn(l, [&](auto& col) { col.resize(cap); });  // within the capacity: no reallocation
    placed_ = true;
    out_ = &l;
    cap_rows_ = cap;
    first_row_ = cap;  // no first-time bookkeeping for this parser
    return true;
}

// Back to appending: the columns trimmed to the rows written (no reallocation, no copy).
void ImuLogParser::unplace() {
    if (!placed_) return;
    forEachColumn(log_, [&](auto& col) { col.resize(row_); });
    placed_ = false;
}

std::size_t ImuLogParser::maxDataLines(std::string_view text) {
    std::size_t n = 0;
    const char* p = text.data();
    const char* const end = p + text.size();
    while (p < end) {
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        if (!nl) nl = end;
        if (nl != p && *p != '#') ++n;
        p = nl + 1;
    }
    return n;
}

// The bulk path, in front of fastLine: the separators of 64 bytes at a time found first (so that the fields of a line
// parse independently of each other, not each after the previous one's end), each field an sseDecimal or, failing
// that, read as fastLine reads it. Takes data lines while it accepts them (fastLine's conditions exactly: the same
// lines, the same values) and stops at the first line it does not take, or within 64 bytes of `end`, leaving p at
// that line's start.
void ImuLogParser::bulkLines(const char*& p, const char* end) {
    if (!bulk_ || end - p < 128) return;
    const char* const lo = p;                  // sseDecimal reads the 16 bytes before a field's end from here on
    const char* const chunk_limit = end - 64;  // a 64-byte chunk starts before it
    const std::size_t n = field_col_.size();
    const int* const cols = field_col_.data();
    double* const v = v_.data();
    const char* base = p;
    std::uint64_t mask = separatorMask(base);
    while (p < chunk_limit) {
        const char* start = p;
        bool plain = true;
        std::size_t i = 0;
        for (; i < n; ++i) {
            while (mask == 0) {
                base += 64;
                if (base >= chunk_limit) return;
                mask = separatorMask(base);
            }
            const char* sep = base + std::countr_zero(mask);
            mask &= mask - 1;
            if (*sep != (i + 1 < n ? ',' : '\n')) break;
            double& x = v[cols[i]];
#if defined(__SSE2__)
            const bool decimal = sep - lo >= 16 && sseDecimal(start, sep, x);
#else
            const bool decimal = false;
#endif
            if (!decimal) {
                // fastLine's reading of the field: blanks, an optional '+', from_chars, blanks.
                const char* q = start;
                while (isBlank(*q)) ++q;
                if (*q == '+') ++q;
                const auto r = std::from_chars(q, sep, x);
                if (r.ec != std::errc()) break;
                q = r.ptr;
                while (isBlank(*q)) ++q;
                if (q != sep) break;
                plain = false;
            }
            start = sep + 1;
        }
        if (i < n || !(plain ? plainRowAcceptable(v) : rowAcceptable(v))) {
            if (++bulk_misses_ > kBulkMissLimit) bulk_ = false;
            return;
        }
        ++line_no_;
        if (!reserved_) reserve(static_cast<std::size_t>(start - p));
        emit(v);
        p = start;
    }
}

// The fast path: a data line of numbers, commas and blanks around them, ending in '\n' before `end`. False (nothing
// consumed, nothing emitted) for any line it does not take as it stands; slowLine then reads it.
bool ImuLogParser::fastLine(const char* p, const char* end, const char*& next) {
    const char* q = p;
    while (isBlank(*q)) ++q;
    if (*q == '#' || *q == '\n') return false;
    double* v = v_.data();
    const std::size_t n = field_col_.size();
    for (std::size_t i = 0; i < n; ++i) {
        while (isBlank(*q)) ++q;
        const int c = field_col_[i];
        if (c >= 0) {
            if (*q == '+') ++q;
            const auto r = std::from_chars(q, end, v[c]);
            if (r.ec != std::errc()) return false;
            q = r.ptr;
            while (isBlank(*q)) ++q;
        } else {
            while (*q != ',' && *q != '\n' && *q != '\0') ++q;
            if (*q == '\0') return false;
        }
        if (*q != (i + 1 < n ? ',' : '\n')) return false;
        ++q;
    }
    if (!rowAcceptable(v)) return false;
    if (!reserved_) reserve(static_cast<std::size_t>(q - p));
    emit(v);
    next = q;
    return true;
}

// The full line reader (every line the fast path passes on, and the last line when unterminated).
Expected<ImuLogParser::Step> ImuLogParser::slowLine(std::string_view raw, bool terminated) {
    std::string_view line = trim(raw);
    auto where = [&] { return name_ + ":" + std::to_string(line_no_); };
    // A byte-order mark that another program wrote before the first line.
    if (!have_header_ && log_.metadata.empty() && line.substr(0, 3) == "\xEF\xBB\xBF") line = trim(line.substr(3));
    if (line.empty()) return Step::kNext;
    if (!have_header_ && line.rfind("# riftlab-dk1-raw", 0) == 0) {
        return makeError(ErrorCode::kParse, name_ +
                                                ": is a raw report file (riftlab record --raw), not a log: "
                                                "replay it with --source raw:FILE, or make a log of it with "
                                                "`riftlab record --source raw:FILE --out LOG`");
    }
    if (line.find('\0') != std::string_view::npos) {
        if (!terminated && have_header_) {
            ++log_.dropped_truncated_lines;
            return Step::kStop;
        }
        return makeError(ErrorCode::kParse, where() + ": binary data (NUL byte) in a text log");
    }
    if (line.front() == '#') {
        if (!terminated) return Step::kStop;  // an unterminated comment carries nothing
        auto m = parseMetadata(line, where(), log_, unit_set_, frame_set_);
        if (!m) return m.error();
        for (const auto& kv : log_.metadata) riftlab_writer_ = riftlab_writer_ || kv.first == "riftlab_log_version";
        return Step::kNext;
    }
    // ImuLogWriter ends every line with '\n': in its files an unterminated last line was cut off mid-write, even
    // when what is left still parses ("-0.25" cut to "-0.2"), so it is dropped and counted, never read.
    if (!terminated && have_header_ && riftlab_writer_) {
        ++log_.dropped_truncated_lines;
        return Step::kStop;
    }

    fields_.clear();
    std::size_t f0 = 0;
    for (;;) {
        const std::size_t comma = line.find(',', f0);
        fields_.push_back(trim(line.substr(f0, comma == std::string_view::npos ? std::string_view::npos : comma - f0)));
        if (comma == std::string_view::npos) break;
        f0 = comma + 1;
    }
    if (!have_header_) {
        auto h = header(fields_);
        if (!h) return h.error();
        return Step::kNext;
    }

    // A data line. Any failure on an unterminated last line means a writer was cut off: drop it and count it.
    const std::vector<std::string_view>& fields = fields_;
    double* v = v_.data();
    if (fields.size() != field_col_.size()) {
        if (!terminated) {
            ++log_.dropped_truncated_lines;
            return Step::kStop;
        }
        return makeError(ErrorCode::kParse, where() + ": expected " + std::to_string(field_col_.size()) +
                                                " comma-separated fields as in the header, found " +
                                                std::to_string(fields.size()));
    }
    bool bad = false;
    std::string bad_msg;
    for (std::size_t i = 0; i < fields.size() && !bad; ++i) {
        const int c = field_col_[i];
        if (c < 0) continue;
        if (!parseDouble(fields[i], v[c])) {
            bad = true;
            bad_msg = "column " + std::to_string(i + 1) + " (" + header_names_[i] + "): " + detail::quoted(fields[i]) +
                      " is not a number";
            break;
        }
        const bool finite = std::isfinite(v[c]);
        const bool required = c <= kAz;
        if (!finite && (required || std::isinf(v[c]))) {
            // NaN is allowed only where it means "no value" (mag, temperature, host time, ground truth, flags).
            bad = true;
            bad_msg = "column " + std::to_string(i + 1) + " (" + header_names_[i] + "): " + detail::quoted(fields[i]) +
                      " is not finite; sensor columns must hold finite numbers";
        }
    }
    if (!bad && v[kT] < prev_t_) {
        bad = true;
        bad_msg = "column " + std::to_string(col_field_[kT] + 1) + " (" + header_names_[col_field_[kT]] +
                  "): time goes backwards (" + std::string(fields[col_field_[kT]]) + " after " +
                  std::to_string(prev_t_) + ")";
    }
    if (!bad && col_field_[kQw] >= 0) {
        if (!std::isnan(v[kQw]) && !std::isnan(v[kQx]) && !std::isnan(v[kQy]) && !std::isnan(v[kQz])) {
            const double n = Eigen::Quaterniond(v[kQw], v[kQx], v[kQy], v[kQz]).norm();
            if (!(n > 0.5 && n < 2.0)) {
                bad = true;
                bad_msg = "column " + std::to_string(col_field_[kQw] + 1) +
                          " (gt_qw): the ground-truth quaternion is not a unit quaternion (norm " + std::to_string(n) +
                          ")";
            }
        }
    }
    if (bad) {
        if (!terminated) {
            ++log_.dropped_truncated_lines;
            return Step::kStop;
        }
        return makeError(ErrorCode::kParse, where() + ": " + bad_msg);
    }
    if (!reserved_) reserve(raw.size() + 1);
    emit(v);
    return Step::kNext;
}

Expected<void> ImuLogParser::completeLines(const char* begin, const char* end) {
    const char* p = begin;
    while (p < end) {
        if (have_header_) {
            bulkLines(p, end);
            if (p >= end) break;
        }
        ++line_no_;
        const char* next = nullptr;
        if (have_header_ && fastLine(p, end, next)) {
            p = next;
            continue;
        }
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        auto step = slowLine(std::string_view(p, static_cast<std::size_t>(nl - p)), true);
        if (!step) {
            failed_ = true;
            return step.error();
        }
        p = nl + 1;
    }
    return {};
}

Expected<void> ImuLogParser::feed(std::string_view text) {
    if (failed_) return makeError(ErrorCode::kInternal, name_ + ": ImuLogParser::feed after an error");
    if (!carry_.empty()) {
        const std::size_t nl = text.find('\n');
        if (nl == std::string_view::npos) {
            carry_.append(text);
            return {};
        }
        carry_.append(text.substr(0, nl + 1));
        text.remove_prefix(nl + 1);
        auto r = completeLines(carry_.data(), carry_.data() + carry_.size());
        carry_.clear();
        if (!r) return r;
    }
    const void* last = text.empty() ? nullptr : memrchr(text.data(), '\n', text.size());
    if (!last) {
        carry_.append(text);
        return {};
    }
    const char* end = static_cast<const char*>(last) + 1;
    auto r = completeLines(text.data(), end);
    if (!r) return r;
    carry_.assign(end, text.data() + text.size());
    return {};
}

ImuLogParser ImuLogParser::tail() const {
    ImuLogParser t(name_, output_);
    t.advice_ = advice_;
    // The tail's columns stay on the heap (block_ not passed on): a fourth block per file pushed the others out of
    // the IO layer's cache of freed blocks, and the page faults of fresh ones cost more than the second thread saves.
    t.have_header_ = have_header_;
    t.broad_ = broad_;
    t.riftlab_writer_ = riftlab_writer_;
    t.bulk_ = bulk_;
    t.unit_set_ = unit_set_;
    t.frame_set_ = frame_set_;
    t.col_field_ = col_field_;
    t.field_col_ = field_col_;
    t.header_names_ = header_names_;
    t.log_.mag_unit = log_.mag_unit;
    t.log_.gt_frame = log_.gt_frame;
    if (placed_) {
        t.placed_ = true;
        t.out_ = out_;
        t.cap_rows_ = cap_rows_;
        t.startRow(cap_rows_);  // nothing written until startRow
    }
    return t;
}

bool ImuLogParser::feedTail(std::string_view text) {
    if (!have_header_ || failed_ || text.empty() || text.back() != '\n') return false;
    const char* p = text.data();
    const char* const end = p + text.size();
    while (p < end) {
        bulkLines(p, end);
        if (p >= end) break;
        ++line_no_;
        const char* next = nullptr;
        if (fastLine(p, end, next)) {
            p = next;
            continue;
        }
        while (isBlank(*p)) ++p;  // a blank line: nothing for slowLine to do either
        if (*p != '\n') return false;
        ++p;
    }
    return !overflow_;
}

Expected<void> ImuLogParser::feedAfter(ImuLogParser&& t, bool tail_clean, std::string_view tail_text) {
    if (placed_ || t.placed_) {
        // The tail wrote its rows into these columns from its first row: joined when that is where this part ends.
        const std::size_t n = t.row_ - t.first_row_;
        const bool goes_back = n > 0 && t.first_t_ < prev_t_;
        if (!tail_clean || !readyForTail() || !placed_ || !t.placed_ || t.out_ != out_ || t.first_row_ != row_ ||
            goes_back)
            return feed(tail_text);  // over whatever the tail wrote
        line_no_ += t.line_no_;
        row_ = t.row_;
        if (n > 0) prev_t_ = t.prev_t_;
        return {};
    }
    const bool records = output_ == Output::kRecords;
    const std::size_t n = records ? t.records_.size() : t.log_.t_s.size();
    const bool goes_back = n > 0 && (records ? t.records_.front().sample.t_s : t.log_.t_s.front()) < prev_t_;
    if (!tail_clean || !readyForTail() || t.output_ != output_ || goes_back) return feed(tail_text);
    line_no_ += t.line_no_;
    if (n == 0) return {};
    if (!reserved_) reserve(tail_text.size() / n);
    if (records) {
        records_.insert(records_.end(), t.records_.begin(), t.records_.end());
    } else {
        const ImuLogColumns& m = t.log_;
        forEachColumn(
            log_, [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); }, m);
    }
    prev_t_ = t.prev_t_;
    return {};
}

Expected<ImuLogColumns> ImuLogParser::finish() {
    if (auto r = end(); !r) return r.error();
    unplace();
    return std::move(log_);
}

Expected<ImuLog> ImuLogParser::finishRecords() {
    if (auto r = end(); !r) return r.error();
    ImuLog log;
    log.name = std::move(log_.name);
    log.gt_frame = log_.gt_frame;
    log.mag_unit = std::move(log_.mag_unit);
    log.records = std::move(records_);
    log.dropped_truncated_lines = log_.dropped_truncated_lines;
    log.metadata = std::move(log_.metadata);
    return log;
}

Expected<void> ImuLogParser::end() {
    if (failed_) return makeError(ErrorCode::kInternal, name_ + ": ImuLogParser::finish after an error");
    if (!carry_.empty()) {
        ++line_no_;
        auto step = slowLine(carry_, false);
        carry_.clear();
        if (!step) {
            failed_ = true;
            return step.error();
        }
    }
    if (!have_header_) {
        return makeError(ErrorCode::kParse, name_ + ": empty file (no header line; see docs/log-format.md)");
    }
    return {};
}

}  // namespace riftlab::tracker::log
