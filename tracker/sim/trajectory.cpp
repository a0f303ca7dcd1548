#include "tracker/sim/trajectory.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

#include "tracker/math.hpp"

namespace riftlab::tracker::sim {

namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    return s;
}

std::vector<std::string_view> splitFields(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        out.push_back(
            trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    return out;
}

bool parseNumber(std::string_view s, double& out) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, out);
    return r.ec == std::errc() && r.ptr == end;
}

}  // namespace

Expected<std::vector<TrajectorySample>> parseTrajectoryCsv(std::string_view text, const std::string& name,
                                                           const TrajectoryLimits& limits) {
    const auto fail = [&name](int line, const std::string& why) {
        std::ostringstream m;
        m << name << ":" << line << ": " << why;
        return makeError(ErrorCode::kParse, m.str());
    };
    static constexpr std::array<const char*, 5> kColumns = {"t_s", "qw", "qx", "qy", "qz"};
    std::array<int, 5> col{-1, -1, -1, -1, -1};
    std::vector<TrajectorySample> out;
    int line_no = 0, last_line = 1;
    bool have_header = false;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t nl = text.find('\n', pos);
        const std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
        pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
        ++line_no;
        const std::string_view line = trim(raw);
        if (line.empty()) continue;
        last_line = line_no;
        const std::vector<std::string_view> f = splitFields(line);
        if (!have_header) {
            for (std::size_t i = 0; i < f.size(); ++i) {
                for (std::size_t c = 0; c < kColumns.size(); ++c) {
                    if (f[i] == kColumns[c] && col[c] < 0) col[c] = static_cast<int>(i);
                }
            }
            if (std::any_of(col.begin(), col.end(), [](int c) { return c < 0; })) {
                return fail(line_no, "no header 't_s,qw,qx,qy,qz' (the first line is '" +
                                         std::string(line.substr(0, 60)) + "')");
            }
            have_header = true;
            continue;
        }
        std::array<double, 5> v{};
        for (std::size_t c = 0; c < kColumns.size(); ++c) {
            if (static_cast<std::size_t>(col[c]) >= f.size()) {
                return fail(line_no, std::string("no value in column ") + kColumns[c]);
            }
            const std::string_view field = f[static_cast<std::size_t>(col[c])];
            if (!parseNumber(field, v[c])) {
                return fail(line_no, std::string("column ") + kColumns[c] + ": '" + std::string(field.substr(0, 40)) +
                                         "' is not a number");
            }
        }
        TrajectorySample s;
        s.line = line_no;
        s.t_s = v[0];
        Eigen::Quaterniond q(v[1], v[2], v[3], v[4]);
        if (!std::isfinite(s.t_s)) return fail(line_no, "t_s is not finite");
        if (!q.coeffs().allFinite()) return fail(line_no, "the quaternion is not finite (NaN or infinite)");
        const double norm = q.norm();
        if (!(std::abs(norm - 1.0) <= limits.norm_tolerance)) {
            std::ostringstream m;
            m << "the quaternion's norm is " << norm << ", not 1 (tolerance " << limits.norm_tolerance << ")";
            return fail(line_no, m.str());
        }
        q.coeffs() /= norm;
        if (!out.empty()) {
            const TrajectorySample& prev = out.back();
            if (!(s.t_s > prev.t_s)) {
                std::ostringstream m;
                m.precision(9);
                m << (s.t_s < prev.t_s ? "time goes back" : "time does not advance") << ": t_s " << s.t_s << " after "
                  << prev.t_s << " (line " << prev.line << ")";
                return fail(line_no, m.str());
            }
            if (s.t_s - prev.t_s > limits.max_gap_s) {
                std::ostringstream m;
                m.precision(6);
                m << "a gap of " << s.t_s - prev.t_s << " s after t_s " << prev.t_s << " (at most " << limits.max_gap_s
                  << " s)";
                return fail(line_no, m.str());
            }
            if (q.coeffs().dot(prev.world_from_head.coeffs()) < 0.0) q.coeffs() = -q.coeffs();
        }
        s.world_from_head = q;
        out.push_back(s);
    }
    if (!have_header) return fail(1, "no header 't_s,qw,qx,qy,qz' (the file is empty)");
    if (out.size() < 2) {
        return fail(last_line, std::to_string(out.size()) + " sample(s): a trajectory needs at least 2");
    }
    std::vector<double> dt(out.size() - 1);
    for (std::size_t i = 1; i < out.size(); ++i) dt[i - 1] = out[i].t_s - out[i - 1].t_s;
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    const double median_dt = dt[dt.size() / 2];
    if (1.0 / median_dt < limits.min_rate_hz) {
        std::ostringstream m;
        m << "the median sample rate is " << 1.0 / median_dt << " Hz, under " << limits.min_rate_hz
          << " Hz (t_s in ms instead of s?)";
        return fail(out.back().line, m.str());
    }
    return out;
}

