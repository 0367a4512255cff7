#pragma once
/// \file hop_replay.hpp
/// Proof of a hop by simulation: the optimised thrust profile replayed in the 6-DOF model,
/// with the engine fixed along body +z and the PD attitude loop of eq. 1 (through the reaction
/// wheels and their limits) steering the body to the commanded thrust direction. What the
/// optimiser assumed (thrust pointing where it says, instantly) meets what the robot can do.

#include <optional>
#include <vector>

#include "cliffhop/dynamics/integrator_options.hpp"
#include "cliffhop/dynamics/landing_guidance.hpp"
#include "cliffhop/dynamics/robot_model.hpp"
#include "cliffhop/hop/hop_request.hpp"
#include "cliffhop/hop/hop_solution.hpp"

namespace cliffhop::hop {

/// Options of a replay.
struct ReplayOptions {
  dynamics::DopriOptions integrator{};  ///< tolerances of the adaptive integrator
  double sample_interval{0.01};         ///< spacing of the recorded samples [s]; 0 records none
  dynamics::AttitudeMode mode{
      dynamics::AttitudeMode::kTrackBoth};  ///< attitude law (eq. 1's modes)
  /// Fly closed-loop to the target (landing_guidance.hpp) instead of open-loop.
  bool guided{false};
  dynamics::GuidanceOptions guidance{};  ///< gains of the guidance when guided
  /// Where the robot actually starts, when not where the hop was solved from (a grip off its
  /// planned site) [m]; empty: HopRequest::start_W.
  std::optional<Eigen::Vector3d> start_W{};
};

/// One recorded instant of a replay.
struct ReplaySample {
  double t{0.0};                                         ///< time since take-off [s]
  dynamics::RobotState state{};                          ///< full 6-DOF state
  Eigen::Vector3d thrust_W{Eigen::Vector3d::Zero()};     ///< thrust actually produced [N]
  Eigen::Vector3d wheel_speed{Eigen::Vector3d::Zero()};  ///< wheel spin rates [rad/s]
};

/// What the simulation of a hop found.
struct HopReplay {
  bool ok{false};                      ///< the integration reached the end of the profile
  std::string message;                 ///< why not, when not ok
  double landing_error{0.0};           ///< distance of the final position from the target [m]
  double propellant{0.0};              ///< propellant actually burnt [kg]
  double touchdown_speed{0.0};         ///< speed at the end of the profile [m/s]
  double max_pointing_error_deg{0.0};  ///< worst angle between body +z and the command [deg]
  std::int64_t steps{0};               ///< accepted integrator steps
  std::vector<ReplaySample> samples;
};

/// Replay \p solution of \p request. The robot starts at rest, its thrust axis aligned with
/// the first commanded direction (it turns while still gripping), wheels at rest.
[[nodiscard]] HopReplay replayHop(const HopSolution& solution, const HopRequest& request,
                                  const ReplayOptions& options = {});

}  // namespace cliffhop::hop
