#include "cliffhop/analysis/trade_study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>

#include "cliffhop/analysis/montecarlo.hpp"
#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/hop/burn_coast.hpp"

namespace cliffhop::analysis {
namespace {

const std::vector<int> kPaperRobots = {2, 3, 4, 5, 6, 7, 8};

const FormulaRow& rowOf(const FormulaStudy& st, int robots) {
  for (const auto& r : st.rows) {
    if (r.robots == robots) return r;
  }
  throw std::logic_error("no row");
}

/// Area of the union of discs of radius r at the (x, z) of \p centres, by integrating over x
/// the length of the union of the chords: an independent check of eq. 13.
double unionArea(const std::vector<Eigen::Vector3d>& centres, double r) {
  double x0 = 1e300, x1 = -1e300;
  for (const auto& c : centres) {
    x0 = std::min(x0, c.x() - r);
    x1 = std::max(x1, c.x() + r);
  }
  const int steps = 200000;
  const double h = (x1 - x0) / steps;
  double area = 0.0;
  std::vector<std::pair<double, double>> chords;
  for (int i = 0; i < steps; ++i) {
    const double x = x0 + (i + 0.5) * h;  // midpoint rule
    chords.clear();
    for (const auto& c : centres) {
      const double dx = x - c.x();
      if (std::abs(dx) >= r) continue;
      const double half = std::sqrt(r * r - dx * dx);
      chords.emplace_back(c.z() - half, c.z() + half);
    }
    std::sort(chords.begin(), chords.end());
    double covered = 0.0, lo = -1e300, hi = -1e300;
    for (const auto& [a, b] : chords) {
      if (a > hi) {
        covered += hi - lo;
        lo = a;
        hi = b;
      } else {
        hi = std::max(hi, b);
      }
    }
    covered += hi - lo;
    area += covered * h;
  }
  return area;
}

// ---- The equations ----------------------------------------------------------------------------

TEST(TradeStudyEquations, SpinesNeededIsEquation10) {
  // S = N m g / (1.5 (N - n)), m = 3 kg, g = 3.71 m/s^2: m g / 1.5 = 7.42 N per spine.
  EXPECT_NEAR(spinesNeeded(2, 1, 3.0, 3.71, 1.5), 14.84, 1e-12);
  EXPECT_NEAR(spinesNeeded(4, 1, 3.0, 3.71, 1.5), 7.42 * 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(spinesNeeded(6, 2, 3.0, 3.71, 1.5), 11.13, 1e-12);
  EXPECT_NEAR(spinesNeeded(3, 2, 3.0, 3.71, 1.5), 22.26, 1e-12);
  EXPECT_TRUE(std::isinf(spinesNeeded(2, 2, 3.0, 3.71, 1.5)));
  // More robots share the weight among more anchors: fewer spines each; more hopping, more.
  for (int n = 1; n <= 2; ++n) {
    for (int robots = n + 2; robots <= 8; ++robots) {
      EXPECT_LT(spinesNeeded(robots, n, 3.0, 3.71, 1.5),
                spinesNeeded(robots - 1, n, 3.0, 3.71, 1.5));
    }
  }
  EXPECT_GT(spinesNeeded(5, 2, 3.0, 3.71, 1.5), spinesNeeded(5, 1, 3.0, 3.71, 1.5));
}

TEST(TradeStudyEquations, LensAreaAgreesWithQuadratureAndItsLimits) {
  const double r = 1.3;
  EXPECT_NEAR(lensArea(r, 0.0), kPi * r * r, 1e-12);
  EXPECT_DOUBLE_EQ(lensArea(r, 2.0 * r), 0.0);
  EXPECT_DOUBLE_EQ(lensArea(r, 3.0 * r), 0.0);
  // d = r: r^2 (2 pi / 3 - sqrt(3) / 2).
  EXPECT_NEAR(lensArea(r, r), r * r * (2.0 * kPi / 3.0 - std::sqrt(3.0) / 2.0), 1e-12);
  for (double d : {0.3, 1.0, 1.5, 2.2}) {
    // Two discs: union = 2 pi r^2 - lens.
    const std::vector<Eigen::Vector3d> two = {{0.0, 0.0, 0.0}, {d, 0.0, 0.0}};
    EXPECT_NEAR(2.0 * kPi * r * r - lensArea(r, d), unionArea(two, r), 1e-6) << d;
  }
  // The lens shrinks as the discs part.
  for (double d = 0.1; d < 2.0 * r; d += 0.1) EXPECT_LT(lensArea(r, d), lensArea(r, d - 0.1));
}

TEST(TradeStudyEquations, LadderCountsTheNeighboursOfTheDefaultGrid) {
  for (int robots = 2; robots <= 8; ++robots) {
    const auto p = formation::FormationParams::defaultPositions(robots);
    int neighbours = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) neighbours += (p[i] - p[j]).norm() < 1.6;
    }
    EXPECT_EQ(overlapCount(OverlapModel::kLadder, robots, 0), neighbours) << robots;
    EXPECT_EQ(overlapCount(OverlapModel::kNone, robots, 0), 0);
    EXPECT_EQ(overlapCount(OverlapModel::kChain, robots, 0), robots - 1);
    EXPECT_EQ(overlapCount(OverlapModel::kAllPairs, robots, 0), robots * (robots - 1) / 2);
    EXPECT_EQ(overlapCount(OverlapModel::kRing, robots, 0), robots == 2 ? 1 : robots);
    EXPECT_EQ(overlapCount(OverlapModel::kFixed, robots, 7), 7);
  }
}

TEST(TradeStudyEquations, CoverageIsTheUnionOfTheGridsDiscsWhereOnlyNeighboursOverlap) {
  // r = 1 m on the 1.5 m grid: neighbours overlap, diagonals (2.12 m) do not, so no point is in
  // three discs and eq. 13 with the ladder's M is exact.
  for (int robots = 2; robots <= 8; ++robots) {
    const double a = areaCoverage(robots, 1.0, 1.5, overlapCount(OverlapModel::kLadder, robots, 0));
    EXPECT_NEAR(a, unionArea(formation::FormationParams::defaultPositions(robots), 1.0), 1e-5)
        << robots;
  }
  EXPECT_NEAR(areaCoverage(5, 0.7, 1.5, 3), 5 * kPi * 0.49, 1e-12);  // D >= 2r: no overlap
  EXPECT_DOUBLE_EQ(areaCoverage(8, 5.0, 0.5, 28), 0.0);  // pairwise undercount floored at 0
}

TEST(TradeStudyEquations, CommsLinksAreThePairs) {
  const int expected[] = {1, 3, 6, 10, 15, 21, 28};
  for (int robots = 2; robots <= 8; ++robots) EXPECT_EQ(commsLinks(robots), expected[robots - 2]);
}

// ---- Normalisation ---------------------------------------------------------------------------

TEST(TradeStudyNormalise, MinMaxMapsTheWorstToZeroAndTheBestToOne) {
  const std::vector<std::optional<double>> v = {3.0, 1.0, std::nullopt, 2.0, 5.0};
  const auto b = normalise(v, Sense::kBenefit, Normalisation::kMinMax);
  EXPECT_DOUBLE_EQ(b[0], 0.5);
  EXPECT_DOUBLE_EQ(b[1], 0.0);
  EXPECT_DOUBLE_EQ(b[2], 0.0);  // outside the range: unfit
  EXPECT_DOUBLE_EQ(b[3], 0.25);
  EXPECT_DOUBLE_EQ(b[4], 1.0);
  const auto c = normalise(v, Sense::kCost, Normalisation::kMinMax);
  EXPECT_DOUBLE_EQ(c[1], 1.0);
  EXPECT_DOUBLE_EQ(c[4], 0.0);
  EXPECT_DOUBLE_EQ(c[2], 0.0);
  // Min-max does not see units or offsets: an affine change leaves it alone.
  std::vector<std::optional<double>> w;
  for (const auto& x : v) w.push_back(x ? std::optional<double>(7.0 * *x + 40.0) : std::nullopt);
  const auto bw = normalise(w, Sense::kBenefit, Normalisation::kMinMax);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(bw[i], b[i], 1e-15);
}

TEST(TradeStudyNormalise, DivideByMaxAndRatioToBest) {
  const std::vector<std::optional<double>> v = {4.0, 1.0, 2.0};
  const auto db = normalise(v, Sense::kBenefit, Normalisation::kDivideByMax);
  const auto dc = normalise(v, Sense::kCost, Normalisation::kDivideByMax);
  const auto rc = normalise(v, Sense::kCost, Normalisation::kRatioToBest);
  EXPECT_DOUBLE_EQ(db[1], 0.25);
  EXPECT_DOUBLE_EQ(dc[0], 0.0);
  EXPECT_DOUBLE_EQ(dc[1], 0.75);
  EXPECT_DOUBLE_EQ(rc[0], 0.25);
  EXPECT_DOUBLE_EQ(rc[2], 0.5);
  EXPECT_DOUBLE_EQ(rc[1], 1.0);
  // Both are scale-free: a change of unit leaves them alone.
  const std::vector<std::optional<double>> s = {40.0, 10.0, 20.0};
  const auto ds = normalise(s, Sense::kCost, Normalisation::kDivideByMax);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(ds[i], dc[i], 1e-15);
}

TEST(TradeStudyNormalise, AFlatCharacteristicScoresOneEverywhere) {
  const std::vector<std::optional<double>> v = {254.0, 254.0 * (1 + 1e-15), std::nullopt};
  for (auto how :
       {Normalisation::kMinMax, Normalisation::kDivideByMax, Normalisation::kRatioToBest}) {
    for (auto sense : {Sense::kCost, Sense::kBenefit}) {
      const auto n = normalise(v, sense, how);
      EXPECT_EQ(n[0], 1.0);
      EXPECT_EQ(n[1], 1.0);
      EXPECT_EQ(n[2], 0.0);
    }
  }
}

// ---- The formula study -----------------------------------------------------------------------

TEST(TradeStudyFormula, RawValuesAreThePapersNumbers) {
  const planner::Scenario s = planner::defaultScenario();
  const FormulaStudy st = runFormulaStudy(s, TradeStudyOptions{}, kPaperRobots, 1);
  const FormulaRow& four = rowOf(st, 4);
  // Sec. V: 4 robots, 1 kg each, one at a time: 254 m in 1200 s (200 hops of 1.5 s each).
  EXPECT_NEAR(four.raw.distance, 254.0, 1e-9);
  EXPECT_NEAR(four.raw.time, 1200.0, 1.0);
  // Eq. 12: time grows as ceil(N / n) from one robot's 200 hops.
  for (const auto& r : st.rows) EXPECT_NEAR(r.raw.time, four.raw.time * r.robots / 4.0, 1e-6);
  const FormulaStudy two = runFormulaStudy(s, TradeStudyOptions{}, kPaperRobots, 2);
  EXPECT_NEAR(rowOf(two, 5).raw.time, four.raw.time * 3.0 / 4.0, 1e-6);
  EXPECT_NEAR(rowOf(two, 6).raw.time, four.raw.time * 3.0 / 4.0, 1e-6);
  // Whole spines: ceil(7.42 N / (N - 1)) = 15, 12, 10, 10, 9, 9, 9.
  const double whole[] = {15, 12, 10, 10, 9, 9, 9};
  for (int robots = 2; robots <= 8; ++robots) {
    EXPECT_EQ(rowOf(st, robots).raw.spines, whole[robots - 2]) << robots;
  }
  TradeStudyOptions formula;
  formula.spines = SpineCountSource::kFormula;
  EXPECT_NEAR(rowOf(runFormulaStudy(s, formula, kPaperRobots, 1), 5).raw.spines, 9.275, 1e-12);
}

TEST(TradeStudyFormula, HandComputedFitnessMinMaxLinearCoverage) {
  // n = 1, eq. 10 as printed, min-max, M = 0. By hand from the formulas:
  // S' = (2 - N/(N-1)) / (2 - 8/7), T' = (8 - N)/6, A' = (N - 2)/6, L' = (28 - C(N,2))/27, D' = 1.
  TradeStudyOptions o;
  o.spines = SpineCountSource::kFormula;
  o.overlaps = OverlapModel::kNone;
  const FormulaStudy st = runFormulaStudy(planner::defaultScenario(), o, kPaperRobots, 1);
  for (int robots = 2; robots <= 8; ++robots) {
    const double sp = (2.0 - robots / (robots - 1.0)) / (2.0 - 8.0 / 7.0);
    const double t = (8.0 - robots) / 6.0;
    const double a = (robots - 2.0) / 6.0;
    const double l = (28.0 - robots * (robots - 1) / 2.0) / 27.0;
    const FormulaRow& r = rowOf(st, robots);
    EXPECT_NEAR(r.normalised.spines, sp, 1e-12);
    EXPECT_NEAR(r.normalised.time, t, 1e-4);  // the budget's hop is 1.4995 s, not 1.5 s
    EXPECT_NEAR(r.normalised.area, a, 1e-12);
    EXPECT_NEAR(r.normalised.links, l, 1e-12);
    EXPECT_EQ(r.normalised.distance, 1.0);
    EXPECT_NEAR(r.fitness, sp * t * a * l, 1e-4);
  }
  // N = 5: 0.875 x 0.5 x 0.5 x 2/3 = 0.14583: the notes' N = 5, not the paper's N = 4.
  EXPECT_NEAR(rowOf(st, 5).fitness, 0.875 * 0.5 * 0.5 * 2.0 / 3.0, 1e-4);
  EXPECT_EQ(st.best, 5);
  EXPECT_EQ(rowOf(st, 2).fitness, 0.0);
  EXPECT_EQ(rowOf(st, 8).fitness, 0.0);
}

TEST(TradeStudyFormula, WhichChoicesGiveThePapersOptima) {
  const planner::Scenario s = planner::defaultScenario();
  // The notes' reading: min-max, area linear in N, the 2-robot system in the ranges of the
  // characteristics it has: N = 5 and N = 4.
  TradeStudyOptions notes;
  notes.spines = SpineCountSource::kFormula;
  notes.overlaps = OverlapModel::kNone;
  notes.range_over = NormalisationRange::kAll;
  EXPECT_EQ(runFormulaStudy(s, notes, kPaperRobots, 1).best, 5);
  EXPECT_EQ(runFormulaStudy(s, notes, kPaperRobots, 2).best, 4);
  // Whole spines and only feasible systems in the ranges: the paper's N = 4 and N = 6.
  const TradeStudyOptions defaults;
  EXPECT_EQ(runFormulaStudy(s, defaults, kPaperRobots, 1).best, 4);
  EXPECT_EQ(runFormulaStudy(s, defaults, kPaperRobots, 2).best, 6);
  // Hand check of n = 2 under the defaults at N = 6: S = 12 of 10..23 -> 11/13; T = 3 groups of
  // 2..4 -> 1/2; A ladder (7 lenses); L = 15 of 3..28 -> 13/25.
  const FormulaStudy two = runFormulaStudy(s, defaults, kPaperRobots, 2);
  const FormulaRow& six = rowOf(two, 6);
  EXPECT_EQ(six.raw.spines, 12.0);
  EXPECT_NEAR(six.normalised.spines, 11.0 / 13.0, 1e-12);
  EXPECT_NEAR(six.normalised.time, 0.5, 1e-9);
  EXPECT_NEAR(six.normalised.links, 13.0 / 25.0, 1e-12);
  const double a3 = areaCoverage(3, 1.0, 1.5, 2), a8 = areaCoverage(8, 1.0, 1.5, 10);
  EXPECT_NEAR(six.normalised.area, (areaCoverage(6, 1.0, 1.5, 7) - a3) / (a8 - a3), 1e-12);
  EXPECT_FALSE(rowOf(two, 2).feasible);
  EXPECT_EQ(rowOf(two, 2).fitness, 0.0);

  const PaperCheck check = paperCheck(s, defaults);
  EXPECT_EQ(check.combinations, 90);
  EXPECT_EQ(check.best_one, 4);
  EXPECT_EQ(check.best_two, 6);
  const std::set<std::string> matching(check.matching.begin(), check.matching.end());
  EXPECT_TRUE(matching.count("min-max, whole, feasible, ladder"));
  EXPECT_FALSE(matching.count("min-max, formula, feasible, ladder"));
  for (const auto& m : check.matching) EXPECT_EQ(m.rfind("min-max", 0), 0u) << m;
}

TEST(TradeStudyFormula, MonotoneWhereThePhysicsSaysSoAndNormalisedInRange) {
  const planner::Scenario s = planner::defaultScenario();
  for (auto how :
       {Normalisation::kMinMax, Normalisation::kDivideByMax, Normalisation::kRatioToBest}) {
    for (int n = 1; n <= 3; ++n) {
      TradeStudyOptions o;
      o.normalisation = how;
      o.overlaps = OverlapModel::kNone;
      const FormulaStudy st = runFormulaStudy(s, o, kPaperRobots, n);
      const FormulaRow* prev = nullptr;
      for (const auto& r : st.rows) {
        for (double x : {r.normalised.spines, r.normalised.distance, r.normalised.time,
                         r.normalised.area, r.normalised.links, r.fitness}) {
          EXPECT_GE(x, 0.0);
          EXPECT_LE(x, 1.0);
        }
        EXPECT_EQ(r.feasible, r.robots > n);
        if (!r.feasible) {
          EXPECT_EQ(r.fitness, 0.0);
        }
        if (prev != nullptr && prev->feasible) {
          EXPECT_LE(r.raw.spines, prev->raw.spines);  // more anchors share the weight
          EXPECT_GE(r.raw.time, prev->raw.time);      // more groups take turns
          EXPECT_GT(r.raw.area, prev->raw.area);      // more instruments
          EXPECT_GT(r.raw.links, prev->raw.links);
          EXPECT_DOUBLE_EQ(r.raw.distance, prev->raw.distance);  // eq. 11: the same for all N
          EXPECT_GE(r.normalised.spines, prev->normalised.spines);
          EXPECT_LE(r.normalised.time, prev->normalised.time);
        }
        prev = &r;
      }
    }
  }
}

TEST(TradeStudyFormula, MonteCarloSpinesAreFigures12And13PlusOne) {
  // The paper's critical counts (largest S with P(fall) >= 0.5): 14 for 2 robots and 8 for 6
  // when one fails; 11 for 6 and 22 for 3 when two fail. The spines needed are one more.
  const planner::Scenario s = planner::defaultScenario();
  TradeStudyOptions o;
  const std::vector<int> robots = {2, 3, 6};
  const auto one = monteCarloSpinesNeeded(s, o, robots, 1);
  ASSERT_TRUE(one[0] && one[2]);
  EXPECT_EQ(*one[0], 15);
  EXPECT_EQ(*one[2], 9);
  const auto two = monteCarloSpinesNeeded(s, o, robots, 2);
  EXPECT_FALSE(two[0]);
  ASSERT_TRUE(two[1] && two[2]);
  EXPECT_EQ(*two[1], 23);
  EXPECT_EQ(*two[2], 12);
  // And they agree with the Monte Carlo's own critical counts of the same seed.
  MonteCarloOptions mc = monteCarloOptionsFor(s);
  mc.robots = {2, 6};
  mc.failing = {1};
  mc.spines = {};
  mc.trials = o.trials;
  mc.seed = o.seed;
  const SharedLoadModel shared(s.robot.mass, s.body.surface_gravity);
  const MonteCarloResult r = runMonteCarlo(mc, shared);
  EXPECT_EQ(r.critical[0].spines + 1, *one[0]);
  EXPECT_EQ(r.critical[1].spines + 1, *one[2]);
}

TEST(TradeStudyFormula, CapacityIntervalsAreWhereEachSizeIsFittest) {
  const planner::Scenario s = planner::defaultScenario();
  const TradeStudyOptions o;
  auto bestAt = [&](double c) {
    planner::Scenario sc = s;
    sc.microspines.capacity_mean = c;
    return runFormulaStudy(sc, o, kPaperRobots, 1).best;
  };
  const double step = 0.01;
  const auto iv = capacityIntervals(s, o, kPaperRobots, 1, 0.8, 2.0, step);
  ASSERT_GE(iv.size(), 3U);
  // They tile [0.8, 2.0], neighbours differ, and each is what the study gives inside it and
  // just inside its bounds.
  EXPECT_EQ(iv.front().from, 0.8);
  EXPECT_EQ(iv.back().to, 2.0);
  for (std::size_t i = 0; i < iv.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_LE(iv[i].from, iv[i].to);
    if (i + 1 < iv.size()) {
      EXPECT_EQ(iv[i].to, iv[i + 1].from);
      EXPECT_NE(iv[i].best, iv[i + 1].best);
    }
    EXPECT_EQ(bestAt(0.5 * (iv[i].from + iv[i].to)), iv[i].best);
    if (i > 0) {
      EXPECT_EQ(bestAt(iv[i].from + step * 2e-3), iv[i].best);
    }
    if (i + 1 < iv.size()) {
      EXPECT_EQ(bestAt(iv[i].to - step * 2e-3), iv[i].best);
    }
  }
  auto intervalOf = [&](double c) {
    return std::find_if(iv.begin(), iv.end(),
                        [c](const auto& v) { return c >= v.from && c <= v.to; });
  };
  // The paper's 1.5 N gives N = 4; 1.4 and 1.6 N give 5.
  const auto paper = intervalOf(1.5);
  ASSERT_NE(paper, iv.end());
  EXPECT_EQ(paper->best, 4);
  EXPECT_EQ(intervalOf(1.4)->best, 5);
  EXPECT_EQ(intervalOf(1.6)->best, 5);
  // There N = 4 wins from where eq. 10 gives it 10 whole spines, c = 4 m g / (3 x 10), to
  // where it gives N = 5 9, c = 5 m g / (4 x 9).
  const double mg = s.robot.mass * s.body.surface_gravity;
  EXPECT_NEAR(paper->from, 4.0 * mg / 30.0, step * 1e-3);
  EXPECT_NEAR(paper->to, 5.0 * mg / 36.0, step * 1e-3);

  EXPECT_THROW((void)capacityIntervals(s, o, kPaperRobots, 1, 2.0, 0.8, step), InputError);
  EXPECT_THROW((void)capacityIntervals(s, o, kPaperRobots, 1, 0.8, 2.0, 0.0), InputError);
  EXPECT_THROW((void)capacityIntervals(s, o, kPaperRobots, 1, 0.8, 2.0, 5.0), InputError);
}

TEST(TradeStudyFormula, SensitivityRowsChangeOneChoiceEach) {
  const planner::Scenario s = planner::defaultScenario();
  const std::vector<int> hop = {1, 2};
  const auto rows = formulaSensitivity(s, TradeStudyOptions{}, kPaperRobots, hop);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().best, (std::vector<int>{4, 6}));
  int defaults = 0;
  for (const auto& r : rows) {
    ASSERT_EQ(r.best.size(), 2u);
    if (r.is_default && r.choice != "(the options)") {
      ++defaults;
      EXPECT_EQ(r.best, rows.front().best) << r.choice << " " << r.value;
    }
    if (r.choice == "normalisation" && r.value == "ratio-to-best") {
      EXPECT_EQ(r.best[0], 2);
    }
    if (r.choice == "spines" && r.value == "formula") {
      EXPECT_EQ(r.best[0], 5);
    }
    if (r.choice == "range_over" && r.value == "all") {
      EXPECT_EQ(r.best[1], 4);
    }
  }
  EXPECT_EQ(defaults, 8);  // every swept choice shows the options' own value once
}

