// Catch2 matchers for rotations: quaternions compared by the angle between them (q and -q are one rotation).
#pragma once

#include <catch2/catch.hpp>
#include <sstream>

#include "tracker/math.hpp"
#include "tracker/units.hpp"

namespace riftlab::test {

class IsNearRotationMatcher : public Catch::MatcherBase<Eigen::Quaterniond> {
public:
    IsNearRotationMatcher(const Eigen::Quaterniond& expected, double tolerance_rad)
        : expected_(expected), tolerance_rad_(tolerance_rad) {}
    bool match(const Eigen::Quaterniond& q) const override {
        return tracker::angleBetween(q, expected_) <= tolerance_rad_;
    }
    std::string describe() const override {
        std::ostringstream os;
        os << "is within " << tolerance_rad_ * kRadToDeg << " deg of (w " << expected_.w() << ", x " << expected_.x()
           << ", y " << expected_.y() << ", z " << expected_.z() << ")";
        return os.str();
    }

private:
    Eigen::Quaterniond expected_;
    double tolerance_rad_;
};

inline IsNearRotationMatcher IsNearRotation(const Eigen::Quaterniond& expected, double tolerance_rad) {
    return {expected, tolerance_rad};
}

}  // namespace riftlab::test
