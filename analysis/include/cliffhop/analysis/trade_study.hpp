#pragma once
/// \file trade_study.hpp
/// The paper's trade study of the formation size N (Sec. IV, eqs. 10–14, Figs. 14–15), with the
/// choices the paper leaves open stated and settable, and a second fitness built from measured
/// quantities (docs/trade-study.md).
///
/// Formula fitness. For each N, with n robots hopping at once:
///
///     spines   S = N m g / (c (N - n))                     eq. 10, c = capacity_mean_n (1.5 N)
///     distance D = hops per robot x d                       eq. 11, from fixedGaitBudget
///     time     T = ceil(N / n) x (the hops' flight times)   eq. 12, from fixedGaitBudget
///     coverage A = N pi r^2 - M lens(r, D_sep)              eq. 13, floored at 0
///     links    L = N (N - 1) / 2                            eq. 14
///
/// lens(r, D_sep) = 2 r^2 acos(D_sep / 2r) - (D_sep / 2) sqrt(4 r^2 - D_sep^2), the area two
/// discs of radius r whose centres are D_sep apart share (0 when D_sep >= 2r). S, T and L are
/// costs, D and A benefits. Each is normalised over the systems compared to [0, 1], 1 the
/// fittest, and the fitness is the product of the five. The paper does not say how it
/// normalises, how many overlapping regions M a formation has, what r and D_sep are, nor how
/// the 2-robot system enters when both its robots would hop: \ref TradeStudyOptions names each.
///
/// Measured fitness. For each N: the time and the formation's propellant per round of the
/// gait, from the fixed-gait planner (every stance checked, every hop solved by Ipopt) or from
/// the budget, scaled to a mission height; and the probability that the formation is lost on
/// that climb, from the Monte Carlo of formation failure (montecarlo.hpp) for a given number of
/// engaged spines per anchor and a probability that a hop's grip misses. Normalised the same
/// way; fitness = product.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cliffhop/analysis/budget.hpp"
#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/progress.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::analysis {

/// How raw values become fitness values in [0, 1] (1 the fittest) over the systems compared.
enum class Normalisation {
  /// (x - min) / (max - min) for a benefit, (max - x) / (max - min) for a cost: the best system
  /// gets exactly 1 and the worst exactly 0.
  kMinMax,
  /// x / max for a benefit, 1 - x / max for a cost (min-max over [0, max]).
  kDivideByMax,
  /// x / max for a benefit, min / x for a cost: each as a fraction of the best.
  kRatioToBest,
};

/// How M, the number of overlapping regions of eq. 13, grows with N. Every overlap is one lens
/// of two discs D_sep apart.
enum class OverlapModel {
  kNone,      ///< M = 0: coverage linear in N
  kChain,     ///< M = N - 1: each robot overlaps the next
  kRing,      ///< M = N for N >= 3, 1 for N = 2: a closed chain
  kLadder,    ///< M = N + floor(N/2) - 2: the neighbours of the default two-row grid
  kAllPairs,  ///< M = N (N - 1) / 2: every pair overlaps
  kFixed,     ///< M = overlap_count for every N
};

/// Where S of eq. 10 comes from.
enum class SpineCountSource {
  kFormula,     ///< eq. 10 as printed, a real number
  kWhole,       ///< eq. 10 rounded up to whole spines
  kMonteCarlo,  ///< smallest S whose P(fall | n fail) < 0.5 in the Monte Carlo (Figs. 12–13)
};

/// Which systems set the minimum and maximum of a characteristic.
enum class NormalisationRange {
  kFeasible,  ///< only the feasible ones (N > n); an infeasible system scores 0
  kAll,       ///< every N asked for, infeasible ones too, for the values they have
};

/// Tethers of a formation of N robots other than the scenario's own N.
enum class TetherScaling {
  kScenario,  ///< the scenario's tethers as they are, on the default grid of N
  /// Rest and stop lengths scaled by the longest tether of N's default grid over the longest
  /// of the scenario's formation (never shortened): the same slack for every N.
  kScaled,
};

