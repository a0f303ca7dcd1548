// Savitzky-Golay coefficients against the published tables (Savitzky & Golay 1964; Gorry 1990 for end points).
#include <catch2/catch.hpp>

#include "tracker/predict/savitzky_golay.hpp"

using riftlab::tracker::savitzkyGolayCoefficients;

namespace {
void checkTable(const std::vector<double>& got, const std::vector<double>& num, double den) {
    REQUIRE(got.size() == num.size());
    for (std::size_t i = 0; i < num.size(); ++i) CHECK(got[i] == Approx(num[i] / den).margin(1e-12));
}
}  // namespace

TEST_CASE("SG centred smoothing matches the classic tables", "[predict][sg]") {
    checkTable(*savitzkyGolayCoefficients(5, 2, 0, 2.0), {-3, 12, 17, 12, -3}, 35.0);
    checkTable(*savitzkyGolayCoefficients(7, 2, 0, 3.0), {-2, 3, 6, 7, 6, 3, -2}, 21.0);
    checkTable(*savitzkyGolayCoefficients(9, 2, 0, 4.0), {-21, 14, 39, 54, 59, 54, 39, 14, -21}, 231.0);
    // Cubic gives the same smoothing weights as quadratic for the centre point (odd terms vanish).
    checkTable(*savitzkyGolayCoefficients(7, 3, 0, 3.0), {-2, 3, 6, 7, 6, 3, -2}, 21.0);
}

TEST_CASE("SG centred derivatives match the classic tables", "[predict][sg]") {
    checkTable(*savitzkyGolayCoefficients(5, 2, 1, 2.0), {-2, -1, 0, 1, 2}, 10.0);
    checkTable(*savitzkyGolayCoefficients(7, 2, 1, 3.0), {-3, -2, -1, 0, 1, 2, 3}, 28.0);
    checkTable(*savitzkyGolayCoefficients(5, 3, 1, 2.0), {1, -8, 0, 8, -1}, 12.0);
    checkTable(*savitzkyGolayCoefficients(5, 2, 2, 2.0), {2, -1, -2, -1, 2}, 7.0);
}

TEST_CASE("SG causal end point (prediction filter) matches Gorry's tables", "[predict][sg]") {
    // 5-point quadratic evaluated at the newest sample: smoothing and first derivative.
    checkTable(*savitzkyGolayCoefficients(5, 2, 0, 4.0), {3, -5, -3, 9, 31}, 35.0);
    checkTable(*savitzkyGolayCoefficients(5, 2, 1, 4.0), {26, -27, -40, -13, 54}, 70.0);
    // Linear fit end point: 3-point (-1, 2, 5)/6 and its slope (-1, 0, 1)/2.
    checkTable(*savitzkyGolayCoefficients(3, 1, 0, 2.0), {-1, 2, 5}, 6.0);
    checkTable(*savitzkyGolayCoefficients(3, 1, 1, 2.0), {-1, 0, 1}, 2.0);
    // Window 1, order 0: the raw sample.
    checkTable(*savitzkyGolayCoefficients(1, 0, 0, 0.0), {1}, 1.0);
}

TEST_CASE("SG fits reproduce polynomials of their order exactly", "[predict][sg]") {
    const auto c = *savitzkyGolayCoefficients(12, 3, 1, 11.0);
    // y = 2 - x + 0.5 x^2 - 0.1 x^3, derivative at x = 11: -1 + 11 - 0.3 * 121.
    double d = 0.0;
    for (int i = 0; i < 12; ++i) d += c[static_cast<std::size_t>(i)] * (2 - i + 0.5 * i * i - 0.1 * i * i * i);
    CHECK(d == Approx(-1.0 + 11.0 - 0.3 * 121.0).epsilon(1e-9));
}

TEST_CASE("SG rejects impossible settings", "[predict][sg]") {
    CHECK_FALSE(savitzkyGolayCoefficients(3, 3, 0, 2.0).ok());
    CHECK_FALSE(savitzkyGolayCoefficients(5, 2, 3, 4.0).ok());
    CHECK_FALSE(savitzkyGolayCoefficients(0, 0, 0, 0.0).ok());
    CHECK_FALSE(savitzkyGolayCoefficients(5, -1, 0, 4.0).ok());
}
