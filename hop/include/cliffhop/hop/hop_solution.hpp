#pragma once
/// \file hop_solution.hpp
/// An optimised hop: its status, cost, and thrust profile.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/dynamics/thrust_node.hpp"

namespace cliffhop::hop {

/// How a hop optimisation ended.
enum class HopStatus {
  kOptimal,       ///< converged; the profile meets every constraint
  kInfeasible,    ///< no hop meets the request (the reason says why)
  kEscape,        ///< the hop would need more than the escape speed of the body
  kNotConverged,  ///< the solver stopped without converging (iteration/time limit, failure)
};

[[nodiscard]] const char* toString(HopStatus s);

/// One node of the optimised trajectory.
struct HopNode {
  double t{0.0};                                      ///< time since take-off [s]
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};       ///< position [m]
  Eigen::Vector3d v_W{Eigen::Vector3d::Zero()};       ///< velocity [m/s]
  double mass{0.0};                                   ///< mass [kg]
  Eigen::Vector3d thrust_W{Eigen::Vector3d::Zero()};  ///< thrust vector [N]
};

/// The result of optimising one hop.
struct HopSolution {
  HopStatus status{HopStatus::kNotConverged};
  std::string reason;           ///< why, when not optimal
  std::string solver;           ///< "ipopt", "nlopt-slsqp", "closed-form"
  double propellant{0.0};       ///< propellant burnt [kg]
  double flight_time{0.0};      ///< take-off to touchdown [s]
  double burn_time{0.0};        ///< time with thrust on [s]
  double touchdown_speed{0.0};  ///< arrival speed [m/s]
  double impulsive_bound{0.0};  ///< impulsive lower bound on the propellant [kg]
  int iterations{0};
  double solve_time_s{0.0};    ///< wall-clock time of the optimisation [s]
  std::vector<HopNode> nodes;  ///< the trajectory; thrust piecewise linear between nodes

  /// Thrust vector at time \p t [N], linear between nodes (zero outside the hop).
  [[nodiscard]] Eigen::Vector3d thrustAt(double t) const;
  /// The thrust profile alone (time and thrust vector of each node), as a plan carries it and a
  /// robot's controller follows it.
  [[nodiscard]] std::vector<dynamics::ThrustNode> thrustProfile() const;
};

}  // namespace cliffhop::hop