Expected<OrientationSpline> OrientationSpline::fit(const std::vector<TrajectorySample>& s) {
    if (s.size() < 2) return makeError(ErrorCode::kInvalidArgument, "a trajectory needs at least 2 samples");
    std::vector<double> dt(s.size() - 1);
    for (std::size_t i = 1; i < s.size(); ++i) {
        dt[i - 1] = s[i].t_s - s[i - 1].t_s;
        if (!(dt[i - 1] > 0.0)) return makeError(ErrorCode::kInvalidArgument, "trajectory time must increase");
    }
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    const double median_dt = dt[dt.size() / 2];
    OrientationSpline sp;
    sp.duration_s_ = s.back().t_s - s.front().t_s;
    const long steps = std::max(1L, std::lround(sp.duration_s_ / median_dt));
    sp.step_s_ = sp.duration_s_ / static_cast<double>(steps);
    // Grid points c[0..steps] by slerp between the samples around each grid time (exact at constant rate).
    std::vector<Eigen::Quaterniond> grid;
    grid.reserve(static_cast<std::size_t>(steps) + 1);
    std::size_t j = 0;
    for (long k = 0; k <= steps; ++k) {
        const double t = s.front().t_s + (k == steps ? sp.duration_s_ : static_cast<double>(k) * sp.step_s_);
        while (j + 2 < s.size() && s[j + 1].t_s <= t) ++j;
        const TrajectorySample& a = s[j];
        const TrajectorySample& b = s[j + 1];
        const double f = std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
        const Eigen::Vector3d w = rotationVectorFromQuat(a.world_from_head.conjugate() * b.world_from_head);
        Eigen::Quaterniond q = (a.world_from_head * quatFromRotationVector(f * w)).normalized();
        if (!grid.empty() && q.coeffs().dot(grid.back().coeffs()) < 0.0) q.coeffs() = -q.coeffs();
        grid.push_back(q);
    }
    // One more point at either end, continuing the end step's rotation (so a constant rate stays exact there).
    const auto step = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
        return rotationVectorFromQuat(a.conjugate() * b);
    };
    sp.ctrl_.reserve(grid.size() + 2);
    sp.ctrl_.push_back((grid[0] * quatFromRotationVector(-step(grid[0], grid[1]))).normalized());
    sp.ctrl_.insert(sp.ctrl_.end(), grid.begin(), grid.end());
    const std::size_t n = grid.size();
    sp.ctrl_.push_back((grid[n - 1] * quatFromRotationVector(step(grid[n - 2], grid[n - 1]))).normalized());
    sp.inc_.reserve(sp.ctrl_.size() - 1);
    for (std::size_t i = 0; i + 1 < sp.ctrl_.size(); ++i) sp.inc_.push_back(step(sp.ctrl_[i], sp.ctrl_[i + 1]));
    return sp;
}

Eigen::Quaterniond OrientationSpline::at(double t_s) const {
    // Segment i (grid times i and i + 1) uses c[i-1..i+2], which are ctrl_[i..i+3].
    const double x = t_s / step_s_;
    const long last_segment = static_cast<long>(ctrl_.size()) - 4;
    const long i = std::clamp(static_cast<long>(std::floor(x)), 0L, last_segment);
    const double u = x - static_cast<double>(i), u2 = u * u, u3 = u2 * u;
    // Cumulative uniform cubic B-spline basis.
    const double b1 = (5.0 + 3.0 * u - 3.0 * u2 + u3) / 6.0;
    const double b2 = (1.0 + 3.0 * u + 3.0 * u2 - 2.0 * u3) / 6.0;
    const double b3 = u3 / 6.0;
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Quaterniond q = ctrl_[k] * quatFromRotationVector(b1 * inc_[k]) *
                                 quatFromRotationVector(b2 * inc_[k + 1]) * quatFromRotationVector(b3 * inc_[k + 2]);
    return q.normalized();
}

}  // namespace riftlab::tracker::sim
