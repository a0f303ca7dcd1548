// Device-to-host clock filter: drift and offset recovered under USB jitter and long scheduling delays.
#include <catch2/catch.hpp>
#include <random>

#include "tracker/dk1/clock_filter.hpp"

using riftlab::tracker::dk1::DeviceClockFilter;

TEST_CASE("the clock filter follows drift and ignores positive jitter", "[device][clock]") {
    const double drift = 80e-6;    // the device crystal runs 80 ppm slow against the host
    const double offset = 12.345;  // s
    const double min_latency = 0.0004;
    std::mt19937_64 rng(7);
    std::exponential_distribution<double> jitter(1.0 / 0.0002);  // mean 0.2 ms
    std::uniform_real_distribution<double> u(0.0, 1.0);
    DeviceClockFilter f;
    double worst_late = 0.0;
    for (int i = 1; i <= 30000; ++i) {  // 30 s of 1 kHz reports
        const double t_dev = i * 1e-3;
        double host = t_dev * (1.0 + drift) + offset + min_latency + jitter(rng);
        if (u(rng) < 0.02) host += 0.005;  // a scheduling hiccup
        f.addObservation(t_dev, host);
        if (i > 15000) {
            const double truth = t_dev * (1.0 + drift) + offset + min_latency;
            worst_late = std::max(worst_late, std::abs(f.hostTime(t_dev) - truth));
        }
    }
    CHECK(worst_late < 5e-5);  // 0.05 ms after 15 s
    CHECK(f.state().drift == Approx(drift).margin(5e-6));
    CHECK(f.state().windows_used == 20);
}

TEST_CASE("the clock filter has no estimate before its first observation", "[device][clock]") {
    DeviceClockFilter f;
    CHECK(std::isnan(f.hostTime(1.0)));
    f.addObservation(1.0, 3.5);
    CHECK(f.hostTime(1.0) == Approx(3.5));
    f.addObservation(1.001, 3.5013);  // later arrival with more delay: the minimum stays
    CHECK(f.hostTime(1.001) == Approx(3.501));
}
