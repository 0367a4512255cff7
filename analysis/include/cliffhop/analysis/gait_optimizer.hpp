#pragma once
/// \file gait_optimizer.hpp
/// The gait that climbs highest on the propellant aboard: the hop rise, the throttle
/// and the number of robots hopping at once, chosen so that every stance of the gait is valid
/// (stance_checker.hpp: tethers within their stop, anchors holding in equilibrium, and the
/// contingency — the anchors hold the hopping robots if they fail to grip), with each hop the
/// closed-form burn–coast at the robot's mass at that hop (budget.hpp, mass-aware).
///
/// Why the optimum sits where it does. A burn–coast hop of rise d at thrust T = n m g burns for
/// t_b with rise d = g n (n - 1) t_b^2 / 2 (burn, then coast v^2 / 2g, at constant mass), so
/// it burns m_p = T t_b / c = (m / c) sqrt(2 g d n / (n - 1)) (c = Isp g0, the exhaust speed):
///
///     propellant per metre risen  m_p / d = (m / c) sqrt(2 g / d) sqrt(n / (n - 1)),
///
/// against (m / c) sqrt(2 g / d) for the impulsive kick. Both factors fall: per metre a hop
/// costs less the longer it is (d^-1/2: the burn's gravity loss g t_b grows only as sqrt(d)
/// while the rise grows as d) and the harder it thrusts (sqrt(n / (n - 1)), the gravity loss,
/// falls with the thrust-to-weight ratio n). The flight time per metre, sqrt(2 n / (g d (n - 1))),
/// falls the same way. (The mass burnt during the burn only strengthens both.) So on a given
/// propellant the climb grows with the rise until a stance constraint stops it, and full thrust
/// is best: at the optimum the thrust limit binds, and the rise sits at the longest hop the
/// tethers, the anchors and the contingency allow. The number hopping at once changes no hop's
/// cost, only the time (it divides it) and the stances (more robots hanging if they all fail),
/// so it matters through the rise bound. A dwell after each hop adds time and costs nothing, so
/// it stays what it is given.
///
/// How it is found. For each hop_at_once the rise bound is the end of the run of valid rises
/// from rise_min: a scan every rise_step, then bisection of the stance checker's yes/no to
/// rise_tol. NLopt (BOBYQA, bounded, derivative-free) then maximises the climb over rise and
/// throttle inside that box, the climb taken continuous (fractional last hop, see
/// ClimbBudget::fractionalHops) so that it has no jumps; the whole-hop climb, a saw-tooth in
/// the rise, is then polished: with H whole hops at the optimum, the longest rise at which H + 1
/// (or H + 2) hops fit may climb a little higher. The paper's gait, when its stances are valid,
/// is one more candidate, so the optimum is never worse than it.

#include <string>
#include <vector>

#include "cliffhop/analysis/budget.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/stance_checker.hpp"