// ---- Options ---------------------------------------------------------------------------------

TEST(TradeStudyOptionsIo, SettingsAreCheckedAndNamed) {
  TradeStudyOptions o;
  const std::vector<std::pair<std::string, std::string>> good = {{"normalisation", "divide-by-max"},
                                                                 {"instrument_range_m", "2.5"},
                                                                 {"plan_rounds", "3"},
                                                                 {"coverage_in_measured", "true"}};
  applyTradeStudySettings(o, good, "test");
  EXPECT_EQ(o.normalisation, Normalisation::kDivideByMax);
  EXPECT_EQ(o.instrument_range, 2.5);
  EXPECT_EQ(o.plan_rounds, 3);
  EXPECT_TRUE(o.coverage_in_measured);
  auto fails = [&](std::string key, std::string value, const std::string& message) {
    TradeStudyOptions p;
    const std::vector<std::pair<std::string, std::string>> bad = {{key, value}};
    try {
      applyTradeStudySettings(p, bad, "test");
      ADD_FAILURE() << key << "=" << value << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  fails("instrument_range_m", "-1", "must be > 0 m, got -1");
  fails("separation_m", ".nan", "must be > 0");
  fails("normalisation", "minmax", "must be one of min-max, divide-by-max, ratio-to-best");
  fails("grip_miss", "1.5", "must be in [0, 1]");
  fails("trials", "10", "must be in [100, 100000000]");
  fails("overlap_count", "3", "is only read with overlaps: fixed");
  fails("instrument_rang_m", "1", "did you mean 'instrument_range_m'");
  // The table lists every key with its range; JSON round-trips.
  const auto table = tradeStudyOptionTable(o);
  EXPECT_EQ(table.size(), 18u);
  EXPECT_EQ(table[0].range, "min-max | divide-by-max | ratio-to-best");
  const nlohmann::ordered_json j = toJson(o);
  std::vector<std::pair<std::string, std::string>> back;
  for (const auto& [k, v] : j.items()) {
    back.emplace_back(k, v.is_string() ? v.get<std::string>() : v.dump());
  }
  TradeStudyOptions q;
  applyTradeStudySettings(q, back, "json");
  EXPECT_EQ(toJson(q), j);
}

TEST(TradeStudyOptionsIo, AFileOfOptions) {
  const auto path = std::filesystem::temp_directory_path() / "cliffhop_trade_study_test.yaml";
  {
    std::ofstream f(path);
    f << "overlaps: fixed\noverlap_count: 4\nseparation_m: 2\n";
  }
  const TradeStudyOptions o = loadTradeStudyOptions(path.string());
  EXPECT_EQ(o.overlaps, OverlapModel::kFixed);
  EXPECT_EQ(o.overlap_count, 4);
  EXPECT_EQ(o.separation, 2.0);
  {
    std::ofstream f(path);
    f << "overlaps: fixed\nseparation_m: -2\n";
  }
  try {
    (void)loadTradeStudyOptions(path.string());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "separation_m");
  }
  {
    std::ofstream f(path);
    f << "separation_m: 2\noverlap_count: 4\n";  // only read with overlaps: fixed
  }
  try {
    (void)loadTradeStudyOptions(path.string());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "overlap_count");
  }
  std::filesystem::remove(path);
}

