#include "cliffhop/analysis/montecarlo.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/random.hpp"

namespace cliffhop::analysis {
namespace {

using ::testing::HasSubstr;

// A 99.9 % interval for the checks against exact probabilities: several cases run under one
// fixed seed, and a 95 % interval would miss one case in twenty by design.
constexpr double kZ999 = 3.290527;

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }
double choose(int n, int k) { return factorial(n) / (factorial(k) * factorial(n - k)); }

// Irwin–Hall CDF: P(sum of n U[0, 1] <= y) = 1/n! sum_{j=0}^{floor y} (-1)^j C(n, j) (y - j)^n.
double irwinHallCdf(int n, double y) {
  if (y <= 0.0) return 0.0;
  if (y >= n) return 1.0;
  double sum = 0.0;
  for (int j = 0; j <= static_cast<int>(std::floor(y)); ++j) {
    sum += (j % 2 ? -1.0 : 1.0) * choose(n, j) * std::pow(y - j, n);
  }
  return sum / factorial(n);
}

MonteCarloOptions row(int robots, int failing, std::vector<int> spines, std::int64_t trials) {
  MonteCarloOptions o;
  o.robots = {robots};
  o.failing = {failing};
  o.spines = std::move(spines);
  o.trials = trials;
  o.seed = 12345;
  o.threads = 2;
  return o;
}

// A pooled model holding a fixed total load, whatever the formation.
FunctionLoadModel pooledLoad(double load) {
  return FunctionLoadModel("pooled", true,
                           [load](int, formation::RobotMask) { return std::vector<double>{load}; });
}

InputError optionError(const MonteCarloOptions& o) {
  try {
    (void)runMonteCarlo(o, SharedLoadModel(3.0, 3.71));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("none");
}

TEST(WilsonInterval, HandComputedCases) {
  // z = 1.959964: z^2 = 3.841459; for n = 10 the centre is (p + 0.1920729)/1.3841459.
  const WilsonInterval none = wilsonInterval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.277532803026058, 1e-12);
  const WilsonInterval all = wilsonInterval(10, 10);
  EXPECT_NEAR(all.low, 0.722467196973942, 1e-12);
  EXPECT_EQ(all.high, 1.0);
  const WilsonInterval half = wilsonInterval(5, 10);
  EXPECT_NEAR(half.low, 0.236593089011479, 1e-12);
  EXPECT_NEAR(half.high, 0.763406910988521, 1e-12);
  const WilsonInterval one = wilsonInterval(1, 100);
  EXPECT_NEAR(one.low, 0.00176743204460965, 1e-12);
  EXPECT_NEAR(one.high, 0.0544861967490067, 1e-12);
  const WilsonInterval some = wilsonInterval(37, 1000);
  EXPECT_NEAR(some.low, 0.0269611808085064, 1e-12);
  EXPECT_NEAR(some.high, 0.0505823976048063, 1e-12);
  EXPECT_THROW((void)wilsonInterval(1, 0), std::invalid_argument);
  EXPECT_THROW((void)wilsonInterval(11, 10), std::invalid_argument);
}

TEST(FailingSets, AreTheCombinationsInMaskOrder) {
  EXPECT_EQ(failingSets(3, 1), (std::vector<formation::RobotMask>{1, 2, 4}));
  EXPECT_EQ(failingSets(4, 2), (std::vector<formation::RobotMask>{3, 5, 6, 9, 10, 12}));
  EXPECT_EQ(failingSets(8, 2).size(), 28u);
}

// P(sum of n U[1, 2] < x) = IrwinHall_n(x - n): the estimate's 99.9 % Wilson interval must hold
// the exact value, for sums of 1 to 30 spines and probabilities from 0.02 to 0.98.
TEST(MonteCarlo, IrwinHallSumsOfUniformSpines) {
  struct Case {
    int n;
    double x;
  };
  const Case cases[] = {{1, 1.3}, {2, 3.5}, {3, 3.2}, {5, 7.2}, {12, 17.1}, {12, 18.9}, {30, 45.8}};
  for (const Case& c : cases) {
    MonteCarloOptions o = row(2, 1, {c.n}, 200000);
    const MonteCarloResult r = runMonteCarlo(o, pooledLoad(c.x));
    ASSERT_EQ(r.rows.size(), 1u);
    const FailureRow& f = r.rows[0];
    const double exact = irwinHallCdf(c.n, c.x - c.n);
    const WilsonInterval w = wilsonInterval(f.failures, f.trials, kZ999);
    EXPECT_LE(w.low, exact) << "n " << c.n << " x " << c.x << " p " << f.p_fail;
    EXPECT_GE(w.high, exact) << "n " << c.n << " x " << c.x << " p " << f.p_fail;
    // The row's own 95 % interval is the Wilson interval of its counts.
    const WilsonInterval w95 = wilsonInterval(f.failures, f.trials);
    EXPECT_EQ(f.ci_low, w95.low);
    EXPECT_EQ(f.ci_high, w95.high);
    EXPECT_EQ(f.p_fail, static_cast<double>(f.failures) / static_cast<double>(f.trials));
  }
}

// A capacity range other than [1, 2]: U[0.5, 3] spines, sum of 4 below 5.
TEST(MonteCarlo, UniformOnAnyInterval) {
  MonteCarloOptions o = row(2, 1, {4}, 200000);
  o.capacity = CapacityDistribution::uniform(0.5, 3.0);
  const FailureRow f = runMonteCarlo(o, pooledLoad(5.0)).rows.at(0);
  const double exact = irwinHallCdf(4, (5.0 - 4 * 0.5) / 2.5);
  const WilsonInterval w = wilsonInterval(f.failures, f.trials, kZ999);
  EXPECT_LE(w.low, exact);
  EXPECT_GE(w.high, exact);
}

// The paper's critical spine counts on Mars with its 3 kg robots: 14 (N=2, k=1), 8 (N=6, k=1),
// 11 (N=6, k=2), 22 (N=3, k=2). "Stable": at the critical count P(fail) is above 0.5 and one
// spine more it is below, both with the 95 % interval clear of 0.5.
TEST(MonteCarlo, PaperCriticalSpineCounts) {
  const planner::Scenario mars = planner::defaultScenario();
  MonteCarloOptions o = monteCarloOptionsFor(mars);
  o.robots = {2, 3, 6};
  o.failing = {1, 2};
  o.spines = {};  // 1..40
  o.trials = 100000;
  o.seed = 7;
  o.threads = 2;
  const auto model = makeLoadModel("shared", mars);
  const MonteCarloResult r = runMonteCarlo(o, *model);
  EXPECT_EQ(r.model, "shared");
  EXPECT_EQ(r.rows.size(), 5u * 40u);  // (2,1) (3,1) (3,2) (6,1) (6,2)
  auto critical = [&](int n, int k) {
    for (const auto& c : r.critical) {
      if (c.robots == n && c.failing == k) {
        EXPECT_TRUE(c.bracketed);
        return c.spines;
      }
    }
    ADD_FAILURE() << "no critical count for " << n << ", " << k;
    return -1;
  };
  auto at = [&](int n, int k, int s) {
    for (const auto& f : r.rows) {
      if (f.robots == n && f.failing == k && f.spines == s) return f;
    }
    ADD_FAILURE() << "no row " << n << ", " << k << ", " << s;
    return FailureRow{};
  };
  const struct { int n, k, s; } paper[] = {{2, 1, 14}, {6, 1, 8}, {6, 2, 11}, {3, 2, 22}};
  for (const auto& p : paper) {
    EXPECT_EQ(critical(p.n, p.k), p.s) << "N " << p.n << " k " << p.k;
    EXPECT_GT(at(p.n, p.k, p.s).ci_low, 0.5);
    EXPECT_LT(at(p.n, p.k, p.s + 1).ci_high, 0.5);
  }
  // Far from the critical count the answer is certain.
  EXPECT_EQ(at(2, 1, 1).p_fail, 1.0);
  EXPECT_EQ(at(2, 1, 40).p_fail, 0.0);
}

TEST(MonteCarlo, SameCountsForAnyThreadCount) {
  MonteCarloOptions o;
  o.robots = {2, 4, 6};
  o.failing = {1, 2};
  o.spines = {3, 9, 14, 15, 22};
  o.trials = 50001;  // not a multiple of the block or of the lanes
  o.seed = 99;
  const SharedLoadModel model(3.0, 3.71);
  std::vector<std::int64_t> reference;
  for (int threads : {1, 2, 3, 8}) {
    o.threads = threads;
    const MonteCarloResult r = runMonteCarlo(o, model);
    std::vector<std::int64_t> counts;
    for (const auto& f : r.rows) counts.push_back(f.failures);
    if (reference.empty()) {
      reference = counts;
    } else {
      EXPECT_EQ(counts, reference) << threads << " threads";
    }
  }
  // A row's counts do not depend on the rest of the sweep either.
  MonteCarloOptions alone = row(4, 2, {14}, 50001);
  alone.seed = 99;
  const FailureRow a = runMonteCarlo(alone, model).rows.at(0);
  const MonteCarloResult all = runMonteCarlo(o, model);
  bool found = false;
  for (const auto& f : all.rows) {
    if (f.robots == 4 && f.failing == 2 && f.spines == 14) {
      EXPECT_EQ(f.failures, a.failures);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // Another seed gives other counts.
  o.seed = 100;
  std::vector<std::int64_t> other;
  for (const auto& f : runMonteCarlo(o, model).rows) other.push_back(f.failures);
  EXPECT_NE(other, reference);
}

TEST(MonteCarlo, RowsAreSortedAndPairsWithTooManyFailingSkipped) {
  MonteCarloOptions o;
  o.robots = {3, 2, 3};
  o.failing = {2, 1};
  o.spines = {5, 1};
  o.trials = 100;
  const MonteCarloResult r = runMonteCarlo(o, SharedLoadModel(3.0, 3.71));
  ASSERT_EQ(r.rows.size(), 6u);  // (2,1) (3,1) (3,2), 2 spine counts each; (2,2) skipped
  EXPECT_EQ(r.rows[0].robots, 2);
  EXPECT_EQ(r.rows[0].spines, 1);
  EXPECT_EQ(r.rows[1].spines, 5);
  EXPECT_EQ(r.rows[5].robots, 3);
  EXPECT_EQ(r.rows[5].failing, 2);
  EXPECT_EQ(r.critical.size(), 3u);
}

// Per-anchor check with a cascade, on a hand-made load table. Three robots, one spine each
// (capacity U[1, 2]), k = 1; every failing set is used for a third of the trials.
//   F = {0}: robot 1 must hold 1.25, robot 2 1.75 -> P(fall) = 0.375
//   F = {1}: robots 0 and 2 must hold 1.5 each     -> P(fall) = 0.25
//   F = {2}: robot 0 cannot hold (inf), robot 1 must hold 1 -> robot 0 lets go, robot 1 then
//            holds 1.5 alone                         -> P(fall) = 0.5
//   two failing: the last robot must hold 1.5.
// P(fall) = (0.375 + 0.25 + 0.5) / 3 = 0.375.
TEST(MonteCarlo, PerAnchorCascadeOnAHandMadeTable) {
  const double inf = std::numeric_limits<double>::infinity();
  int calls = 0;
  const FunctionLoadModel model("table", false, [&](int robots, formation::RobotMask f) {
    ++calls;
    EXPECT_EQ(robots, 3);
    switch (f) {
      case 0b001:
        return std::vector<double>{1.25, 1.75};
      case 0b010:
        return std::vector<double>{1.5, 1.5};
      case 0b100:
        return std::vector<double>{inf, 1.0};
      default:
        EXPECT_EQ(std::popcount(f), 2);
        return std::vector<double>{1.5};
    }
  });
  MonteCarloOptions o = row(3, 1, {1}, 300000);
  const FailureRow f = runMonteCarlo(o, model).rows.at(0);
  EXPECT_EQ(calls, 6);  // once per failing set of 1 or 2 robots
  const WilsonInterval w = wilsonInterval(f.failures, f.trials, kZ999);
  EXPECT_LE(w.low, 0.375) << f.p_fail;
  EXPECT_GE(w.high, 0.375) << f.p_fail;
}

// Symmetric table: each anchor of two holds 1.25, the last one 1.9:
// P = 0.25^2 + 2 * 0.25 * 0.75 * (0.65 / 0.75) = 0.3875.
TEST(MonteCarlo, PerAnchorCascadeSymmetric) {
  const FunctionLoadModel model("table", false, [](int, formation::RobotMask f) {
    return std::popcount(f) == 1 ? std::vector<double>{1.25, 1.25} : std::vector<double>{1.9};
  });
  const FailureRow f = runMonteCarlo(row(3, 1, {1}, 300000), model).rows.at(0);
  const WilsonInterval w = wilsonInterval(f.failures, f.trials, kZ999);
  EXPECT_LE(w.low, 0.3875) << f.p_fail;
  EXPECT_GE(w.high, 0.3875) << f.p_fail;
}

// With one anchor, the per-anchor path and the pooled one draw the same numbers in the same
// order: the same counts.
TEST(MonteCarlo, OneAnchorPerAnchorEqualsShared) {
  const SharedLoadModel shared(3.0, 3.71);
  const FunctionLoadModel single("single", false, [](int robots, formation::RobotMask f) {
    return std::vector<double>(static_cast<std::size_t>(robots - std::popcount(f)),
                               robots * 3.0 * 3.71);
  });
  const MonteCarloOptions o = row(2, 1, {10, 13, 14, 15, 16, 20}, 40000);
  const MonteCarloResult a = runMonteCarlo(o, shared);
  const MonteCarloResult b = runMonteCarlo(o, single);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].failures, b.rows[i].failures) << "spines " << a.rows[i].spines;
  }
  EXPECT_EQ(b.model, "single");
}

