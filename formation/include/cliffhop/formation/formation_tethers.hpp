#pragma once
/// \file formation_tethers.hpp
/// The tether forces on the robots of a moving formation with a massless hub held in
/// quasi-static equilibrium: the right-hand side's tether part in a simulation of the whole
/// formation (simulation/climb_simulation.hpp).
///
/// Hub. At every evaluation the hub (node 0, when the topology has one) is put where its
/// springs balance: the minimum of the convex energy sum k (L - L0)_+^2 / 2 over its tethers,
/// by Newton's method with a backtracking line search, warm-started at the last solution.
/// Its velocity is that of the equilibrium as the robots move, v_hub = H^-1 sum K_i v_i (H the
/// Hessian, K_i the tangent stiffness of tether i), so that each damper sees the rate at which
/// its tether lengthens. The dampers' own net force on the hub is not balanced (that would make
/// the system differential-algebraic); it is O(c v), and zero at rest, so equilibria and
/// static loads are exact. Unlike tether_catch.hpp's light hub this adds no fast mode: the
/// step size stays that of the robots' motion over a climb of hundreds of hops.
///
/// Tethers are tension-only spring-dampers, TetherNetwork::tension. Frame W of the wall.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/formation/tether_network.hpp"

namespace cliffhop::formation {

/// The tethers' state for one set of robot positions and velocities.
struct FormationTetherState {
  std::vector<Eigen::Vector3d> on_robot;         ///< tether force on each robot (index r) [N]
  std::vector<double> length;                    ///< per tether (network edge order) [m]
  std::vector<double> tension;                   ///< per tether [N], >= 0
  Eigen::Vector3d hub{Eigen::Vector3d::Zero()};  ///< hub position [m]
  Eigen::Vector3d hub_velocity{Eigen::Vector3d::Zero()};  ///< hub velocity [m/s]
  double hub_residual{0.0};                               ///< net spring force left on the hub [N]
};

/// Tether forces of a formation with a quasi-static massless hub.
class FormationTethers {
 public:
  /// The tethers of \p network; the hub starts at the equilibrium for the stance.
  explicit FormationTethers(const TetherNetwork& network);

  /// Evaluate with robot centres \p p [m] and velocities \p v [m/s] (index r for robot r + 1).
  /// Moves the warm start of the hub solve.
  const FormationTetherState& evaluate(std::span<const Eigen::Vector3d> p,
                                       std::span<const Eigen::Vector3d> v);
  /// The last evaluation.
  [[nodiscard]] const FormationTetherState& state() const noexcept { return state_; }
  /// The network.
  [[nodiscard]] const TetherNetwork& network() const noexcept { return net_; }

 private:
  void solveHub(std::span<const Eigen::Vector3d> p);

  TetherNetwork net_;
  std::vector<int> hub_edges_;  // edges with an end at the hub, and the robot at the other end
  std::vector<int> hub_robot_;
  Eigen::Vector3d hub_guess_{Eigen::Vector3d::Zero()};
  FormationTetherState state_;
  std::vector<Eigen::Vector3d> nodes_;
  std::vector<Eigen::Vector3d> vel_;
};

}  // namespace cliffhop::formation
