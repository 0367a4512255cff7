#pragma once
/// \file fixed_gait.hpp
/// The paper's gait as a planner of its own, the baseline every other planner is compared
/// with: each robot in turn (or n at a time) hops a fixed distance straight up, to the usable
/// grip site nearest that point, while the others stay anchored. Every stance is checked
/// (equilibrium and contingency, stance_checker.hpp) and every hop is solved exactly by the
/// hop optimiser (Ipopt) at the robot's mass at that hop.

#include <functional>
#include <string>

#include "cliffhop/planner/plan.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/planner/stance_checker.hpp"

namespace cliffhop::planner {

/// Options of the fixed gait.
struct FixedGaitOptions {
  double hop_rise{1.27};     ///< rise of every hop [m] (the paper: 1.27 m)
  int hop_at_once{1};        ///< robots hopping at the same time
  double site_radius{0.35};  ///< how far from the ideal landing point a site may be [m]
  StanceOptions stance{};    ///< what a valid stance must satisfy
};

/// Plan the climb of \p scenario's formation to \p goal_height [m] above its start on
/// \p sites with the fixed gait. The formation starts on the usable sites nearest its
/// scenario positions (projected onto the wall).
[[nodiscard]] PlanResult planFixedGait(const Scenario& scenario, const SiteSource& sites,
                                       double goal_height, const FixedGaitOptions& options = {},
                                       const ProgressFn& progress = {});

}  // namespace cliffhop::planner
