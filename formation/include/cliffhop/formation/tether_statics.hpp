#pragma once
/// \file tether_statics.hpp
/// Statics of a tethered formation (paper eq. 9, F_c + F_g + F_s = 0): the equilibrium of the
/// free nodes — the massless hub and the robots that hang because they failed to grip — given
/// the anchored robots at their stance, then for every anchored robot the contact force F_c it
/// must supply, checked against what its grip holds in that direction, and the cascade of
/// anchors that let go when overloaded.
///
/// The equilibrium is the minimum of the potential energy
///   E = sum over taut tethers of k (L - L0)^2 / 2  +  sum over hanging robots of m g z,
/// which is convex in the node positions ((|d| - L0)_+^2 is convex in d), so the damped Newton
/// iteration below (Levenberg–Marquardt on the force residual with its analytic Jacobian, the
/// energy's Hessian, and a step accepted only when it lowers the energy or the residual)
/// converges from any start. A slack tether contributes neither force nor stiffness: the
/// slack/taut switch is taken tether by tether at every iterate, where the energy is C^1 and
/// the Hessian jumps.
///
/// Frame W of the wall: x along the wall, z up, y out of the wall; gravity is -g z.

#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/formation/tether_network.hpp"

namespace cliffhop::formation {

/// What one robot's grip holds, by direction: a small value type that a Monte Carlo fills with
/// drawn capacities. The load is the force F the robot puts on the wall (its weight and the
/// tethers' pulls, F = F_g + F_s = -F_c); a push into the wall (F_y < 0) is borne by the rock.
///
/// - With a finite \ref cone (hooks dragged down the wall, terrain's model): the load's
///   component along the wall must point down within the cone |F_x| <= cone (-F_z), and
///   (-F_z) / shear + F_y / pull_off <= 1. Exactly terrain::holds() for a GripRating of the
///   same capacities and friction (tests/planner/test_terrain_sites.cpp checks it).
/// - With an infinite cone (spines all round the sphere, some facing every direction along the
///   wall): |F_along the wall| / shear + F_y / pull_off <= 1, in any direction along the wall.
struct GripCapacity {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double shear{kInf};     ///< capacity along the wall (down, for a finite cone) [N], >= 0
  double pull_off{kInf};  ///< capacity out of the wall (+y) [N], >= 0
  double cone{kInf};      ///< tan of the half-angle of the cone about down [-]; inf: any

  /// Spines all round: \p shear [N] in any direction along the wall, pull-off
  /// \p pull_off_fraction times it.
  [[nodiscard]] static GripCapacity isotropic(double shear, double pull_off_fraction) {
    return {shear, pull_off_fraction * shear, kInf};
  }

  /// How much of the grip the load \p force_on_wall [N] uses: <= 1 holds, +inf outside the
  /// directions it can hold at all. Homogeneous of degree 1 in the force and of degree -1 in
  /// (shear, pull_off) together, so that a grip of shear capacity C and pull-off fraction f
  /// holds F exactly when C >= utilisation of F by the grip (1, f): the equivalent shear load
  /// of F, a scalar per anchor for the Monte Carlo.
  [[nodiscard]] double utilisation(const Eigen::Vector3d& force_on_wall) const;
  /// utilisation(\p force_on_wall) <= 1.
  [[nodiscard]] bool holds(const Eigen::Vector3d& force_on_wall) const {
    return utilisation(force_on_wall) <= 1.0;
  }
};

/// Options of the equilibrium solve.
struct StaticsOptions {
  double force_tol{1e-9};   ///< converged when every free node's net force is below this [N]
  int max_iterations{200};  ///< Newton / LM iterations (accepted or not) before giving up
};

/// Why a statics solve stopped.
enum class StaticsStatus {
  kConverged,      ///< equilibrium found within StaticsOptions::force_tol
  kOverStretched,  ///< equilibrium found, but it stretches a tether beyond max_length (invalid)
  kNotConverged,   ///< the iteration limit was reached
  kNoAnchors,      ///< no robot is anchored: the formation falls
};

/// Lower-case name ("converged", "over_stretched", ...).
[[nodiscard]] const char* toString(StaticsStatus s) noexcept;

/// The equilibrium of a formation with some robots anchored.
struct StaticsSolution {
  StaticsStatus status{StaticsStatus::kNotConverged};
  RobotMask anchored{0};                     ///< robots that grip
  std::vector<Eigen::Vector3d> nodes;        ///< node positions [m] (0 the hub, r + 1 robot r)
  std::vector<double> tensions;              ///< tension of every tether [N] (network edge order)
  std::vector<Eigen::Vector3d> wall_forces;  ///< per robot: F_g + F_s it puts on the wall [N]
                                             ///< (zero for a robot that does not grip)
  std::vector<Eigen::Vector3d> contact_forces;  ///< per robot: F_c = -(F_g + F_s) [N]
  double residual{0.0};                         ///< largest net force on a free node [N]
  int iterations{0};                            ///< iterations used
  std::vector<std::size_t> over_stretched;      ///< tethers beyond max_length (edge indices)
};

/// The equilibrium of \p network with the robots in \p anchored fixed at their stance, every
/// other robot (mass \p robot_mass [kg] under gravity \p gravity [m/s^2] along -z) hanging and
/// the hub massless. Starts the hub from the robots' centroid and a hanging robot below the
/// nodes it hangs from. Throws InputError for a non-positive or non-finite mass or gravity
/// ("robot.mass_kg", "body.surface_gravity_m_s2"); the outcome otherwise is in the status.
[[nodiscard]] StaticsSolution solveStatics(const TetherNetwork& network, RobotMask anchored,
                                           double robot_mass, double gravity,
                                           const StaticsOptions& options = {});

/// Outcome of a cascade.
enum class CascadeStatus {
  kStable,         ///< the remaining anchors hold
  kFalls,          ///< every anchor let go
  kOverStretched,  ///< an equilibrium stretched a tether beyond max_length (counts as a fall)
  kNotConverged,   ///< a statics solve did not converge
};

/// Lower-case name ("stable", "falls", ...).
[[nodiscard]] const char* toString(CascadeStatus s) noexcept;

/// What happens after some robots fail to grip.
struct CascadeResult {
  CascadeStatus status{CascadeStatus::kStable};
  std::vector<RobotMask> released;  ///< robots that let go, round by round (all overloaded
                                    ///< anchors of a round let go together)
  std::vector<int> release_order;   ///< robot numbers (1..N) in the order they let go
  StaticsSolution final_state;      ///< the last equilibrium solved
  std::vector<double> utilisation;  ///< per robot in the final state (0 for non-gripping)
};

/// The cascade after the robots in \p failing fail to grip: solve the statics, let every anchor
/// whose grip (\p grips, one per robot) does not hold its load go, solve again, until the
/// formation is stable or no anchor is left. Throws InputError as \ref solveStatics, and for
/// \p grips of the wrong size ("grips").
[[nodiscard]] CascadeResult solveCascade(const TetherNetwork& network, RobotMask failing,
                                         std::span<const GripCapacity> grips, double robot_mass,
                                         double gravity, const StaticsOptions& options = {});

}  // namespace cliffhop::formation