/// Where the measured time and propellant come from.
enum class ClimbSource {
  kPlan,    ///< the fixed-gait planner on a flat wall (stances checked, hops by Ipopt)
  kBudget,  ///< fixedGaitBudget (closed-form burn-coast hops, no stance checks)
};

/// The load model of the Monte Carlo (montecarlo.hpp, tether_load_model.hpp).
enum class TradeLoadModel { kShared, kTethered, kDynamic };

inline constexpr Choice<Normalisation> kNormalisationNames[] = {
    {"min-max", Normalisation::kMinMax},
    {"divide-by-max", Normalisation::kDivideByMax},
    {"ratio-to-best", Normalisation::kRatioToBest},
};
inline constexpr Choice<OverlapModel> kOverlapModelNames[] = {
    {"none", OverlapModel::kNone},          {"chain", OverlapModel::kChain},
    {"ring", OverlapModel::kRing},          {"ladder", OverlapModel::kLadder},
    {"all-pairs", OverlapModel::kAllPairs}, {"fixed", OverlapModel::kFixed},
};
inline constexpr Choice<SpineCountSource> kSpineCountSourceNames[] = {
    {"formula", SpineCountSource::kFormula},
    {"whole", SpineCountSource::kWhole},
    {"montecarlo", SpineCountSource::kMonteCarlo},
};
inline constexpr Choice<NormalisationRange> kNormalisationRangeNames[] = {
    {"feasible", NormalisationRange::kFeasible},
    {"all", NormalisationRange::kAll},
};
inline constexpr Choice<PropellantAccounting> kAccountingNames[] = {
    {"first-hop", PropellantAccounting::kFirstHop},
    {"mass-aware", PropellantAccounting::kMassAware},
};
inline constexpr Choice<TetherScaling> kTetherScalingNames[] = {
    {"scenario", TetherScaling::kScenario},
    {"scaled", TetherScaling::kScaled},
};
inline constexpr Choice<ClimbSource> kClimbSourceNames[] = {
    {"plan", ClimbSource::kPlan},
    {"budget", ClimbSource::kBudget},
};
inline constexpr Choice<TradeLoadModel> kTradeLoadModelNames[] = {
    {"shared", TradeLoadModel::kShared},
    {"tethered", TradeLoadModel::kTethered},
    {"dynamic", TradeLoadModel::kDynamic},
};