// ---- The measured study ----------------------------------------------------------------------

TEST(TradeStudyMeasured, TheLossProbabilityCombinesMissesAndFalls) {
  // N = 3, two hopping: a round is a group of 2 then a group of 1. grip_miss 0.1,
  // P(fall | 1 miss) = 0.2, P(fall | 2 miss) = 0.5:
  // q2 = 2 (0.1)(0.9)(0.2) + (0.1)^2 (0.5) = 0.041, q1 = 0.1 x 0.2 = 0.02,
  // 2.54 m of 1.27 m hops: 2 rounds; P(loss) = 1 - ((1 - q2)(1 - q1))^2.
  TradeStudyOptions o;
  o.grip_miss = 0.1;
  o.mission_height = 2.54;
  o.engaged_spines = 10;
  FallTable falls;
  falls.robots = {3, 4};
  falls.spines = {10};
  falls.max_failing = 2;
  falls.p = {0.2, 0.5, 0.0, 0.0};
  ClimbMeasurement c3{3, true, "", 2, 3.0, 0.015, 2.0, 0.0};
  ClimbMeasurement c4{4, true, "", 2, 3.0, 0.020, 2.0, 0.0};
  const std::vector<ClimbMeasurement> climbs = {c3, c4};
  const MeasuredStudy st = scoreMeasured(o, climbs, 2, falls);
  const double q2 = 2 * 0.1 * 0.9 * 0.2 + 0.01 * 0.5, q1 = 0.1 * 0.2;
  EXPECT_NEAR(st.rows[0].p_event, q2, 1e-15);
  EXPECT_NEAR(st.rows[0].p_loss, 1.0 - std::pow((1 - q2) * (1 - q1), 2), 1e-14);
  EXPECT_EQ(st.rows[0].hop_events, 4);
  EXPECT_NEAR(st.rows[0].time, 6.0, 1e-12);
  EXPECT_NEAR(st.rows[0].propellant, 0.03, 1e-12);
  EXPECT_EQ(st.rows[1].p_loss, 0.0);
  // N = 4 is as fast, burns more and is safe; N = 3 burns less and is risky: min-max puts
  // each at 0 on one factor, so both score 0 on a tie.
  EXPECT_EQ(st.rows[0].fitness, 0.0);
  EXPECT_EQ(st.rows[1].fitness, 0.0);
  // With no risk at all, the cheaper formation wins outright.
  falls.p = {0.0, 0.0, 0.0, 0.0};
  const MeasuredStudy safe = scoreMeasured(o, climbs, 2, falls);
  EXPECT_EQ(safe.best, 3);
  EXPECT_EQ(safe.rows[0].n_success, 1.0);
}