TEST(MonteCarlo, ModelErrorsAreBugsNotInput) {
  const FunctionLoadModel wrong("wrong", false, [](int, formation::RobotMask) {
    return std::vector<double>{1.0};  // one load for two anchors
  });
  EXPECT_THROW((void)runMonteCarlo(row(3, 1, {1}, 10), wrong), std::invalid_argument);
  const FunctionLoadModel nan(
      "nan", true, [](int, formation::RobotMask) { return std::vector<double>{std::nan("")}; });
  EXPECT_THROW((void)runMonteCarlo(row(3, 1, {1}, 10), nan), std::invalid_argument);
}

TEST(MonteCarlo, FixedCapacityIsCertain) {
  MonteCarloOptions o = row(2, 1, {14, 15}, 1000);
  o.capacity = CapacityDistribution::fixed(1.5);
  const MonteCarloResult r = runMonteCarlo(o, SharedLoadModel(3.0, 3.71));
  EXPECT_EQ(r.rows.at(0).p_fail, 1.0);  // 14 x 1.5 = 21 N < 22.26 N
  EXPECT_EQ(r.rows.at(1).p_fail, 0.0);  // 22.5 N holds
  EXPECT_EQ(r.critical.at(0).spines, 14);
  EXPECT_TRUE(r.critical.at(0).bracketed);
  EXPECT_EQ(o.capacity.describe(), "fixed 1.5 N");
}

