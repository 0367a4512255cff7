#pragma once
/// \file landing_guidance.hpp
/// Closed-loop guidance of a hop to its landing point. An optimised thrust profile flown
/// open-loop lands where it was aimed only if the robot starts exactly where the profile was
/// solved from and points its engine exactly where the profile says. Neither holds in a climb:
/// the PD attitude loop lags a thrust direction that turns during the burn (0.5-2 deg on
/// terrain-shaped profiles), a braking burn after a short coast starts before the body has
/// turned to it, tethers pull, and each robot grips where its last hop actually landed, so
/// open-loop misses add up hop after hop.
///
/// The guidance flies the profile as the nominal and corrects it by feedback on the robot's
/// state (position, velocity, mass, which a real robot estimates; here they are exact). Its
/// measure is the zero-effort miss: where the robot lands, at the profile's end t_f, if it
/// flies the rest of the nominal profile from its present state, minus the target,
///
///     ZEM(t) = (p_nom(t_f) - target) + (p - p_nom(t)) + (v - v_nom(t)) (t_f - t),
///
/// linear in the deviation from the nominal trajectory p_nom (the profile integrated as a
/// point mass from where it was solved from). A constant extra acceleration da over the
/// burning part of [t, t_f] moves the landing by da G(t), G(t) = integral over the burning
/// time s in [t, t_f] of (t_f - s) ds [s^2]; the guidance commands the da that cancels the
/// miss, da = -ZEM / G, re-evaluated at every instant, as extra thrust m da on top of the
/// nominal (at most GuidanceOptions::authority of it, and T_max in all). In a coast, where the
/// body is not to be turned, it can only push along the body's axis: there it commands the
/// part of m da along that axis, if positive, with G(t) = (t_f - t)^2 / 2 (the rest of the
/// flight), at most authority T_max, and not in the last GuidanceOptions::coast_cutoff of the
/// flight. A burn that comes out short (a robot that gripped below its planned site, a full-
/// thrust burn that cannot push harder) is so made up by a sustained low thrust.

#include <vector>

#include <Eigen/Core>

#include "cliffhop/dynamics/robot_model.hpp"
#include "cliffhop/dynamics/robot_state.hpp"
#include "cliffhop/dynamics/thrust_node.hpp"

namespace cliffhop::dynamics {

/// Options of the landing guidance.
struct GuidanceOptions {
  /// Largest correction, as a fraction of the nominal thrust of the instant [-]: 0.25 turns
  /// the thrust by at most 14 deg.
  double authority{0.25};
  int substeps{8};           ///< RK4 steps per interval of the profile for the nominal trajectory
  double coast_cutoff{0.1};  ///< no correction in a coast this close to the landing [s]
};

/// The nominal trajectory of one profile and the feedback law above.
class LandingGuidance {
 public:
  /// Guide the profile \p nodes (times non-decreasing, from take-off) of a robot of \p model
  /// from \p start_W [m] at rest with mass \p mass0 [kg] to \p target_W [m].
  LandingGuidance(const RobotModel& model, const std::vector<ThrustNode>& nodes,
                  const Eigen::Vector3d& start_W, double mass0, const Eigen::Vector3d& target_W,
                  GuidanceOptions options = {});

  /// Where the robot at \p s lands at the profile's end if it flies the rest of the nominal
  /// profile from time \p t [s], minus the target: the zero-effort miss [m].
  [[nodiscard]] Eigen::Vector3d miss(double t, const RobotState& s) const;
  /// The thrust vector to command at \p t [s] for a robot at \p s whose nominal thrust is
  /// \p nominal_W [N].
  [[nodiscard]] Eigen::Vector3d thrust(double t, const Eigen::Vector3d& nominal_W,
                                       const RobotState& s) const;
  /// The thrust to command along the body axis \p axis_W (unit) at \p t [s] in a coast, for a
  /// robot at \p s [N] (0 when it needs none that way).
  [[nodiscard]] double coastThrust(double t, const Eigen::Vector3d& axis_W,
                                   const RobotState& s) const;
  /// Nominal position [m] and velocity [m/s] at \p t [s] (clamped to the profile).
  [[nodiscard]] Eigen::Vector3d position(double t) const;
  [[nodiscard]] Eigen::Vector3d velocity(double t) const;
  /// Where the nominal trajectory ends [m].
  [[nodiscard]] const Eigen::Vector3d& nominalLanding() const { return samples_.back().p; }
  /// G(t) above [s^2].
  [[nodiscard]] double lever(double t) const;

 private:
  struct Sample {
    double t;
    Eigen::Vector3d p, v, a;
  };
  struct Burn {
    double ta, tb;
  };
  [[nodiscard]] std::size_t sampleAt(double t) const;
  // Cubic Hermite between the samples around t: the position (from p, v) or the velocity
  // (from v, a).
  [[nodiscard]] Eigen::Vector3d interpolate(double t, bool velocity) const;

  std::vector<Sample> samples_;
  std::vector<Burn> burns_;
  Eigen::Vector3d target_W_;
  double t_f_{0.0};
  double thrust_max_{0.0};
  GuidanceOptions o_;
};

}  // namespace cliffhop::dynamics