TEST(TradeStudyMeasured, TheBudgetClimbIsTheBudgetPerRound) {
  const planner::Scenario s = planner::defaultScenario();
  TradeStudyOptions o;
  o.climb = ClimbSource::kBudget;
  const std::vector<int> robots = {2, 4, 7};
  const auto climbs = measureClimbs(s, o, robots, 2);
  ASSERT_EQ(climbs.size(), 3u);
  // The closed-form hop of a 3 kg robot: every hop of the paper's accounting costs the same.
  const auto hop = hop::burnCoastForRise(3.0, s.robot.thruster.thrust_max, s.robot.thruster.isp,
                                         s.body.surface_gravity, 1.27);
  ASSERT_TRUE(hop);
  for (const auto& c : climbs) {
    ASSERT_EQ(c.feasible, c.robots > 2) << c.reason;
    if (!c.feasible) continue;
    EXPECT_EQ(c.groups_per_round, (c.robots + 1) / 2);
    EXPECT_NEAR(c.round_time, c.groups_per_round * hop->flight_time, 1e-9);
    EXPECT_NEAR(c.round_propellant, c.robots * hop->propellant, 1e-12);
  }
}

TEST(TradeStudyMeasured, ThePlannedClimbAgreesWithTheClosedFormAndTheTethersScale) {
  const planner::Scenario s = planner::defaultScenario();
  TradeStudyOptions o;
  o.plan_rounds = 1;
  const std::vector<int> robots = {2, 3, 8};
  const auto climbs = measureClimbs(s, o, robots, 1);
  const auto hop = hop::burnCoastForRise(3.0, s.robot.thruster.thrust_max, s.robot.thruster.isp,
                                         s.body.surface_gravity, 1.27);
  for (const auto& c : climbs) {
    ASSERT_TRUE(c.feasible) << c.robots << ": " << c.reason;
    // Ipopt's hops agree with the closed form within 0.01 %; one round is N hops.
    EXPECT_NEAR(c.round_time, c.robots * hop->flight_time, 1e-3 * c.round_time) << c.robots;
    EXPECT_NEAR(c.round_propellant, c.robots * hop->propellant, 1e-3 * c.round_propellant);
    EXPECT_GE(c.worst_contingency, 1.0);
  }
  // The scenario's own star tethers (1.75 m) are too short for the 8-robot grid's corners:
  // the start stance is pretensioned beyond what the grips hold, and the planner says so.
  o.tethers = TetherScaling::kScenario;
  const std::vector<int> eight = {8};
  const auto raw = measureClimbs(s, o, eight, 1);
  EXPECT_FALSE(raw[0].feasible);
  EXPECT_NE(raw[0].reason.find("start stance"), std::string::npos) << raw[0].reason;
  // Scaled: by the longest tether, hub at the centroid: sqrt(2.25^2 + 0.75^2) / sqrt(2 x 0.75^2).
  const planner::Scenario s8 = scenarioForRobots(s, 8, TetherScaling::kScaled);
  const double f = std::hypot(2.25, 0.75) / std::hypot(0.75, 0.75);
  EXPECT_NEAR(s8.tethers.rest_length, 1.75 * f, 1e-12);
  EXPECT_NEAR(s8.tethers.max_length, 3.0 * f, 1e-12);
  EXPECT_EQ(scenarioForRobots(s, 2, TetherScaling::kScaled).tethers.rest_length, 1.75);
  EXPECT_EQ(scenarioForRobots(s, 4, TetherScaling::kScaled).formation.positions,
            s.formation.positions);
}

