#pragma once
/// \file robot_mask.hpp
/// A set of the formation's robots as bits, and the few operations on it.

#include <cstdint>

namespace cliffhop::formation {

/// A set of robots, one bit per robot: bit r set for robot r + 1 (robot r in 0-based order).
/// The stance checks (robots hopping), the statics (robots anchored) and the Monte Carlo
/// (robots failing to grip) all use it.
using RobotMask = std::uint32_t;

/// The mask of robot \p r (0-based) alone.
[[nodiscard]] constexpr RobotMask robotBit(int r) noexcept { return RobotMask{1} << r; }

/// The mask of all \p robots robots.
[[nodiscard]] constexpr RobotMask allRobots(int robots) noexcept {
  return static_cast<RobotMask>((std::uint64_t{1} << robots) - 1U);
}

/// The mask of robots \p first to \p last - 1 (0-based; empty when last <= first).
[[nodiscard]] constexpr RobotMask robotRange(int first, int last) noexcept {
  return last <= first ? RobotMask{0} : allRobots(last) & ~allRobots(first);
}

/// Whether robot \p r (0-based) is in \p mask.
[[nodiscard]] constexpr bool contains(RobotMask mask, int r) noexcept {
  return ((mask >> r) & 1U) != 0U;
}

}  // namespace cliffhop::formation
