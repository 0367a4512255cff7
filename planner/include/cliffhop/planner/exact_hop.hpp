#pragma once
/// \file exact_hop.hpp
/// A planned hop solved exactly: the search and the fixed gait choose where a robot hops, this
/// optimises the hop (Ipopt, with the terrain's clearance, at full thrust or else throttled;
/// NLopt's shooting where Ipopt does not converge) at the robot's mass and makes it a hop of the
/// plan, with its thrust profile.

#include <cstdint>
#include <optional>
#include <string>

#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/planner/plan.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"

namespace cliffhop::planner {

/// Iterations of one Ipopt solve of a hop between sites: a converging hop takes 3 to 40 about
/// rough rock (measured over the 750 hops of the default cliff's climb), a stalling one
/// hundreds. The simulation's correction hops give up at the same count.
constexpr int kExactHopIpoptIterations = 60;

/// The Ipopt options of a hop between sites (the planner's exact hops, the simulation's
/// corrections and re-solves): at most kExactHopIpoptIterations iterations per solve, and at
/// most 5 of Ipopt's restoration phase per restoration (max_resto_iter). A hop between sites
/// that enters restoration is mostly one no full-thrust burn makes, which the throttled
/// fallback (HopOptimizerOptions::throttle_fallback) then solves: the restoration limit takes
/// 14 % off the iterations of those failures (measured over the default cliff's climb).
[[nodiscard]] hop::HopOptimizerOptions exactHopOptions();

/// The hop of \p scenario's robot from \p start_W to \p target_W (robot centres, frame W [m])
/// at take-off mass \p mass [kg] (0: the robot's), under the body's gravity and landing no
/// faster than its spines take: the one place a hop request is made from a scenario. The
/// terrain's clearance is the caller's (none: the plane y = 0).
[[nodiscard]] hop::HopRequest scenarioHop(const Scenario& scenario, const Eigen::Vector3d& start_W,
                                          const Eigen::Vector3d& target_W, double mass = 0.0);

/// Why solveExactHop made no hop.
enum class HopRefusal {
  none,               ///< the hop was made
  unsolved,           ///< no optimiser found the hop
  out_of_propellant,  ///< the hop needs more propellant than the robot has left
};

/// Robot \p robot (0-based) hopping from site \p from to site \p to at take-off mass \p mass
/// [kg], starting at \p start_time [s]. Nothing, with \p why set (and \p refusal, when
/// given), when the hop cannot be made or needs more propellant than the robot has left.
[[nodiscard]] std::optional<PlannedHop> solveExactHop(const Scenario& scenario,
                                                      const SiteSource& sites, int robot,
                                                      std::uint32_t from, std::uint32_t to,
                                                      double mass, double start_time,
                                                      std::string& why,
                                                      HopRefusal* refusal = nullptr);

}  // namespace cliffhop::planner