// Truncated normal: one spine below x has probability (Phi(x') - Phi(lo')) / (Phi(hi') -
// Phi(lo')), with primes the standardised values.
TEST(MonteCarlo, TruncatedNormalCapacity) {
  const auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double mean = 1.4, sd = 0.3, lo = 1.0, hi = 2.0;
  MonteCarloOptions o = row(2, 1, {1}, 200000);
  o.capacity = CapacityDistribution::normal(mean, sd, lo, hi);
  for (double x : {1.1, 1.4, 1.8}) {
    const FailureRow f = runMonteCarlo(o, pooledLoad(x)).rows.at(0);
    const double exact = (cdf((x - mean) / sd) - cdf((lo - mean) / sd)) /
                         (cdf((hi - mean) / sd) - cdf((lo - mean) / sd));
    const WilsonInterval w = wilsonInterval(f.failures, f.trials, kZ999);
    EXPECT_LE(w.low, exact) << x;
    EXPECT_GE(w.high, exact) << x;
  }
  EXPECT_GT(o.capacity.expectedValue(), mean);  // truncation cuts more of the low tail
  EXPECT_LT(o.capacity.expectedValue(), 1.5);
}

TEST(MonteCarlo, ProgressRisesToOne) {
  std::vector<double> seen;
  MonteCarloOptions o = row(6, 1, {1, 20, 40}, 200000);
  o.threads = 1;
  (void)runMonteCarlo(o, SharedLoadModel(3.0, 3.71),
                      [&](double f, const std::string&) { seen.push_back(f); });
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 1.0);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], 0.0);
    EXPECT_LE(seen[i], 1.0);
    if (i > 0) {
      EXPECT_GE(seen[i], seen[i - 1]);
    }
  }
}

