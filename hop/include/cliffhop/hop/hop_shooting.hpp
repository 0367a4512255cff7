#pragma once
/// \file hop_shooting.hpp
/// The second hop optimiser, a different method on the same problem: single shooting with
/// NLopt's SLSQP. A full-thrust burn whose direction angles turn from rest to rest (a
/// smoothstep in time: the body leaves the wall at rest and cannot start turning at a rate), then a
/// coast; six unknowns (burn and coast durations, the angles at both ends of the burn), the
/// trajectory integrated with RK4, gradients by central differences; optionally a final
/// braking burn (ShootingOptions::brake). It runs beside Ipopt's
/// collocation as a cross-check: the two must agree, or say by how much they do not.

#include "cliffhop/hop/hop_request.hpp"
#include "cliffhop/hop/hop_solution.hpp"

namespace cliffhop::hop {

/// When the shooting ends with a braking burn.
enum class Brake {
  kNever,       ///< burn, then coast to the target
  kAlways,      ///< burn, coast, brake
  kWhenNeeded,  ///< coast-only first; with a brake when that finds no hop (as optimizeHop does)
};

/// Options of the shooting optimiser.
struct ShootingOptions {
  int burn_steps{40};         ///< RK4 steps over the burn
  int coast_steps{40};        ///< RK4 steps over the coast (exact closed form when uniform)
  int clearance_samples{12};  ///< points of the arc checked against the terrain
  double tolerance{1e-10};    ///< relative tolerance on the unknowns
  int max_evaluations{4000};  ///< objective evaluations before giving up
  /// A final full-thrust braking burn of free duration and direction (three more unknowns;
  /// its RK4 steps are burn_steps), for the hops that cannot land slowly enough on a coast:
  /// level, sideways and downward hops. The objective is then the total burn time.
  Brake brake{Brake::kWhenNeeded};
};

/// Optimise one hop by shooting (NLopt SLSQP). Never throws for an infeasible hop.
[[nodiscard]] HopSolution optimizeHopShooting(const HopRequest& request,
                                              const ShootingOptions& options = {});

}  // namespace cliffhop::hop
