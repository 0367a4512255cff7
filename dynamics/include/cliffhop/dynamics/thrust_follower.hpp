#pragma once
/// \file thrust_follower.hpp
/// How a robot follows a piecewise-linear thrust profile with its engine fixed along body +z:
/// the command of each instant (magnitude, direction, and the feed-forward body rate that
/// turns the axis as the direction turns) for the PD attitude loop of eq. 1, open-loop or
/// guided to the landing point (landing_guidance.hpp). While the engine
/// is off the body holds the direction of the last burn, or, in a coast before another burn,
/// turns to where that burn will point, from rest to rest over the coast (a smoothstep of the
/// angle; a braking burn needs its direction on arrival). Shared by
/// the replay of one hop (hop_replay.hpp) and the simulation of a whole climb.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/dynamics/landing_guidance.hpp"
#include "cliffhop/dynamics/robot_model.hpp"
#include "cliffhop/dynamics/robot_state.hpp"
#include "cliffhop/dynamics/thrust_node.hpp"

namespace cliffhop::dynamics {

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
  /// Where a robot at \p s points its thrust axis at take-off: the first command's direction
  /// (with guidance, corrected for where it actually grips), else \ref initialAxis.
  [[nodiscard]] Eigen::Vector3d takeOffAxis(const RobotState& s) const;
  /// The interval holding \p t [s]: k with node k at or before t and node k + 1 after it
  /// (clamped to the first and last interval).
  [[nodiscard]] std::size_t interval(double t) const;
  /// Thrust of interval \p k at \p t [N] (t clamped to the interval).
  [[nodiscard]] Eigen::Vector3d thrust(std::size_t k, double t) const;
  /// The command at \p t [s] in interval \p k for a robot in state \p s: the profile's, or
  /// with guidance (\ref guide) the profile's corrected by feedback on \p s.
  [[nodiscard]] RobotCommand command(std::size_t k, double t, const RobotState& s) const;
  /// Fly the profile closed-loop to its landing point (landing_guidance.hpp).
  void guide(LandingGuidance guidance) { guidance_.emplace(std::move(guidance)); }
  /// The guidance, or null when the profile is flown open-loop.
  [[nodiscard]] const LandingGuidance* guidance() const {
    return guidance_ ? &*guidance_ : nullptr;
  }

 private:
  std::vector<ThrustNode> nodes_;
  AttitudeMode mode_;
  Eigen::Vector3d axis0_{Eigen::Vector3d::UnitZ()};
  // Per interval, the axis while the engine is off: turning from `from` to `to` over [t0, t1]
  // (a coast between two burns), else held at `to`.
  struct Hold {
    Eigen::Vector3d from, to;
    double t0, t1;
  };
  std::vector<Hold> hold_;
  std::optional<LandingGuidance> guidance_;
};

}  // namespace cliffhop::dynamics