TEST(MonteCarlo, BadOptionsNameTheOptionAndValue) {
  struct Case {
    MonteCarloOptions o;
    std::string key;
    std::string text;
  };
  std::vector<Case> cases;
  auto add = [&](auto change, std::string key, std::string text) {
    MonteCarloOptions o = row(4, 1, {10}, 100);
    change(o);
    cases.push_back({o, std::move(key), std::move(text)});
  };
  add([](auto& o) { o.robots = {9}; }, "robots", "got 9");
  add([](auto& o) { o.robots = {1, 4}; }, "robots", "got 1");
  add([](auto& o) { o.robots = {}; }, "robots", "at least one");
  add([](auto& o) { o.failing = {4}; }, "failing", "got 4");
  add([](auto& o) { o.failing = {0}; }, "failing", "got 0");
  add([](auto& o) { o.spines = {0}; }, "spines", "got 0");
  add([](auto& o) { o.trials = 0; }, "trials", "got 0");
  add([](auto& o) { o.threads = -1; }, "threads", "got -1");
  add([](auto& o) { o.capacity = CapacityDistribution::uniform(2.0, 1.0); }, "capacity.lo",
      "got 2");
  add([](auto& o) { o.capacity = CapacityDistribution::uniform(-1.0, 1.0); }, "capacity.lo",
      "got -1");
  add([](auto& o) { o.capacity = CapacityDistribution::normal(1.5, 0.0, 1.0, 2.0); }, "capacity.sd",
      "got 0");
  add([](auto& o) { o.capacity = CapacityDistribution::normal(10.0, 0.1, 1.0, 2.0); },
      "capacity.sd", "keeps only");
  add([](auto& o) { o.capacity = CapacityDistribution::fixed(0.0); }, "capacity.value", "got 0");
  for (const Case& c : cases) {
    const InputError e = optionError(c.o);
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(c.text)) << c.key;
  }
  EXPECT_THROW(SharedLoadModel(0.0, 3.71), InputError);
  EXPECT_THROW(SharedLoadModel(3.0, -1.0), InputError);
}