TEST(TradeStudyMeasured, TheFallTableIsTheMonteCarloAndFallsWithSpines) {
  const planner::Scenario s = planner::defaultScenario();
  TradeStudyOptions o;
  o.trials = 4000;
  const std::vector<int> robots = {2, 6};
  const std::vector<int> spines = {8, 10, 12, 16};
  const FallTable t = fallTable(s, o, TradeLoadModel::kShared, robots, spines, 2);
  EXPECT_TRUE(std::isnan(t.at(2, 2, 8)));  // two of two cannot fail and leave an anchor
  for (int r : robots) {
    for (std::size_t j = 1; j < spines.size(); ++j) {
      EXPECT_LE(t.at(r, 1, spines[j]), t.at(r, 1, spines[j - 1]));
    }
  }
  EXPECT_EQ(t.at(2, 1, 12), 1.0);  // 12 spines x 2 N at most < 22.26 N
  MonteCarloOptions mc = monteCarloOptionsFor(s);
  mc.robots = {6};
  mc.failing = {2};
  mc.spines = {12};
  mc.trials = o.trials;
  mc.seed = o.seed;
  const SharedLoadModel shared(s.robot.mass, s.body.surface_gravity);
  EXPECT_EQ(t.at(6, 2, 12), runMonteCarlo(mc, shared).rows[0].p_fail);
}