/// Every choice of the trade study. The defaults: see docs/trade-study.md for why.
struct TradeStudyOptions {
  // The formula fitness (eqs. 10–14).
  Normalisation normalisation{Normalisation::kMinMax};
  SpineCountSource spines{SpineCountSource::kWhole};
  NormalisationRange range_over{NormalisationRange::kFeasible};
  OverlapModel overlaps{OverlapModel::kLadder};
  int overlap_count{0};          ///< M for overlaps = fixed [-]
  double instrument_range{1.0};  ///< r, radial range of each robot's instrument [m]
  double separation{1.5};        ///< D_sep, separation of overlapping robots [m]
  double hop_rise{1.27};         ///< d, rise of every hop [m]
  PropellantAccounting accounting{PropellantAccounting::kFirstHop};
  // The measured fitness.
  ClimbSource climb{ClimbSource::kPlan};
  TetherScaling tethers{TetherScaling::kScaled};
  int plan_rounds{2};            ///< rounds of the gait planned [-]
  double mission_height{254.0};  ///< height of the climb the fitness is for [m]
  int engaged_spines{30};        ///< engaged spines of every grip (the wall's, the MC's) [-]
  TradeLoadModel load_model{TradeLoadModel::kShared};
  double grip_miss{0.05};            ///< probability that one hopping robot fails to grip [-]
  bool coverage_in_measured{false};  ///< also multiply the measured fitness by eq. 13's term
  int trials{20000};                 ///< Monte Carlo trials per (N, k, S) row [-]
  std::uint64_t seed{1};             ///< Monte Carlo seed (not a file key: --seed)
  int threads{0};                    ///< Monte Carlo threads, 0 for all (not a file key)

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.choice("normalisation", s.normalisation,
             std::span<const Choice<Normalisation>>(kNormalisationNames),
             "raw values to [0, 1]: min-max, divide-by-max (x/max; cost 1 - x/max) or "
             "ratio-to-best (x/max; cost min/x)");
    v.choice("spines", s.spines, std::span<const Choice<SpineCountSource>>(kSpineCountSourceNames),
             "S of eq. 10: formula (as printed), whole (rounded up) or montecarlo (smallest S "
             "with P(fall | n fail) < 0.5)");
    v.choice("range_over", s.range_over,
             std::span<const Choice<NormalisationRange>>(kNormalisationRangeNames),
             "systems that set each characteristic's min and max: feasible (N > n) or all");
    v.choice("overlaps", s.overlaps, std::span<const Choice<OverlapModel>>(kOverlapModelNames),
             "M of eq. 13: none (0), chain (N-1), ring (N), ladder (N + floor(N/2) - 2, the "
             "two-row grid), all-pairs (N(N-1)/2) or fixed (overlap_count)");
    v.integer("overlap_count", s.overlap_count, IntBounds{0, 1000},
              "M of eq. 13 for overlaps: fixed");
    v.number("instrument_range_m", s.instrument_range, Bounds::positive(), "m",
             "r of eq. 13, the radial range of each robot's instrument");
    v.number("separation_m", s.separation, Bounds::positive(), "m",
             "D of eq. 13, the separation of two overlapping robots (the paper's square: 1.5)");
    v.number("hop_rise_m", s.hop_rise, Bounds::positive(), "m",
             "d of eqs. 11-12, the rise of every hop (the paper: 1.27)");
    v.choice("accounting", s.accounting,
             std::span<const Choice<PropellantAccounting>>(kAccountingNames),
             "propellant of eqs. 11-12: first-hop (the paper's 5 g every hop) or mass-aware");
    v.choice("climb", s.climb, std::span<const Choice<ClimbSource>>(kClimbSourceNames),
             "measured time and propellant: plan (fixed-gait planner, Ipopt) or budget");
    v.choice("tethers", s.tethers, std::span<const Choice<TetherScaling>>(kTetherScalingNames),
             "tethers of N robots other than the scenario's: scenario (as given) or scaled "
             "(rest and stop lengths scaled to N's grid)");
    v.integer("plan_rounds", s.plan_rounds, IntBounds{1, 50},
              "rounds of the gait the planner plans (each robot hops once a round)");
    v.number("mission_height_m", s.mission_height, Bounds::positive(), "m",
             "height of the climb the measured fitness is for (the paper: 254)");
    v.integer("engaged_spines", s.engaged_spines, IntBounds{1, 100000},
              "engaged spines of every grip: the planner's flat wall and the Monte Carlo's S");
    v.choice("load_model", s.load_model,
             std::span<const Choice<TradeLoadModel>>(kTradeLoadModelNames),
             "Monte Carlo load model: shared (the paper), tethered (statics) or dynamic (catch)");
    v.number("grip_miss", s.grip_miss, Bounds::closed(0.0, 1.0), "-",
             "probability that one hopping robot fails to grip (the paper gives none)");
    v.flag("coverage_in_measured", s.coverage_in_measured,
           "also multiply the measured fitness by the normalised coverage of eq. 13");
    v.integer("trials", s.trials, IntBounds{100, 100000000},
              "Monte Carlo trials per (N, k, S) row");
  }

  /// Cross-field checks; throws InputError naming the key.
  void validate() const;
};

/// Set options from "key" = "value" pairs (the keys of TradeStudyOptions::describe), with the
/// checks of a scenario file; \p source names them in errors ("command line", a file name).
void applyTradeStudySettings(TradeStudyOptions& options,
                             std::span<const std::pair<std::string, std::string>> settings,
                             const std::string& source);