TEST(LoadModels, KnownNames) {
  const planner::Scenario s = planner::defaultScenario();
  EXPECT_EQ(knownLoadModelNames().size(), 3u);
  const auto shared = makeLoadModel("shared", s);
  EXPECT_EQ(shared->name(), "shared");
  EXPECT_TRUE(shared->pooled());
  ASSERT_EQ(shared->anchorLoads(4, 0b0001).size(), 1u);
  EXPECT_DOUBLE_EQ(shared->anchorLoads(4, 0b0001)[0], 4 * 3.0 * 3.71);
  const auto tethered = makeLoadModel("tethered", s);
  EXPECT_EQ(tethered->name(), "tethered");
  EXPECT_FALSE(tethered->pooled());
  EXPECT_EQ(tethered->anchorLoads(4, 0b0001).size(), 3u);
  const auto dynamic = makeLoadModel("dynamic", s);
  EXPECT_EQ(dynamic->name(), "dynamic");
  EXPECT_FALSE(dynamic->pooled());
  try {
    (void)makeLoadModel("sharde", s);
    ADD_FAILURE() << "unknown model built";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("got 'sharde'"));
  }
}

TEST(CriticalSpines, FromRows) {
  auto r = [](int s, double p) { return FailureRow{2, 1, s, 10, 0, p, 0.0, 1.0}; };
  const std::vector<FailureRow> rows = {r(1, 1.0), r(2, 0.7), r(3, 0.2), r(4, 0.0)};
  const auto c = criticalSpines(rows);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].spines, 2);
  EXPECT_TRUE(c[0].bracketed);
  const std::vector<FailureRow> high = {r(5, 0.9), r(6, 0.8)};
  EXPECT_FALSE(criticalSpines(high)[0].bracketed);  // the answer is above the tested range
  const std::vector<FailureRow> low = {r(1, 0.1), r(2, 0.0)};
  EXPECT_EQ(criticalSpines(low)[0].spines, 0);
  EXPECT_TRUE(criticalSpines(low)[0].bracketed);
}

}  // namespace
}  // namespace cliffhop::analysis