TEST(TradeStudyMeasured, FewSpinesFavourLargerFormationsAndManyTheSmallest) {
  // The budget's climbs (no planning): at 30 spines no formation falls, so the smallest wins;
  // at 12, just above the critical counts of Figs. 12-13 for 4-6 robots, the small ones are lost.
  const planner::Scenario s = planner::defaultScenario();
  TradeStudyOptions o;
  o.climb = ClimbSource::kBudget;
  o.trials = 4000;
  const std::vector<int> hop = {1, 2};
  std::vector<std::vector<ClimbMeasurement>> climbs;
  for (int n : hop) climbs.push_back(measureClimbs(s, o, kPaperRobots, n));
  const std::vector<int> s30 = {30}, s12 = {12};
  const FallTable f30 = fallTable(s, o, TradeLoadModel::kShared, kPaperRobots, s30, 2);
  EXPECT_EQ(scoreMeasured(o, climbs[0], 1, f30).best, 2);
  EXPECT_EQ(scoreMeasured(o, climbs[1], 2, f30).best, 3);
  o.engaged_spines = 12;
  const FallTable f12 = fallTable(s, o, TradeLoadModel::kShared, kPaperRobots, s12, 2);
  const MeasuredStudy one = scoreMeasured(o, climbs[0], 1, f12);
  EXPECT_GT(one.best, 2);
  EXPECT_GT(one.rows[0].p_loss, 0.99);  // two robots at 12 spines: lost
  for (std::size_t i = 1; i < one.rows.size(); ++i) {
    EXPECT_LE(one.rows[i].p_loss, one.rows[i - 1].p_loss + 1e-12);  // more anchors, less loss
  }
}

}  // namespace
}  // namespace cliffhop::analysis
