#pragma once
/// \file hop_optimizer.hpp
/// Least-propellant hops by Ipopt on the collocation of hop_collocation.hpp, with the checks
/// that make a request infeasible before any solve (a thruster that cannot lift the robot,
/// too little propellant for even the impulsive bound, a target beyond escape).

#include "cliffhop/hop/hop_collocation.hpp"
#include "cliffhop/hop/hop_request.hpp"
#include "cliffhop/hop/hop_solution.hpp"
#include "cliffhop/hop/ipopt_solver.hpp"

namespace cliffhop::hop {

/// Options of the Ipopt hop optimiser.
struct HopOptimizerOptions {
  HopMesh mesh{};
  IpoptSettings ipopt{};  ///< the settings of every solve; a warm start overrides three of them
  /// Start the first solve from the collocation's rocket-equation guess (the optimum itself
  /// for a hop straight up) with a small barrier, \ref warm_mu_init, for at most
  /// \ref warm_iterations iterations; a hop that does not converge so is solved again from
  /// Ipopt's usual cold start. False: the cold start only (for comparison).
  bool warm_start{true};
  double warm_mu_init{1e-8};  ///< initial barrier parameter of the warm start
  int warm_iterations{20};    ///< iterations the warm start may take before the cold start
  /// When no full-thrust hop meets the limits (HopMesh::full_thrust), solve again with the
  /// thrust's magnitude free, from a cold start: a throttled burn is longer, long enough for the
  /// wheels to turn the thrust round rock where a light robot's full-thrust burn is too short.
  /// Bang-bang is optimal only where it is feasible.
  bool throttle_fallback{true};
};

/// Propellant of the ideal impulsive hop from start to target [kg]: one kick of the slowest
/// ballistic arc through the target, delta-v^2 = g (h + sqrt(h^2 + d^2)) for a rise h and a
/// distance d across in uniform gravity (sqrt(2 g h) straight up), and of the energy,
/// delta-v^2 = 2 (Phi(target) - Phi(start)), in inverse-square gravity. No finite-thrust hop
/// uses less.
[[nodiscard]] double impulsiveBound(const HopRequest& request);

/// The start of every optimiser's answer: a solution naming \p solver with the impulsive bound,
/// and, when a check that needs no solve already rules the request out, its status and reason
/// (a non-empty reason means: return this, do not solve).
[[nodiscard]] HopSolution precheckHop(const HopRequest& request, std::string solver);

/// Optimise one hop with Ipopt: warm-started, then (if that fails) cold-started; a hop that
/// cannot arrive slowly enough on a coast is tried again with a braking burn, and one that no
/// full-thrust burn makes, throttled (HopOptimizerOptions::throttle_fallback). The iterations
/// and solve time of the answer add up every solve made. Never throws for an infeasible hop:
/// the status says so.
[[nodiscard]] HopSolution optimizeHop(const HopRequest& request,
                                      const HopOptimizerOptions& options = {});

}  // namespace cliffhop::hop
