#pragma once
/// \file tether_catch.hpp
/// The dynamic catch: robots that fail to grip fall from their stance until the tethers go
/// taut and catch them, while the other robots stay anchored. The peak load on each anchor
/// (the snatch load) is larger than the static one: one mass m dropped a height h onto a
/// linear tether of stiffness k feels m g + sqrt((m g)^2 + 2 m g h k), twice its weight even
/// for h = 0 (paper-notes, "Tethers catching a fall").
///
/// Model. Falling robots are point masses (ball-and-socket joints pass no moment, so their
/// rotation does not enter) under gravity -g z and their tethers' tension-only spring-dampers;
/// they fall along the wall without touching it (no wall friction: conservative). Anchored
/// robots are fixed at their stance. The hub, massless in the statics, is given a small mass
/// (CatchOptions::hub_mass_fraction of a robot, default 1e-3) and no weight: a massless node
/// between dampers makes the equations differential-algebraic (its velocity is set by a
/// linear solve of the dampers' balance, singular when its taut tethers do not span 3-D or the
/// damping is zero); a light hub keeps them an ODE whose slow dynamics are those of the
/// massless hub to O(hub mass / robot mass), and which settles exactly to the statics'
/// equilibrium. Its fast mode, damped at a rate ~ (sum of c) / hub mass, bounds the explicit
/// step; the default keeps a catch to a few milliseconds of computing.
///
/// Integration: the inline Dormand–Prince 5(4) with event location at every switch of a
/// tether's force law (taut/slack, L = L0; and the tension-only clamp, k (L - L0) + c dL/dt = 0),
/// restarting at each, so that no step straddles a kink; and at L = max_length (the stop),
/// which ends the catch as a failure (the spring model no longer holds: the stop's impact load
/// is unbounded here). Peaks are taken over the dense output of every step (8 samples a step,
/// then a golden-section search on the polynomial around the largest).

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/dynamics/integrator_options.hpp"
#include "cliffhop/formation/tether_network.hpp"
#include "cliffhop/formation/tether_statics.hpp"

namespace cliffhop::formation {

/// Options of a catch.
struct CatchOptions {
  double hub_mass_fraction{1e-3};  ///< hub mass as a fraction of a robot's [-], > 0
  /// Simulated time [s]; 0: sqrt(2 H / g) + 3 periods 2 pi sqrt(m / k), with H the stance's
  /// height plus max_length per falling node (an upper bound on the fall before the catch).
  double duration{0.0};
  int max_segments{20000};  ///< integrations between force-law switches before giving up, > 0
  /// The integrator; a tolerance on positions [m] and velocities [m/s].
  dynamics::DopriOptions integrator{.rel_tol = 1e-10, .abs_tol = 1e-12};
  /// Each anchor's load is its grip's utilisation (GripCapacity::utilisation) under this grip,
  /// times its shear: with the default (shear 1, any direction, no pull-off limit) it is the
  /// magnitude of the load along the wall [N].
  GripCapacity unit_grip{1.0, GripCapacity::kInf, GripCapacity::kInf};

  /// Throws InputError naming the field.
  void validate() const;
};

/// Why a catch stopped.
enum class CatchStatus {
  kCaught,             ///< the duration was simulated
  kTetherAtStop,       ///< a tether reached max_length (counts as a fall)
  kIntegrationFailed,  ///< step-size underflow, too many steps or segments
  kNoAnchors,          ///< every robot is falling
};

/// Lower-case name ("caught", "tether_at_stop", ...).
[[nodiscard]] const char* toString(CatchStatus s) noexcept;

/// The peak loads of a catch.
struct CatchResult {
  CatchStatus status{CatchStatus::kCaught};
  RobotMask falling{0};  ///< robots that fell
  /// Per robot: the largest load on the wall over the catch as CatchOptions::unit_grip's
  /// equivalent shear load [N] (0 for falling robots).
  std::vector<double> peak_load;
  std::vector<double> peak_time;                 ///< per robot: when [s]
  std::vector<Eigen::Vector3d> peak_wall_force;  ///< per robot: F_g + F_s at that time [N]
  /// Per robot: the same measure in the equilibrium the catch settles to (\ref solveStatics
  /// with the same robots falling) [N].
  std::vector<double> static_load;
  std::vector<double> peak_tension;  ///< per tether: largest tension over the samples [N]
  double taut_time{std::numeric_limits<double>::quiet_NaN()};  ///< first taut/slack switch [s]
  double duration{0.0};                                        ///< time simulated [s]
  std::vector<Eigen::Vector3d> final_nodes;                    ///< node positions at the end [m]
  std::int64_t steps{0};                                       ///< accepted integrator steps
  int segments{0};  ///< integrations between force-law switches
};

/// The catch of the robots in \p falling (mass \p robot_mass [kg], gravity \p gravity [m/s^2]
/// along -z), from rest at their stance with the hub at the equilibrium of the fully anchored
/// formation, the other robots anchored at their stance. Throws InputError for bad mass,
/// gravity or options.
[[nodiscard]] CatchResult simulateCatch(const TetherNetwork& network, RobotMask falling,
                                        double robot_mass, double gravity,
                                        const CatchOptions& options = {});

}  // namespace cliffhop::formation
