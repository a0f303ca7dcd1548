#include "app/ui/mag_wizard.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "tracker/calibration/mag_calibration.hpp"
#include "tracker/units.hpp"

namespace riftlab::app::ui {

void MagWizard::start() {
    samples_.clear();
    result_.reset();
    rejected_ = 0;
    thin_counter_ = 0;
    phase_ = Phase::kCollecting;
}

void MagWizard::discard() {
    samples_.clear();
    result_.reset();
    phase_ = Phase::kIdle;
}

void MagWizard::addSample(const Eigen::Vector3d& mag) {
    if (phase_ != Phase::kCollecting) return;
    if (!mag.allFinite() || mag.squaredNorm() == 0.0) {
        ++rejected_;
        return;
    }
    if (samples_.size() >= kMaxSamples) {
        // Keep the memory bounded on long sessions: replace every other old sample in turn.
        samples_[thin_counter_ % kMaxSamples] = mag;
        thin_counter_ += 2;
        return;
    }
    samples_.push_back(mag);
}

double MagWizard::coverage() const {
    if (samples_.size() < 2) return 0.0;
    Eigen::Vector3d lo = samples_[0], hi = samples_[0];
    for (const Eigen::Vector3d& m : samples_) {
        lo = lo.cwiseMin(m);
        hi = hi.cwiseMax(m);
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    std::array<bool, kAzimuthBins * kElevationBins> hit{};
    for (const Eigen::Vector3d& m : samples_) {
        const Eigen::Vector3d d = m - centre;
        const double n = d.norm();
        if (n <= 0.0) continue;
        const double az = std::atan2(d.z(), d.x()) + kPi;                           // [0, 2pi]
        const double el = std::asin(std::clamp(d.y() / n, -1.0, 1.0)) + 0.5 * kPi;  // [0, pi]
        const int ia = std::min(kAzimuthBins - 1, static_cast<int>(az / (2.0 * kPi) * kAzimuthBins));
        const int ie = std::min(kElevationBins - 1, static_cast<int>(el / kPi * kElevationBins));
        hit[static_cast<std::size_t>(ie * kAzimuthBins + ia)] = true;
    }
    return static_cast<double>(std::count(hit.begin(), hit.end(), true)) / static_cast<double>(hit.size());
}

std::optional<std::string> MagWizard::fit() {
    if (phase_ == Phase::kIdle) return std::string("not collecting: press Start first");
    if (samples_.size() < kMinSamples) {
        return "only " + std::to_string(samples_.size()) + " samples, need " + std::to_string(kMinSamples);
    }
    const double cov = coverage();
    if (cov < minCoverage()) {
        return "coverage " + std::to_string(static_cast<int>(100.0 * cov)) + "% is below " +
               std::to_string(static_cast<int>(100.0 * minCoverage())) + "%: keep turning the head";
    }
    Expected<tracker::calibration::EllipsoidFitResult> r = tracker::calibration::fitEllipsoid(samples_);
    if (!r) return r.error().message;
    MagFitResult out;
    out.offset = r->calibration.hard_iron;
    out.matrix = r->calibration.soft_iron;
    out.field_norm = r->radius;
    out.relative_residual = r->rms_residual_rel;
    out.residual = r->rms_residual_rel * r->radius;
    result_ = out;
    phase_ = Phase::kFitted;
    return std::nullopt;
}

bool MagWizard::accept(AppConfig& config) {
    if (phase_ != Phase::kFitted || !result_) return false;
    auto& c = config.mag_calibration;
    c.valid = true;
    c.offset = {result_->offset.x(), result_->offset.y(), result_->offset.z()};
    c.matrix.assign(9, 0.0);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) c.matrix[static_cast<std::size_t>(3 * i + j)] = result_->matrix(i, j);
    }
    c.residual = result_->residual;
    discard();
    return true;
}

}  // namespace riftlab::app::ui