/// Read options from a YAML mapping of those keys (strict: an unknown key is an error), over
/// \p base.
[[nodiscard]] TradeStudyOptions loadTradeStudyOptions(const std::string& path,
                                                      const TradeStudyOptions& base = {});

/// Every option's key, value, unit, allowed range and meaning, in declaration order.
struct TradeOptionRow {
  std::string key;
  std::string value;
  std::string unit;
  std::string range;  ///< "> 0", "in [0, 1]", "min-max | divide-by-max | ratio-to-best"
  std::string doc;
};
[[nodiscard]] std::vector<TradeOptionRow> tradeStudyOptionTable(const TradeStudyOptions& o);

/// The options as a JSON object of their keys (numbers as numbers); applying it back as
/// settings gives the same options.
[[nodiscard]] nlohmann::ordered_json toJson(const TradeStudyOptions& o);

// ---- The equations ------------------------------------------------------------------------

/// Eq. 10: spines each anchored robot must engage, N m g / (c (N - n)) [-]; +inf when n >= N.
[[nodiscard]] double spinesNeeded(int robots, int hop_at_once, double robot_mass, double gravity,
                                  double spine_capacity);
/// Area two discs of radius \p r [m] share when their centres are \p d [m] apart [m^2].
[[nodiscard]] double lensArea(double r, double d);
/// M of eq. 13 for \p robots robots.
[[nodiscard]] int overlapCount(OverlapModel model, int robots, int fixed_count);
/// Eq. 13: N pi r^2 - M lens(r, d), floored at 0 [m^2].
[[nodiscard]] double areaCoverage(int robots, double r, double d, int overlaps);
/// Eq. 14: N (N - 1) / 2.
[[nodiscard]] int commsLinks(int robots);

/// Whether a larger raw value is fitter.
enum class Sense { kCost, kBenefit };

/// Normalise \p values (absent: a system outside the range, which scores 0) to [0, 1]. A
/// characteristic whose range is within \p flat_tolerance (relative to its largest magnitude)
/// scores 1 everywhere: it does not discriminate. Values must be >= 0 for divide-by-max and
/// ratio-to-best.
[[nodiscard]] std::vector<double> normalise(std::span<const std::optional<double>> values,
                                            Sense sense, Normalisation how,
                                            double flat_tolerance = 1e-12);

/// The flatness tolerance of the measured characteristics: planned times and propellant of
/// formations that differ only in rounding (site snapping, a robot's mass at a hop) are equal.
inline constexpr double kMeasuredFlatTolerance = 1e-3;

// ---- The formula fitness --------------------------------------------------------------------

/// The five characteristics of one system.
struct Characteristics {
  double spines{0.0};    ///< S, eq. 10 [-]
  double distance{0.0};  ///< D, eq. 11 [m]
  double time{0.0};      ///< T, eq. 12 [s]
  double area{0.0};      ///< A, eq. 13 [m^2]
  double links{0.0};     ///< L, eq. 14 [-]
};

/// One formation size.
struct FormulaRow {
  int robots{0};
  bool feasible{false};
  std::string reason;          ///< why not, when not feasible
  int overlaps{0};             ///< M used in eq. 13
  Characteristics raw;         ///< raw values (spines +inf when infeasible)
  Characteristics normalised;  ///< in [0, 1]
  double fitness{0.0};         ///< product of the normalised values
};

/// The study for one n.
struct FormulaStudy {
  int hop_at_once{1};
  std::vector<FormulaRow> rows;  ///< in the order of the robots asked for
  int best{0};                   ///< N of the largest fitness (smallest N on a tie); 0: none
  std::vector<int> ties;         ///< every N whose fitness equals the best's (to 1e-12)
  double lead{0.0};              ///< (best - runner-up) / best fitness; 0 on a tie
};

