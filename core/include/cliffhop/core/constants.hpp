#pragma once
/// \file constants.hpp
/// Physical constants used across modules.

namespace cliffhop {

/// Standard gravity, the g0 of specific impulse [m/s^2].
inline constexpr double kStandardGravity = 9.80665;
/// pi.
inline constexpr double kPi = 3.14159265358979323846;
/// Degrees to radians.
inline constexpr double kDegToRad = kPi / 180.0;

}  // namespace cliffhop
