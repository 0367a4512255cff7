#pragma once
/// \file hop_request.hpp
/// What a hop must do: from one grip to another on the wall, with the robot it has, under the
/// body's gravity, within the limits its spines and wheels set.

#include <algorithm>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/core/signed_distance.hpp"
#include "cliffhop/dynamics/gravity.hpp"
#include "cliffhop/dynamics/robot_params.hpp"

namespace cliffhop::hop {

/// The constraints a hop's ends and arc must meet.
struct HopLimits {
  double touchdown_speed_max{1.0};  ///< fastest arrival the spines survive [m/s]
  /// Slowest downward speed at touchdown [m/s]; at most half of touchdown_speed_max counts (see
  /// \ref descentSpeedMin). The spines engage only under a downward drag, so a hop arrives past
  /// the apex of its arc. Asking for a little more than "at or past the apex" also keeps the
  /// straight-up optimum, which would touch down exactly at its apex, off a degenerate bound on
  /// which Ipopt converges only linearly; 1 mm/s costs 0.13 um more rise (0.27 ms more flight)
  /// on Mars.
  double descent_speed_min{0.001};
  /// Extra clearance of the sphere's surface from the terrain in mid-flight [m]; it tapers to
  /// zero at both ends, where the robot touches the wall.
  double clearance_margin{0.0};
  /// How far the sphere may overlap the terrain's model near its ends [m]: this much at
  /// take-off and touchdown, (1 - 4s(1-s))^2 of it at fraction s of the hop, none in
  /// mid-flight. For a hop that starts where the robot happens to be (a correction, a
  /// recovery), which may overlap the rock's model: without it the hop must first work the
  /// sphere out of the rock from rest, a long and dear hop where Ipopt finds one at all.
  double contact_allowance{0.0};
  /// Constrain the direction of arrival: the angle between the arrival velocity and the wall
  /// must lie in [approach_min_deg, approach_max_deg] (spine engagement; off when empty).
  std::optional<double> approach_min_deg{};
  std::optional<double> approach_max_deg{};
  double flight_time_min{0.05};   ///< shortest hop considered [s]
  double flight_time_max{600.0};  ///< longest hop considered [s]

  /// Least distance of the sphere's centre from the terrain at fraction \p s of the hop
  /// (0 take-off, 1 touchdown) for a sphere of \p radius [m]: the radius, plus the margin
  /// (tapered to zero at the ends), less the contact allowance (tapered to zero mid-flight).
  [[nodiscard]] double clearanceRequired(double s, double radius) const {
    const double bump = 4.0 * s * (1.0 - s);
    return radius + clearance_margin * bump - contact_allowance * (1.0 - bump) * (1.0 - bump);
  }

  /// The downward speed at touchdown that is required [m/s].
  [[nodiscard]] double descentSpeedMin() const {
    return std::max(0.0, std::min(descent_speed_min, 0.5 * touchdown_speed_max));
  }
};

/// A tether that must stay slack through a hop: the robot's centre stays within \ref length_m
/// of \ref anchor_W, the centre of a gripping robot it is tied to, or a point where the hub can
/// stay tied to every gripping robot on its tethers. On a body of weak gravity the
/// least-propellant hop over rough rock loops metres off its chord, for a minute or more; bound
/// by its tethers it flies nearer the chord and pays for it in propellant.
struct TetherReach {
  Eigen::Vector3d anchor_W{Eigen::Vector3d::Zero()};  ///< the tether's far end [m]
  double length_m{0.0};                               ///< how far the centre may go from it [m]
};

/// One hop from \ref start_W to \ref target_W (robot centres, wall frame: x along the wall,
/// y out of it, z up). The robot is at rest at the start and must arrive past the apex of its
/// arc (falling at HopLimits::descentSpeedMin() at least), since the spines engage only under a
/// downward drag.
struct HopRequest {
  Eigen::Vector3d start_W{Eigen::Vector3d::Zero()};   ///< robot centre at take-off [m]
  Eigen::Vector3d target_W{Eigen::Vector3d::Zero()};  ///< robot centre at touchdown [m]
  double mass{0.0};                                   ///< mass at take-off [kg]; 0 means robot.mass
  dynamics::RobotParams robot{};
  dynamics::GravityField gravity{dynamics::GravityField::uniform(3.71)};
  HopLimits limits{};
  /// Signed distance to the terrain, for the clearance of the arc; empty means a flat vertical
  /// wall, the plane y = 0.
  std::optional<SignedDistance> terrain{};
  /// Tethers that must stay slack: at every interior node of the collocation and every
  /// clearance sample of the shooting. Empty: the robot flies free.
  std::vector<TetherReach> reach{};

  /// Take-off mass [kg].
  [[nodiscard]] double takeoffMass() const { return mass > 0.0 ? mass : robot.mass; }
};

}  // namespace cliffhop::hop