/// Spines needed per N for k = n failing from the Monte Carlo (critical + 1), absent when not
/// bracketed by the spine counts tried or when n >= N.
[[nodiscard]] std::vector<std::optional<int>> monteCarloSpinesNeeded(
    const planner::Scenario& scenario, const TradeStudyOptions& options,
    std::span<const int> robots, int hop_at_once);

/// The formula study of \p robots (each 2–8, distinct) with \p hop_at_once robots hopping.
/// With spines = montecarlo, \p mc_spines (from \ref monteCarloSpinesNeeded) is used when given,
/// else computed. Throws InputError for bad options.
[[nodiscard]] FormulaStudy runFormulaStudy(
    const planner::Scenario& scenario, const TradeStudyOptions& options,
    std::span<const int> robots, int hop_at_once,
    const std::vector<std::optional<int>>* mc_spines = nullptr);

/// One line of a sensitivity table: one choice changed from the options, the best N for each n.
struct SensitivityRow {
  std::string choice;        ///< the key changed ("normalisation", "robots", ...)
  std::string value;         ///< its value here
  bool is_default{false};    ///< the options' own value
  std::vector<int> best;     ///< per n asked for: best N (0: none)
  std::vector<double> lead;  ///< per n: the best's lead over the runner-up
  std::string note;          ///< a warning (measured: every N almost surely lost), or empty
};

/// Where the formula optimum moves as each open choice varies, one at a time.
[[nodiscard]] std::vector<SensitivityRow> formulaSensitivity(const planner::Scenario& scenario,
                                                             const TradeStudyOptions& options,
                                                             std::span<const int> robots,
                                                             std::span<const int> hop_at_once);

/// Capacities c of one spine (microspines.capacity_mean_n, eq. 10) over which one N is the
/// fittest.
struct CapacityInterval {
  double from{0.0};  ///< smallest c of the interval [N]
  double to{0.0};    ///< largest c [N]
  int best{0};       ///< the fittest N there (0: none)
};

/// Where the formula optimum moves with the spine capacity c: the study of \p robots with
/// \p hop_at_once hopping, rerun with the scenario's capacity_mean set to c = from, from + step,
/// ..., to (the capacity's own bounds are not applied), consecutive capacities with the same best
/// N merged into one interval and each change of the best located between its two samples by
/// bisection (to step / 1000). The intervals cover [from, to] in increasing c, each bound
/// where the best changes shared by its neighbours. With spines = montecarlo every capacity
/// runs its Monte Carlo. Throws InputError unless 0 < from < to and 0 < step <= to - from.
[[nodiscard]] std::vector<CapacityInterval> capacityIntervals(const planner::Scenario& scenario,
                                                              const TradeStudyOptions& options,
                                                              std::span<const int> robots,
                                                              int hop_at_once, double from,
                                                              double to, double step);

/// Which combinations of the discrete choices give the paper's optima (N = 4 with one hop at a
/// time, N = 6 with two) over N = 2–8, at the options' r, D_sep, d and accounting.
struct PaperCheck {
  int combinations{0};                ///< tried
  std::vector<std::string> matching;  ///< "min-max, whole, feasible, ladder", ...
  int best_one{0};                    ///< best N for n = 1 under the options
  int best_two{0};                    ///< best N for n = 2 under the options
};
[[nodiscard]] PaperCheck paperCheck(const planner::Scenario& scenario,
                                    const TradeStudyOptions& options);

// ---- The measured fitness -------------------------------------------------------------------

/// The formation of \p robots robots for the study: the scenario itself for its own N, else the
/// default grid with the tethers of \p scaling. Throws InputError when no valid network exists.
[[nodiscard]] planner::Scenario scenarioForRobots(const planner::Scenario& scenario, int robots,
                                                  TetherScaling scaling);

/// Whether the fixed gait's stances of one round hold on the flat wall whose grips engage
/// \p wall_spines spines (the checks planFixedGait makes, equilibrium and contingency, at the
/// start mass, without solving the hops; the stances repeat every round). When not, \p why
/// says where and why.
[[nodiscard]] bool gaitStancesHold(const planner::Scenario& scenario_n, int wall_spines,
                                   int hop_at_once, double hop_rise, std::string& why);

