#pragma once
/// \file hop_shooting.hpp
/// The second hop optimiser, a different method on the same problem: single shooting with
/// NLopt's SLSQP. A full-thrust burn whose direction angles vary linearly in time, then a
/// coast; six unknowns (burn and coast durations, the angles at both ends of the burn), the
/// trajectory integrated with RK4, gradients by central differences. It runs beside Ipopt's
/// collocation as a cross-check: the two must agree, or say by how much they do not.

#include "cliffhop/dynamics/hop_request.hpp"
#include "cliffhop/dynamics/hop_solution.hpp"

namespace cliffhop::dynamics {

/// Options of the shooting optimiser.
struct ShootingOptions {
  int burn_steps{40};         ///< RK4 steps over the burn
  int coast_steps{40};        ///< RK4 steps over the coast (exact closed form when uniform)
  int clearance_samples{12};  ///< points of the arc checked against the terrain
  double tolerance{1e-10};    ///< relative tolerance on the unknowns
  int max_evaluations{4000};  ///< objective evaluations before giving up
};

/// Optimise one hop by shooting (NLopt SLSQP). Never throws for an infeasible hop.
[[nodiscard]] HopSolution optimizeHopShooting(const HopRequest& request,
                                              const ShootingOptions& options = {});

}  // namespace cliffhop::dynamics
