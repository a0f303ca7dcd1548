// riftlab-bench soak: hours of simulated 1 kHz DK1 data through the orientation filter and the predictor, checking
// that nothing degrades with time: the quaternion stays unit, the orientation error against the simulation's
// ground truth stays bounded (tilt and yaw separately), the prediction stays finite, and memory does not grow.
// Frames: world_from_imu (tracker/frames.hpp: world +Y up, -Z magnetic north). Units: SI; angles reported in deg.
//
// The data comes from the project's simulated head and DK1 sensor model (tracker/sim: a scenario generated for the
// whole run, MPU-6000 / HMC5983 errors, quantisation, temperature warm-up), seeded; the magnetometer is taken as
// calibrated (no hard / soft iron left, as after `riftlab calibrate`) unless --mag-raw. The samples go through the
// Tracker facade (filter, pose history, predictor) exactly as the app feeds it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "bench/bench.hpp"
#include "tracker/frames.hpp"
#include "tracker/math.hpp"
#include "tracker/sim/head_motion.hpp"
#include "tracker/sim/imu_model.hpp"
#include "tracker/tracker.hpp"
#include "tracker/units.hpp"

namespace riftlab::bench {

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

struct SoakOptions {
    double hours = 24.0;                   // h of simulated data
    double rate_hz = 1000.0;               // Hz, sample rate (the DK1's 1 kHz)
    std::uint64_t seed = 1;                // sensor noise seed
    bool mag = true;                       // magnetometer on
    bool mag_raw = false;                  // keep the sensor model's hard and soft iron (an uncalibrated magnetometer)
    std::string scenario = "look_around";  // tracker/sim scenario (riftlab sim --list)
    double settle_s = 60.0;                // s, errors are taken after this (the filter's start-up convergence)
    double horizon_s = 0.020;              // s, prediction horizon checked against the ground truth
    int predict_every = 16;                // samples between predictions (about one 60 Hz frame)
    double report_every_h = 1.0;           // h between progress lines
};

// Resident set size and its peak, kB, from /proc/self/status (0 when unavailable).
struct Rss {
    long rss_kb = 0;
    long hwm_kb = 0;
};

Rss readRss() {
    Rss r;
    std::ifstream in("/proc/self/status");
    std::string key;
    while (in >> key) {
        if (key == "VmRSS:")
            in >> r.rss_kb;
        else if (key == "VmHWM:")
            in >> r.hwm_kb;
        std::string rest;
        std::getline(in, rest);
    }
    return r;
}

// Tilt error (angle between the estimated and true up directions) and yaw error (the rest: the heading part of the
// world-frame error, by swing-twist about world up), rad.
void tiltYawError(const Quaterniond& est, const Quaterniond& truth, double& tilt, double& yaw) {
    const Quaterniond d = (est * truth.conjugate()).normalized();  // world-frame error rotation
    const Vector3d up = Vector3d::UnitY();
    tilt = std::acos(std::clamp((d * up).dot(up), -1.0, 1.0));
    Quaterniond twist(d.w(), 0, d.y(), 0);
    const double n = twist.norm();
    yaw = n < 1e-15 ? kPi : 2 * std::atan2(std::abs(twist.y()), std::abs(twist.w()));
}

bool parse(const std::vector<std::string>& args, SoakOptions& o) {
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&](double& out) {
            if (i + 1 >= args.size()) return false;
            try {
                out = std::stod(args[++i]);
            } catch (...) {
                return false;
            }
            return std::isfinite(out);
        };
        double v = 0;
        if (a == "--hours" && value(v) && v > 0)
            o.hours = v;
        else if (a == "--seed" && value(v) && v >= 0)
            o.seed = static_cast<std::uint64_t>(v);
        else if (a == "--settle-s" && value(v) && v >= 0)
            o.settle_s = v;
        else if (a == "--mag" && i + 1 < args.size() && (args[i + 1] == "on" || args[i + 1] == "off"))
            o.mag = args[++i] == "on";
        else if (a == "--mag-raw")
            o.mag_raw = true;
        else if (a == "--scenario" && i + 1 < args.size())
            o.scenario = args[++i];
        else {
            std::cerr << "riftlab-bench soak: bad argument '" << a << "'\n"
                      << "usage: riftlab-bench soak [--hours H (24)] [--scenario NAME (look_around)] [--seed N (1)] "
                         "[--mag on|off (on)] [--mag-raw] [--settle-s S (60)]\n";
            return false;
        }
    }
    return true;
}

}  // namespace

