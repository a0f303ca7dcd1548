// Magnetometer calibration wizard (paper sec. 6): the user turns the head around while samples are collected; the
// wizard shows how much of the sphere of directions has been covered and, once there are enough, the ellipsoid fit
// (hard and soft iron, tracker/calibration) and its residual; the user accepts or discards it. Pure (no ImGui): the
// panel draws it, and `riftlab calibrate` uses it without a UI.
// Units: the magnetometer's own (gauss on the DK1).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "app/config/config.hpp"

namespace riftlab::app::ui {

struct MagFitResult {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();      // hard iron: centre of the ellipsoid
    Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  // soft iron: corrected = matrix * (raw - offset)
    double field_norm = 0.0;                               // radius of the corrected sphere
    double residual = 0.0;                                 // RMS of |corrected| - field_norm
    double relative_residual = 0.0;                        // residual / field_norm
};

class MagWizard {
public:
    enum class Phase { kIdle, kCollecting, kFitted };

    static constexpr int kAzimuthBins = 8;    // 45 deg each
    static constexpr int kElevationBins = 4;  // 45 deg each, -90..90
    static constexpr std::size_t kMinSamples = 200;
    static constexpr std::size_t kMaxSamples = 20000;  // older samples are thinned beyond this

    void start();
    void discard();                              // back to idle, samples dropped
    void addSample(const Eigen::Vector3d& mag);  // ignored unless collecting; non-finite samples are counted
    // Fits once enough samples and coverage are there; returns the reason when it cannot.
    std::optional<std::string> fit();
    // Stores the accepted fit in the config's mag_calibration section and returns to idle.
    bool accept(AppConfig& config);

    Phase phase() const { return phase_; }
    std::size_t samples() const { return samples_.size(); }
    long rejected() const { return rejected_; }
    // Fraction of the 8 x 4 direction bins (seen from the centre of the samples' bounding box) that hold a sample.
    double coverage() const;
    const std::optional<MagFitResult>& result() const { return result_; }
    double minCoverage() const { return 0.6; }

private:
    Phase phase_ = Phase::kIdle;
    std::vector<Eigen::Vector3d> samples_;
    std::optional<MagFitResult> result_;
    long rejected_ = 0;
    std::size_t thin_counter_ = 0;
};

}  // namespace riftlab::app::ui
