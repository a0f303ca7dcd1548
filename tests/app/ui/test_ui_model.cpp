// The UI's pure parts: scrolling plot series and the magnetometer calibration wizard (coverage, fit, accept).
#include <catch2/catch.hpp>
#include <cmath>

#include "app/ui/mag_wizard.hpp"
#include "app/ui/plot_series.hpp"
#include "tracker/math.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::app;
using namespace riftlab::app::ui;

TEST_CASE("plot series keeps the last window, rejects NaN, resamples", "[app][ui]") {
    PlotSeries s("speed", "deg/s", 1.0);
    for (int i = 0; i <= 300; ++i) s.add(i * 0.01, i);  // 3 s at 100 Hz, value = index
    // Only t >= 2.0 s survive: indices 200..300.
    CHECK(s.size() == 101);
    const SeriesStats st = s.stats();
    CHECK(st.min == 200.0);
    CHECK(st.max == 300.0);
    CHECK(st.last == 300.0);
    CHECK(st.mean == Approx(250.0));
    s.add(3.01, std::nan(""));
    CHECK(s.rejected() == 1);
    CHECK(s.size() == 101);
    const std::vector<float> r = s.resampled(11);
    REQUIRE(r.size() == 11);
    CHECK(r.front() == 200.0f);
    CHECK(r.back() == 300.0f);
    CHECK(r[5] == 250.0f);  // t = 2.5 s
    s.add(0.5, 1.0);        // time went back (a new replay): start over
    CHECK(s.size() == 1);
}

namespace {

// Raw field of a sensor with hard and soft iron, for a unit direction d: raw = A^-1 * (r * d) + offset.
Eigen::Vector3d rawField(const Eigen::Vector3d& d, const Eigen::Matrix3d& a_inv, const Eigen::Vector3d& offset) {
    return a_inv * (0.45 * d) + offset;
}

}  // namespace

TEST_CASE("mag wizard: coverage grows with directions, fit recovers hard and soft iron, accept stores it",
          "[app][ui][calibration]") {
    const Eigen::Vector3d offset(0.12, -0.05, 0.2);
    Eigen::Matrix3d a_inv;
    a_inv << 1.1, 0.05, 0.0, 0.05, 0.9, 0.02, 0.0, 0.02, 1.05;
    MagWizard w;
    w.addSample(offset);  // not collecting: ignored
    CHECK(w.samples() == 0);
    w.start();
    // Turning only about the vertical axis covers one elevation band: too little.
    for (int i = 0; i < 400; ++i) {
        const double az = 2.0 * kPi * i / 400.0;
        w.addSample(rawField(Eigen::Vector3d(std::cos(az), 0.0, std::sin(az)), a_inv, offset));
    }
    const double band = w.coverage();
    CHECK(band < w.minCoverage());
    CHECK(w.fit().has_value());  // refused: coverage too low
    CHECK(w.phase() == MagWizard::Phase::kCollecting);
    // A spiral over the whole sphere.
    for (int i = 0; i < 2000; ++i) {
        const double z = -1.0 + 2.0 * (i + 0.5) / 2000.0;
        const double az = i * 2.399963;  // golden angle
        const double rho = std::sqrt(1.0 - z * z);
        w.addSample(rawField(Eigen::Vector3d(rho * std::cos(az), z, rho * std::sin(az)), a_inv, offset));
    }
    w.addSample(Eigen::Vector3d(std::nan(""), 0, 0));
    CHECK(w.rejected() == 1);
    CHECK(w.coverage() > 0.95);
    const auto why = w.fit();
    INFO((why ? *why : std::string()));
    REQUIRE_FALSE(why.has_value());
    REQUIRE(w.phase() == MagWizard::Phase::kFitted);
    const MagFitResult& r = *w.result();
    CHECK((r.offset - offset).norm() < 0.01 * offset.norm() + 1e-3);
    CHECK(r.relative_residual < 0.01);
    // The corrected field is a sphere: the fitted matrix times A^-1 is a scaled rotation (here about identity).
    const Eigen::Matrix3d m = r.matrix * a_inv;
    const Eigen::Matrix3d mmt = m * m.transpose();
    CHECK((mmt / mmt.trace() * 3.0 - Eigen::Matrix3d::Identity()).norm() < 0.02);

    AppConfig config;
    REQUIRE(w.accept(config));
    CHECK(config.mag_calibration.valid);
    CHECK(config.mag_calibration.offset[0] == Approx(r.offset.x()));
    CHECK(config.mag_calibration.matrix[4] == Approx(r.matrix(1, 1)));
    CHECK(w.phase() == MagWizard::Phase::kIdle);
    CHECK_FALSE(w.accept(config));  // nothing left to accept
}
