#pragma once
/// \file montecarlo.hpp
/// The probability that a formation falls when some of its robots fail to grip (paper Sec. IV,
/// Figs. 12–13), estimated by Monte Carlo over the spine capacities.
///
/// A trial: N robots, k of them (a failing set F, a formation::RobotMask) not gripping; each of
/// the N - k anchored robots engages S spines whose capacities are drawn independently. The
/// loads the anchors must hold depend only on the formation and on F, not on the draws, so a
/// \ref LoadModel computes them once per failing set and each trial only draws capacities:
///
/// - a *pooled* model gives one requirement for all anchors together: the formation falls
///   when the sum of the (N - k) S spine capacities is below it. The paper's `shared` model
///   (\ref SharedLoadModel) is this, with the weight N m g of the whole formation;
/// - a *per-anchor* model gives each anchored robot its own load (from tether statics, or the
///   peak of a dynamic catch): an anchor whose S spines hold less than its load lets go, the
///   loads of the smaller set of anchors are looked up again, and so on (a cascade); the
///   formation falls when no anchor is left or a load is infinite.
///
/// Trials of a (N, k, S) row are split into blocks of \ref kMonteCarloBlockTrials; block b
/// draws from its own generator seeded from (seed, row, b), so the counts depend only on the
/// seed and the row — never on the thread count nor on the other rows of the sweep. Trial t of
/// a row takes the failing set number t mod C(N, k) (sets in increasing bit-mask order): every
/// failing set is weighted equally.
///
/// The exact layout, which a seed's counts depend on (tests re-derive it with the scalar
/// generator): block b of row (N, k, S) uses Xoshiro256StarStarLanes<16> seeded with
/// blockSeed(seed, N << 48 ^ k << 32 ^ S, b); its trials go in groups of 16, trial j of the block
/// on lane j mod 16, and each group draws all (N - k) S capacities of every lane (anchor by
/// anchor, in increasing robot index), partial last groups included. The row's load model and
/// capacity distribution do not enter the seeding: two models see the same draws.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cliffhop/core/progress.hpp"
#include "cliffhop/formation/tether_network.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::analysis {

/// Trials per block of a row (each block has its own generator). Part of the reproducibility
/// contract: changing it changes the counts a seed gives.
inline constexpr std::int64_t kMonteCarloBlockTrials = 4096;

/// z of a two-sided 95 % interval.
inline constexpr double kZ95 = 1.959964;

/// Loads the anchored robots must hold, for each failing set. Implementations must be
/// thread-compatible (const calls), though \ref runMonteCarlo calls them from one thread only.
class LoadModel {
 public:
  virtual ~LoadModel() = default;
  /// Short name ("shared", "tethered", ...), echoed in outputs.
  [[nodiscard]] virtual std::string name() const = 0;
  /// True: one requirement for the sum of all anchors' capacities. False: one per anchor.
  [[nodiscard]] virtual bool pooled() const = 0;
  /// The required loads [N] when the robots in \p failing (never all of them) do not grip
  /// in a formation of \p robots: a pooled model returns one value; a per-anchor model returns
  /// one per anchored robot, in increasing robot index. +infinity means the formation cannot
  /// be held at all by those anchors.
  [[nodiscard]] virtual std::vector<double> anchorLoads(int robots,
                                                        formation::RobotMask failing) const = 0;
};

/// The paper's model: the N - k anchors together hold the weight N m g of the whole formation,
/// shared equally, so only the total of their spine capacities matters (pooled).
class SharedLoadModel final : public LoadModel {
 public:
  /// \p robot_mass [kg] and \p gravity [m/s^2], both > 0 (InputError otherwise).
  SharedLoadModel(double robot_mass, double gravity);
  [[nodiscard]] std::string name() const override { return "shared"; }
  [[nodiscard]] bool pooled() const override { return true; }
  [[nodiscard]] std::vector<double> anchorLoads(int robots,
                                                formation::RobotMask failing) const override;
  /// The weight of one robot, m g [N].
  [[nodiscard]] double robotWeight() const noexcept { return mass_ * gravity_; }

 private:
  double mass_;
  double gravity_;
};

/// A load model from a function, for models computed elsewhere and for tests.
using AnchorLoadFunction =
    std::function<std::vector<double>(int robots, formation::RobotMask failing)>;

/// \ref LoadModel over an \ref AnchorLoadFunction.
class FunctionLoadModel final : public LoadModel {
 public:
  FunctionLoadModel(std::string name, bool pooled, AnchorLoadFunction loads)
      : name_(std::move(name)), pooled_(pooled), loads_(std::move(loads)) {}
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] bool pooled() const override { return pooled_; }
  [[nodiscard]] std::vector<double> anchorLoads(int robots,
                                                formation::RobotMask failing) const override {
    return loads_(robots, failing);
  }

 private:
  std::string name_;
  bool pooled_;
  AnchorLoadFunction loads_;
};

/// Names of the load models cliffhop knows: shared, tethered, dynamic.
[[nodiscard]] std::span<const std::string_view> knownLoadModelNames();

/// The load model called \p name for \p scenario: shared (\ref SharedLoadModel), tethered or
/// dynamic (TetherLoadModel of tether_load_model.hpp, with its default options). Throws
/// InputError (key "model") for an unknown name.
[[nodiscard]] std::unique_ptr<LoadModel> makeLoadModel(std::string_view name,
                                                       const planner::Scenario& scenario);