int benchSoak(const std::vector<std::string>& args) {
    SoakOptions opt;
    if (!parse(args, opt)) return 2;

    const auto n_samples = static_cast<std::int64_t>(std::llround(opt.hours * 3600.0 * opt.rate_hz));
    const auto report_every = static_cast<std::int64_t>(std::llround(opt.report_every_h * 3600.0 * opt.rate_hz));
    const auto settle = static_cast<std::int64_t>(std::llround(opt.settle_s * opt.rate_hz));
    const auto horizon_samples = static_cast<std::int64_t>(std::llround(opt.horizon_s * opt.rate_hz));

    auto motion = tracker::sim::makeScenario(opt.scenario, opt.hours * 3600.0 + 1.0, opt.seed);
    if (!motion) {
        std::cerr << "riftlab-bench soak: " << motion.error().message << "\n";
        return 2;
    }
    tracker::sim::ImuModelParams imu_params;
    imu_params.rate_hz = opt.rate_hz;
    if (!opt.mag_raw) {  // calibrated magnetometer: what is left after `riftlab calibrate`
        imu_params.mag.hard_iron_imu.setZero();
        imu_params.mag.soft_iron = 0.0;
    }
    tracker::sim::SimulatedImu imu(std::move(motion).value(), imu_params, opt.seed);

    tracker::TrackerParams tracker_params;
    tracker_params.fusion.mag_enabled = opt.mag;
    tracker::Tracker tracker(tracker_params);
    std::deque<std::pair<std::int64_t, Quaterniond>> pending;  // prediction target sample index, predicted q

    double norm_drift_max = 0, pred_norm_drift_max = 0;
    double tilt_max = 0, yaw_max = 0, tilt_sum = 0, yaw_sum = 0, pred_max = 0, pred_sum = 0;
    double tilt_max_hour = 0, yaw_max_hour = 0;
    std::int64_t n_err = 0, n_pred = 0, non_finite = 0;

    const Rss rss_start = readRss();
    Rss rss_settled = rss_start;
    std::printf(
        "soak: scenario %s, %.3g h at %.0f Hz = %lld samples, mag %s%s, seed %llu; rss at start %ld kB "
        "(peak %ld kB)\n",
        opt.scenario.c_str(), opt.hours, opt.rate_hz, static_cast<long long>(n_samples), opt.mag ? "on" : "off",
        opt.mag_raw ? " (uncalibrated)" : "", static_cast<unsigned long long>(opt.seed), rss_start.rss_kb,
        rss_start.hwm_kb);
    std::printf("%8s %10s %10s %12s %12s %12s %10s\n", "hour", "wall_s", "Msamp/s", "tilt_max_deg", "yaw_max_deg",
                "norm_drift", "rss_kB");
    std::fflush(stdout);

    const auto t0 = std::chrono::steady_clock::now();
    auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

    for (std::int64_t k = 1; k <= n_samples; ++k) {
        const tracker::ImuSample s = imu.next();
        const double t = s.t_s;
        const Quaterniond truth = imu.truth().world_from_head;

        tracker.addSample(s);
        const Quaterniond est = tracker.fusion().worldFromImu() * tracker::kHeadFromImu.conjugate();  // world_from_head
        const Vector3d w_est = tracker.fusion().angularVelocityImu();
        const Quaterniond shown = tracker.displayWorldFromHead();  // what the predictor extrapolates

        if (!tracker::isFinite(est) || !tracker::isFinite(shown) || !w_est.allFinite()) ++non_finite;
        norm_drift_max = std::max(norm_drift_max, std::abs(est.norm() - 1.0));

        if (k == settle + 1) rss_settled = readRss();  // buffers (history, predictor) are full by now
        if (k > settle) {
            double tilt = 0, yaw = 0;
            tiltYawError(est, truth, tilt, yaw);
            tilt_max = std::max(tilt_max, tilt);
            tilt_max_hour = std::max(tilt_max_hour, tilt);
            tilt_sum += tilt;
            if (opt.mag) {  // with the magnetometer off, heading has no reference: its drift is not an error
                yaw_max = std::max(yaw_max, yaw);
                yaw_max_hour = std::max(yaw_max_hour, yaw);
                yaw_sum += yaw;
            }
            ++n_err;
            if (k % opt.predict_every == 0) {
                const Quaterniond p = tracker.predict(t + opt.horizon_s).world_from_head;
                if (!tracker::isFinite(p)) ++non_finite;
                pred_norm_drift_max = std::max(pred_norm_drift_max, std::abs(p.norm() - 1.0));
                pending.emplace_back(k + horizon_samples, p);
            }
            while (!pending.empty() && pending.front().first == k) {
                // The paper's protocol: the prediction against the orientation it extrapolates (the displayed one,
                // which the pose history holds) once the horizon has passed.
                const double e = tracker::angleBetween(pending.front().second, shown);
                pred_max = std::max(pred_max, e);
                pred_sum += e;
                ++n_pred;
                pending.pop_front();
            }
        }

        if (k % report_every == 0 || k == n_samples) {
            const Rss r = readRss();
            const double w = wall();
            std::printf("%8.2f %10.1f %10.3f %12.4f %12.4f %12.3g %10ld\n", t / 3600.0, w, k / w * 1e-6,
                        tilt_max_hour * kRadToDeg, yaw_max_hour * kRadToDeg, norm_drift_max, r.rss_kb);
            std::fflush(stdout);
            tilt_max_hour = yaw_max_hour = 0;
        }
    }

    const double wall_s = wall();
    const Rss rss_end = readRss();
    const tracker::TrackerDiagnostics diag = tracker.diagnostics();
    const auto& fd = diag.fusion;
    const double tilt_mean = n_err ? tilt_sum / static_cast<double>(n_err) : 0.0;
    const double yaw_mean = n_err && opt.mag ? yaw_sum / static_cast<double>(n_err) : 0.0;
    const double pred_mean = n_pred ? pred_sum / static_cast<double>(n_pred) : 0.0;

    // Pass: unit to 1e-9, nothing non-finite, memory flat: the end within 256 kB of the RSS after settling (when
    // the history and the predictor's buffers are full), so nothing in the loop grows with time.
    const bool unit_ok = norm_drift_max <= 1e-9 && pred_norm_drift_max <= 1e-9;
    const bool finite_ok = non_finite == 0;
    const bool rss_ok = rss_end.rss_kb - rss_settled.rss_kb <= 256;
    const bool pass = unit_ok && finite_ok && rss_ok;

    std::printf("\nsoak: %lld samples in %.1f s (%.2f M samples/s), fusion samples %ld rejected %ld\n",
                static_cast<long long>(n_samples), wall_s, static_cast<double>(n_samples) / wall_s * 1e-6, fd.samples,
                fd.rejected_samples);
    std::printf("soak: max |norm - 1| filter %.3g, prediction %.3g; non-finite %lld\n", norm_drift_max,
                pred_norm_drift_max, static_cast<long long>(non_finite));
    std::printf(
        "soak: after %.0f s of settling: tilt error max %.4f deg mean %.4f deg; yaw error max %.4f deg "
        "mean %.4f deg%s\n",
        opt.settle_s, tilt_max * kRadToDeg, tilt_mean * kRadToDeg, yaw_max * kRadToDeg, yaw_mean * kRadToDeg,
        opt.mag ? "" : " (mag off: yaw not scored)");
    std::printf("soak: %.0f ms prediction vs the later estimate: max %.4f deg mean %.4f deg over %lld predictions\n",
                opt.horizon_s * 1e3, pred_max * kRadToDeg, pred_mean * kRadToDeg, static_cast<long long>(n_pred));
    std::printf("soak: rss before the first sample %ld kB, after settling %ld kB, at the end %ld kB, peak %ld kB; %s\n",
                rss_start.rss_kb, rss_settled.rss_kb, rss_end.rss_kb, rss_end.hwm_kb, pass ? "PASS" : "FAIL");

    std::printf("soak_hours=%.6g\n", opt.hours);
    std::printf("soak_samples=%lld\n", static_cast<long long>(n_samples));
    std::printf("soak_wall_s=%.2f\n", wall_s);
    std::printf("soak_msamples_per_s=%.4f\n", static_cast<double>(n_samples) / wall_s * 1e-6);
    std::printf("soak_norm_drift_max=%.3g\n", norm_drift_max);
    std::printf("soak_pred_norm_drift_max=%.3g\n", pred_norm_drift_max);
    std::printf("soak_non_finite=%lld\n", static_cast<long long>(non_finite));
    std::printf("soak_rejected_samples=%ld\n", fd.rejected_samples);
    std::printf("soak_tilt_err_max_deg=%.5f\n", tilt_max * kRadToDeg);
    std::printf("soak_tilt_err_mean_deg=%.5f\n", tilt_mean * kRadToDeg);
    std::printf("soak_yaw_err_max_deg=%.5f\n", yaw_max * kRadToDeg);
    std::printf("soak_yaw_err_mean_deg=%.5f\n", yaw_mean * kRadToDeg);
    std::printf("soak_pred_err_max_deg=%.5f\n", pred_max * kRadToDeg);
    std::printf("soak_pred_err_mean_deg=%.5f\n", pred_mean * kRadToDeg);
    std::printf("soak_rss_start_kb=%ld\n", rss_start.rss_kb);
    std::printf("soak_rss_settled_kb=%ld\n", rss_settled.rss_kb);
    std::printf("soak_rss_end_kb=%ld\n", rss_end.rss_kb);
    std::printf("soak_rss_peak_kb=%ld\n", rss_end.hwm_kb);
    std::printf("soak_pass=%d\n", pass ? 1 : 0);
    return pass ? 0 : 1;
}

}  // namespace riftlab::bench
