// Unit constants. riftlab is SI by default (m, s, rad, rad/s, m/s^2); other units are in the names.
#pragma once

#include <numbers>

namespace riftlab {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kStandardGravity = 9.80665;  // m/s^2, the DK1 firmware's g
inline constexpr double kGaussToMicrotesla = 100.0;

}  // namespace riftlab