/// Time and propellant of the gait for one N.
struct ClimbMeasurement {
  int robots{0};
  bool feasible{false};
  std::string reason;             ///< why not (the planner's reason), when not feasible
  int groups_per_round{0};        ///< ceil(N / n): hop events per round
  double round_time{0.0};         ///< time of one round [s]
  double round_propellant{0.0};   ///< propellant of the whole formation per round [kg]
  double worst_contingency{0.0};  ///< plan: smallest contingency margin of its stances [-]
  double solve_seconds{0.0};      ///< wall time spent planning [s]
};

/// Plan (or budget) one round-trip of the gait for every N of \p robots; \p progress is told
/// after each N ("3 of 7 formations").
[[nodiscard]] std::vector<ClimbMeasurement> measureClimbs(const planner::Scenario& scenario,
                                                          const TradeStudyOptions& options,
                                                          std::span<const int> robots,
                                                          int hop_at_once,
                                                          const ProgressFn& progress = {});

/// P(the formation falls | k of the n hoppers fail to grip) for N, k = 1..n, S spines, from
/// the Monte Carlo.
struct FallTable {
  TradeLoadModel model{TradeLoadModel::kShared};
  std::vector<int> robots;
  std::vector<int> spines;
  int max_failing{1};
  /// p[(i_robot * spines.size() + i_spine) * max_failing + (k - 1)]; NaN where k >= N.
  std::vector<double> p;
  [[nodiscard]] double at(int robots, int failing, int spines) const;
};
[[nodiscard]] FallTable fallTable(const planner::Scenario& scenario,
                                  const TradeStudyOptions& options, TradeLoadModel model,
                                  std::span<const int> robots, std::span<const int> spines,
                                  int max_failing);

/// One formation size of the measured study.
struct MeasuredRow {
  int robots{0};
  bool feasible{false};
  std::string reason;
  double time{0.0};        ///< to climb the mission height [s]
  double propellant{0.0};  ///< of the whole formation for it [kg]
  int hop_events{0};       ///< hop groups on the way up [-]
  /// P(fall | k of the n hoppers miss), k = 1..n.
  std::vector<double> p_fall;
  double p_event{0.0};   ///< P(the formation falls at one hop event) [-]
  double p_loss{0.0};    ///< P(it falls on the way up) = 1 - (1 - p_event)^events [-]
  double coverage{0.0};  ///< eq. 13 [m^2] (used when coverage_in_measured)
  double n_time{0.0}, n_propellant{0.0}, n_success{0.0}, n_coverage{1.0};  ///< normalised
  double fitness{0.0};
};

struct MeasuredStudy {
  int hop_at_once{1};
  std::vector<MeasuredRow> rows;
  int best{0};
  std::vector<int> ties;
  double lead{0.0};
};

/// Score \p climbs (from \ref measureClimbs for \p hop_at_once) with the risk of \p falls.
[[nodiscard]] MeasuredStudy scoreMeasured(const TradeStudyOptions& options,
                                          std::span<const ClimbMeasurement> climbs, int hop_at_once,
                                          const FallTable& falls);

/// Where the measured optimum moves with engaged spines, grip miss probability, load model,
/// normalisation, coverage and mission height, one at a time. The climbs are reused (their
/// hops do not depend on these); with climb = plan, a formation whose gait stances do not hold
/// at another engaged_spines (\ref gaitStancesHold) is infeasible there.
[[nodiscard]] std::vector<SensitivityRow> measuredSensitivity(
    const planner::Scenario& scenario, const TradeStudyOptions& options,
    std::span<const int> robots, std::span<const int> hop_at_once,
    std::span<const std::vector<ClimbMeasurement>> climbs_per_n);

}  // namespace cliffhop::analysis