namespace cliffhop::analysis {

/// What stops a gait variable from going further.
enum class GaitLimit {
  kNone,         ///< nothing: not at a bound
  kTetherReach,  ///< a longer hop stretches a tether beyond its stop
  kAnchorGrip,   ///< a longer hop pulls the tethers taut and overloads an anchor at rest
  kContingency,  ///< a longer hop leaves anchors unable to hold hopping robots that slip
  kOverlap,      ///< a longer hop puts two robots on top of each other
  kStatics,      ///< the statics did not converge
  kRiseCap,      ///< the search's own cap, twice the tethers' stop
  kThrustLimit,  ///< the throttle is at full thrust
  kWholeHops,    ///< the rise is trimmed so that a whole number of hops uses the propellant
};

/// Short name: "tether_reach", "anchor_grip", "contingency", "overlap", "statics", "rise_cap",
/// "thrust_limit", "whole_hops", "none".
[[nodiscard]] const char* toString(GaitLimit limit) noexcept;
/// One sentence saying what the limit means.
[[nodiscard]] std::string describe(GaitLimit limit);
/// The limit that a stance of a longer hop failing with \p code puts on the rise: tether reach
/// for a tether stretched to its stop at the stance or in its equilibrium, anchor grip for an
/// anchor overloaded in equilibrium, contingency for every failure of the hopping robots'
/// slip (statics or dynamic catch), overlap, and statics for the rest; none for kValid.
[[nodiscard]] GaitLimit limitOf(planner::StanceCode code) noexcept;

/// What the search may vary and how the stances are checked.
struct GaitSearchOptions {
  /// Engaged spines per grip on the paper's flat wall, each holding microspines.capacity_mean
  /// (as `cliffhop plan --wall-spines`) [-].
  double wall_spines{30.0};
  bool dynamic_catch{false};  ///< the contingency also holds the snatch of the fall (slow)
  /// Smallest contingency margin (capacity / load of the worst anchor with the hopping robots
  /// hanging) a stance must keep; 1 is the stance checker's own test [-].
  double contingency_margin_min{1.0};
  double rise_min{0.05};     ///< shortest hop considered [m]
  double rise_step{0.05};    ///< step of the scan for the rise bound [m]
  double rise_tol{1e-4};     ///< the rise bound to within this [m]
  int max_evaluations{300};  ///< NLopt evaluations per hop_at_once
  int hop_at_once_max{0};    ///< largest hop_at_once tried; 0: N - 1
};

/// The stances of one round of a fixed gait: each group of hop_at_once robots in turn hops the
/// rise straight up; after a round the stance is the start's, raised by the rise, so one round
/// checks the whole climb.
struct RoundVerdict {
  bool valid{false};
  std::string reason;  ///< the stance checker's, for the first invalid stance
  /// The stance checker's code for it; kValid when every stance is valid but a contingency
  /// margin is below contingency_margin_min.
  planner::StanceCode code{planner::StanceCode::kValid};
  GaitLimit limit{GaitLimit::kNone};  ///< what stops the round: limitOf(code), or contingency
  double equilibrium_margin{0.0};     ///< smallest over the round's stances [-]
  double contingency_margin{0.0};     ///< smallest over the round's hops [-]
};

/// Check one round of \p hop_at_once robots at a time hopping \p rise [m] on the flat wall of
/// \p options, the robots weighing \p mass [kg] (the heaviest they are: the start's), from
/// \p scenario's start positions. With \p contingency false only the stances at rest are
/// checked (tethers within their stop, anchors holding in equilibrium), not the slip of the
/// hopping robots.
[[nodiscard]] RoundVerdict checkGaitRound(const planner::Scenario& scenario, double mass,
                                          double rise, int hop_at_once,
                                          const GaitSearchOptions& options,
                                          bool contingency = true);

/// The longest rise of a gait and what stops it.
struct RiseBound {
  double rise_max{0.0};               ///< longest valid rise [m]; 0 when not even rise_min is
  GaitLimit limit{GaitLimit::kNone};  ///< what fails just beyond it
  std::string reason;                 ///< the stance checker's words just beyond it
  /// The stance checker's code just beyond it (RoundVerdict::code); kValid at the rise cap.
  planner::StanceCode code{planner::StanceCode::kValid};
  double contingency_margin{0.0};  ///< smallest contingency margin of a round at rise_max
  /// The same bound with the stances checked at rest only (no slip): how far the tethers and
  /// the anchors alone would let the hops go [m]; >= rise_max.
  double rise_max_at_rest{0.0};
  GaitLimit limit_at_rest{GaitLimit::kNone};  ///< what fails just beyond rise_max_at_rest
  planner::StanceCode code_at_rest{planner::StanceCode::kValid};  ///< its stance code
};

/// The rise bound of \p hop_at_once robots at a time (see the file comment), robots of
/// \p mass [kg].
[[nodiscard]] RiseBound riseBound(const planner::Scenario& scenario, double mass, int hop_at_once,
                                  const GaitSearchOptions& options);

/// The best gait for one hop_at_once.
struct GaitChoice {
  GaitOptions gait;                ///< rise, throttle, hop_at_once, dwell (mass-aware)
  ClimbBudget budget;              ///< what it climbs
  RiseBound bound;                 ///< the rise bound it was searched under
  RoundVerdict round;              ///< the chosen gait's stances (margins)
  std::vector<GaitLimit> binding;  ///< the constraints active at the optimum
  int evaluations{0};              ///< budget evaluations by NLopt
  int nlopt_status{0};             ///< NLopt's return code (> 0 success)
};

/// The outcome of the search.
struct GaitOptimum {
  bool feasible{false};              ///< some gait climbs
  std::string reason;                ///< why none does
  GaitChoice best;                   ///< the highest climb (least time among equals)
  std::vector<GaitChoice> per_gait;  ///< hop_at_once = 1, 2, ... in order
  ClimbBudget baseline;              ///< the given gait, counted mass-aware
  RoundVerdict baseline_round;       ///< the given gait's stances
  double gain{0.0};                  ///< best.climb - baseline.climb [m]
  double gain_fraction{0.0};         ///< gain / baseline.climb (0 when it climbs nothing) [-]
};

/// The gait of \p scenario's formation that climbs highest on \p propellant [kg] per robot,
/// compared with \p baseline (the paper's gait by default; its dwell is kept). Throws
/// InputError as fixedGaitBudget for a bad baseline or propellant, and for bad options
/// ("wall_spines", "rise_min_m", "rise_step_m", "rise_tol_m", "max_evaluations",
/// "hop_at_once_max").
[[nodiscard]] GaitOptimum optimiseGait(const planner::Scenario& scenario, double propellant,
                                       const GaitOptions& baseline = {},
                                       const GaitSearchOptions& options = {});

/// The constant-mass estimate of a burn–coast hop's propellant per metre risen (the file
/// comment), robot of \p mass [kg], thrust \p thrust [N], specific impulse \p isp [s], gravity
/// \p g [m/s^2], rise \p rise [m]; +inf when the thrust cannot lift the robot [kg/m].
[[nodiscard]] double burnCoastPropellantPerMetre(double mass, double thrust, double isp, double g,
                                                 double rise);

}  // namespace cliffhop::analysis
