#pragma once
/// \file thrust_follower.hpp
/// How a robot follows a piecewise-linear thrust profile with its engine fixed along body +z:
/// the command of each instant (magnitude, direction, and the feed-forward body rate that
/// turns the axis as the direction turns) for the PD attitude loop of eq. 1. While the engine
/// is off the body holds the direction of the last burn, or turns to where the next burn will
/// point when one follows a coast (a braking burn needs its direction on arrival). Shared by
/// the replay of one hop (hop_replay.hpp) and the simulation of a whole climb.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/dynamics/robot_model.hpp"
#include "cliffhop/dynamics/robot_state.hpp"

namespace cliffhop::dynamics {

/// One node of a thrust profile.
struct ThrustNode {
  double t{0.0};                                      ///< time since take-off [s]
  Eigen::Vector3d thrust_W{Eigen::Vector3d::Zero()};  ///< thrust vector [N]
};

/// Commands along a thrust profile, linear between nodes. The profile has kinks at its nodes:
/// integrate interval by interval (\ref interval), evaluating the command of that interval.
class ThrustFollower {
 public:
  /// Follow \p nodes (times non-decreasing) with the attitude law \p mode.
  explicit ThrustFollower(std::vector<ThrustNode> nodes,
                          AttitudeMode mode = AttitudeMode::kTrackBoth);

  /// Nodes of the profile.
  [[nodiscard]] const std::vector<ThrustNode>& nodes() const noexcept { return nodes_; }
  /// Intervals: nodes - 1 (0 for fewer than two nodes).
  [[nodiscard]] std::size_t intervals() const noexcept {
    return nodes_.size() < 2 ? 0 : nodes_.size() - 1;
  }
  /// End of the profile [s].
  [[nodiscard]] double duration() const noexcept { return nodes_.empty() ? 0.0 : nodes_.back().t; }
  /// Direction of the first non-zero thrust (+z if none): the robot turns to it before take-off.
  [[nodiscard]] const Eigen::Vector3d& initialAxis() const noexcept { return axis0_; }
  /// The interval holding \p t [s]: k with node k at or before t and node k + 1 after it
  /// (clamped to the first and last interval).
  [[nodiscard]] std::size_t interval(double t) const;
  /// Thrust of interval \p k at \p t [N] (t clamped to the interval).
  [[nodiscard]] Eigen::Vector3d thrust(std::size_t k, double t) const;
  /// The command at \p t [s] in interval \p k for a robot in state \p s.
  [[nodiscard]] RobotCommand command(std::size_t k, double t, const RobotState& s) const;

 private:
  std::vector<ThrustNode> nodes_;
  AttitudeMode mode_;
  Eigen::Vector3d axis0_{Eigen::Vector3d::UnitZ()};
  std::vector<Eigen::Vector3d> hold_axis_;  // per interval: the axis held while the engine is off
};

}  // namespace cliffhop::dynamics