namespace cliffhop::analysis {
namespace {

// The reproducibility contract of montecarlo.hpp, re-derived with the scalar reference
// generator: whatever SIMD code the library runs (an AVX2 clone on x86-64), it must give these
// counts bit for bit.
TEST(MonteCarlo, CountsFollowTheDocumentedLayout) {
  const int n_robots = 2, k = 1, s = 14;
  const std::int64_t trials = 10000;  // blocks of 4096, 4096 and 1808 trials
  const std::uint64_t seed = 2718;
  const double weight = n_robots * 3.0 * 3.71;
  const double lo = 1.0, hi = 2.0;
  const int n = (n_robots - k) * s;
  const double threshold = (weight - lo * n) / (hi - lo) + n;
  const std::uint64_t stream = (std::uint64_t{2} << 48) ^ (std::uint64_t{1} << 32) ^ 14;
  std::int64_t expected = 0;
  for (std::int64_t b = 0; b * kMonteCarloBlockTrials < trials; ++b) {
    const std::int64_t count =
        std::min(kMonteCarloBlockTrials, trials - b * kMonteCarloBlockTrials);
    SplitMix64 sm(blockSeed(seed, stream, static_cast<std::uint64_t>(b)));
    std::vector<Xoshiro256StarStar> lane;
    for (int l = 0; l < 16; ++l) {
      const std::uint64_t w0 = sm(), w1 = sm(), w2 = sm(), w3 = sm();
      lane.emplace_back(std::array<std::uint64_t, 4>{w0, w1, w2, w3});
    }
    for (std::int64_t base = 0; base < count; base += 16) {
      for (int l = 0; l < 16; ++l) {
        double sum = 0.0;
        for (int i = 0; i < n; ++i) sum += uniform12(lane[static_cast<std::size_t>(l)]());
        if (base + l < count && sum < threshold) ++expected;
      }
    }
  }
  MonteCarloOptions o = row(n_robots, k, {s}, trials);
  o.seed = seed;
  const FailureRow f = runMonteCarlo(o, SharedLoadModel(3.0, 3.71)).rows.at(0);
  EXPECT_EQ(f.failures, expected);
  EXPECT_GT(expected, 8000);  // P(fail) is about 0.88 here
}

}  // namespace
}  // namespace cliffhop::analysis