/// How the holding force of one engaged spine is distributed.
struct CapacityDistribution {
  enum class Kind {
    kUniform,  ///< uniform on [lo, hi] (the paper: [1, 2] N)
    kNormal,   ///< normal(mean, sd) truncated to [lo, hi]
    kFixed,    ///< every spine holds exactly `mean`
  };
  Kind kind{Kind::kUniform};
  double lo{1.0};    ///< uniform: lower end; normal: truncation's lower end [N]
  double hi{2.0};    ///< uniform: upper end; normal: truncation's upper end [N]
  double mean{1.5};  ///< normal: mean before truncation; fixed: the capacity [N]
  double sd{0.25};   ///< normal: standard deviation before truncation [N]

  [[nodiscard]] static CapacityDistribution uniform(double lo, double hi) {
    return {Kind::kUniform, lo, hi, 0.5 * (lo + hi), 0.0};
  }
  [[nodiscard]] static CapacityDistribution normal(double mean, double sd, double lo, double hi) {
    return {Kind::kNormal, lo, hi, mean, sd};
  }
  [[nodiscard]] static CapacityDistribution fixed(double value) {
    return {Kind::kFixed, value, value, value, 0.0};
  }

  /// "uniform", "normal" or "fixed".
  [[nodiscard]] std::string name() const;
  /// For people: "uniform [1, 2] N", "normal(1.5, 0.25) in [1, 2] N", "fixed 1.5 N".
  [[nodiscard]] std::string describe() const;
  /// Mean of one spine's capacity (of the truncated distribution for normal) [N].
  [[nodiscard]] double expectedValue() const;
  /// Throws InputError (key "capacity.lo", "capacity.sd", ...) naming the bad value.
  void validate() const;
};

/// Names of the capacity distributions: uniform, normal, fixed.
[[nodiscard]] std::span<const std::string_view> capacityDistributionNames();

/// Called with the fraction done, in [0, 1], from the thread that called \ref runMonteCarlo,
/// at most about every 0.1 s and once with 1 at the end.

/// What to estimate.
struct MonteCarloOptions {
  std::vector<int> robots{2, 3, 4, 5, 6};  ///< formation sizes N, each 2–8
  std::vector<int> failing{1};      ///< robots failing to grip k; pairs with k >= N are skipped
  std::vector<int> spines{};        ///< engaged spines per anchored robot S (empty: 1–40)
  std::int64_t trials{100000};      ///< trials per (N, k, S) row
  std::uint64_t seed{1};            ///< the one seed of the whole run
  int threads{0};                   ///< worker threads; 0 for all hardware threads
  CapacityDistribution capacity{};  ///< one spine's capacity

  /// Throws InputError naming the option ("robots", "failing", "spines", "trials",
  /// "threads", "capacity.*") and its value.
  void validate() const;
  /// Validated, with the lists sorted and without repeats and spines 1–40 when empty.
  [[nodiscard]] MonteCarloOptions normalized() const;
};

/// The defaults for \p scenario: capacity uniform over its microspines.capacity_n.
[[nodiscard]] MonteCarloOptions monteCarloOptionsFor(const planner::Scenario& scenario);

/// One estimate: P(fail) for N robots, k failing, S spines per anchor.
struct FailureRow {
  int robots{0};
  int failing{0};
  int spines{0};
  std::int64_t trials{0};
  std::int64_t failures{0};
  double p_fail{0.0};   ///< failures / trials
  double ci_low{0.0};   ///< 95 % Wilson interval
  double ci_high{0.0};  ///< 95 % Wilson interval
};

/// The critical number of spines for (N, k): the largest tested S with P(fail) >= 0.5, 0 when
/// none reaches it.
struct CriticalSpines {
  int robots{0};
  int failing{0};
  int spines{0};
  /// True when the tested counts pin it down: a larger S was tested and gave P(fail) < 0.5
  /// (or, for spines = 0, S = 1 was tested).
  bool bracketed{false};
};

/// The whole answer: rows in increasing (robots, failing, spines), critical counts in
/// increasing (robots, failing).
struct MonteCarloResult {
  std::string model;
  std::vector<FailureRow> rows;
  std::vector<CriticalSpines> critical;
};

/// A two-sided Wilson score interval.
struct WilsonInterval {
  double low{0.0};
  double high{1.0};
};

/// Wilson interval of \p successes in \p trials (> 0): centre (p + z^2/2n)/(1 + z^2/n),
/// half-width z sqrt(p(1-p)/n + z^2/4n^2)/(1 + z^2/n), clipped to [0, 1] (exactly 0 at p = 0,
/// exactly 1 at p = 1).
[[nodiscard]] WilsonInterval wilsonInterval(std::int64_t successes, std::int64_t trials,
                                            double z = kZ95);

/// Critical spine counts of \p rows, one per (robots, failing) present.
[[nodiscard]] std::vector<CriticalSpines> criticalSpines(std::span<const FailureRow> rows);

/// The failing sets of k among N robots, in increasing bit-mask order (C(N, k) of them).
[[nodiscard]] std::vector<formation::RobotMask> failingSets(int robots, int failing);

/// Estimate every row of \p options under \p model. Throws InputError for bad options, and
/// std::invalid_argument when \p model returns a load vector of the wrong size or a NaN.
[[nodiscard]] MonteCarloResult runMonteCarlo(const MonteCarloOptions& options,
                                             const LoadModel& model,
                                             const ProgressFn& progress = {});

}  // namespace cliffhop::analysis
