#include "cliffhop/analysis/trade_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

#include "cliffhop/analysis/montecarlo.hpp"
#include "cliffhop/analysis/tether_load_model.hpp"
#include "cliffhop/core/check_fields.hpp"
#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/formation/tether_params.hpp"
#include "cliffhop/formation/tether_statics.hpp"
#include "cliffhop/planner/field_io.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/planner/stance_checker.hpp"
#include "cliffhop/planner/start_stance.hpp"

namespace cliffhop::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFlatTol = 1e-12;  // relative: a characteristic this flat does not discriminate

/// Rows of the option table, with each field's range.
class OptionTableWriter {
 public:
  explicit OptionTableWriter(std::vector<TradeOptionRow>& rows) : rows_(rows) {}
  void number(std::string_view key, double x, const Bounds& b, std::string_view unit,
              std::string_view doc) {
    rows_.push_back(
        {std::string(key), formatNumber(x), std::string(unit), b.describe(), std::string(doc)});
  }
  void integer(std::string_view key, int x, const IntBounds& b, std::string_view doc) {
    rows_.push_back({std::string(key), std::to_string(x), "-", b.describe(), std::string(doc)});
  }
  void flag(std::string_view key, bool x, std::string_view doc) {
    rows_.push_back(
        {std::string(key), x ? "true" : "false", "-", "true | false", std::string(doc)});
  }
  template <class E>
  void choice(std::string_view key, const E& x, std::span<const Choice<E>> names,
              std::string_view doc) {
    std::string value, range;
    for (const auto& c : names) {
      if (c.value == x) value = std::string(c.name);
      range += (range.empty() ? "" : " | ") + std::string(c.name);
    }
    rows_.push_back({std::string(key), value, "-", range, std::string(doc)});
  }

 private:
  std::vector<TradeOptionRow>& rows_;
};

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

/// Whole spines: eq. 10 rounded up, with a hair of tolerance for values that are whole.
double wholeSpines(double s) { return std::isfinite(s) ? std::ceil(s * (1.0 - 1e-12)) : s; }

struct Best {
  int best{0};
  std::vector<int> ties;
  double lead{0.0};
};

/// The largest fitness among the feasible entries (smallest N on a tie).
Best bestOf(const std::vector<int>& robots, const std::vector<double>& fitness,
            const std::vector<bool>& feasible) {
  Best b;
  double top = -kInf;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (feasible[i]) top = std::max(top, fitness[i]);
  }
  if (!std::isfinite(top)) return b;
  const double tol = kFlatTol * std::max(std::abs(top), 1e-300);
  double second = -kInf;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!feasible[i]) continue;
    if (std::abs(fitness[i] - top) <= tol) {
      b.ties.push_back(robots[i]);
    } else {
      second = std::max(second, fitness[i]);
    }
  }
  std::sort(b.ties.begin(), b.ties.end());
  b.best = b.ties.front();
  if (b.ties.size() == 1 && top > 0.0) b.lead = std::isfinite(second) ? (top - second) / top : 1.0;
  return b;
}

void checkRobots(std::span<const int> robots) {
  if (robots.empty()) throw InputError("must name at least one formation size", "robots");
  std::set<int> seen;
  for (int n : robots) {
    if (n < 2 || n > 8) throw InputError("must be in 2-8, got " + std::to_string(n), "robots");
    if (!seen.insert(n).second) {
      throw InputError("names " + std::to_string(n) + " twice", "robots");
    }
  }
}

void checkHopAtOnce(int n) {
  if (n < 1 || n > 7) {
    throw InputError("must be in 1-7 (someone must stay anchored), got " + std::to_string(n),
                     "hop_at_once");
  }
}

std::string loadModelName(TradeLoadModel m) { return choiceName(kTradeLoadModelNames, m); }

/// The load model of \p m for a formation of \p robots robots.
std::unique_ptr<LoadModel> loadModelFor(const planner::Scenario& scenario, TradeLoadModel m,
                                        int robots, TetherScaling scaling) {
  if (m == TradeLoadModel::kShared) {
    return std::make_unique<SharedLoadModel>(scenario.robot.mass, scenario.body.surface_gravity);
  }
  return makeTetherLoadModel(loadModelName(m), scenarioForRobots(scenario, robots, scaling));
}

MonteCarloOptions mcOptions(const planner::Scenario& scenario, const TradeStudyOptions& o) {
  MonteCarloOptions mc = monteCarloOptionsFor(scenario);
  mc.trials = o.trials;
  mc.seed = o.seed;
  mc.threads = o.threads;
  return mc;
}

/// Longest tether at rest (hub at the robots' centroid) [m].
double longestTether(const formation::TetherParams& tethers,
                     const std::vector<Eigen::Vector3d>& positions) {
  const auto edges = formation::resolveTetherEdges(tethers, static_cast<int>(positions.size()));
  Eigen::Vector3d hub = Eigen::Vector3d::Zero();
  for (const auto& p : positions) hub += p;
  hub /= static_cast<double>(positions.size());
  auto node = [&](int k) { return k == 0 ? hub : positions[static_cast<std::size_t>(k - 1)]; };
  double longest = 0.0;
  for (const auto& e : edges) longest = std::max(longest, (node(e[0]) - node(e[1])).norm());
  return longest;
}

}  // namespace

// ---- Options ---------------------------------------------------------------------------------

void TradeStudyOptions::validate() const {
  checkFields(*this);
  if (overlaps != OverlapModel::kFixed && overlap_count != 0) {
    throw InputError("is only read with overlaps: fixed; remove it or set overlaps: fixed",
                     "overlap_count");
  }
  if (threads < 0) throw InputError("must be >= 0, got " + std::to_string(threads), "threads");
}

void applyTradeStudySettings(TradeStudyOptions& options,
                             std::span<const std::pair<std::string, std::string>> settings,
                             const std::string& source) {
  YAML::Node map(YAML::NodeType::Map);
  for (const auto& [key, value] : settings) map[key] = value;
  TradeStudyOptions o = options;
  planner::detail::YamlReader reader(map, "", source);
  TradeStudyOptions::describe(o, reader);
  reader.rejectUnknownKeys();
  o.validate();
  options = o;
}

TradeStudyOptions loadTradeStudyOptions(const std::string& path, const TradeStudyOptions& base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot be opened for reading", "", path);
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError("is not valid YAML: " + e.msg, "", path,
                     e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  TradeStudyOptions o = base;
  if (root.IsNull()) return o;
  if (!root.IsMap()) {
    throw InputError("must be a mapping of trade-study keys (normalisation, overlaps, ...), got " +
                         planner::detail::describeNode(root),
                     "", path, planner::detail::lineOf(root));
  }
  planner::detail::YamlReader reader(root, "", path);
  TradeStudyOptions::describe(o, reader);
  reader.rejectUnknownKeys();
  try {
    o.validate();
  } catch (const InputError& e) {
    int line = 0;
    for (auto it = root.begin(); it != root.end(); ++it) {
      if (it->first.Scalar() == e.key()) line = planner::detail::lineOf(it->first);
    }
    throw e.locatedIn(path, line);
  }
  return o;
}

std::vector<TradeOptionRow> tradeStudyOptionTable(const TradeStudyOptions& o) {
  std::vector<TradeOptionRow> rows;
  OptionTableWriter w(rows);
  TradeStudyOptions::describe(o, w);
  return rows;
}

nlohmann::ordered_json toJson(const TradeStudyOptions& o) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  planner::detail::JsonWriter w(j);
  TradeStudyOptions::describe(o, w);
  return j;
}

// ---- The equations ---------------------------------------------------------------------------

double spinesNeeded(int robots, int hop_at_once, double robot_mass, double gravity,
                    double spine_capacity) {
  if (hop_at_once >= robots) return kInf;
  return robots * robot_mass * gravity / (spine_capacity * (robots - hop_at_once));
}

double lensArea(double r, double d) {
  if (!(r > 0.0) || d >= 2.0 * r) return 0.0;
  if (d <= 0.0) return kPi * r * r;
  return 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
}

int overlapCount(OverlapModel model, int robots, int fixed_count) {
  switch (model) {
    case OverlapModel::kNone:
      return 0;
    case OverlapModel::kChain:
      return robots - 1;
    case OverlapModel::kRing:
      return robots >= 3 ? robots : robots - 1;
    case OverlapModel::kLadder:
      return robots + robots / 2 - 2;
    case OverlapModel::kAllPairs:
      return robots * (robots - 1) / 2;
    case OverlapModel::kFixed:
      return fixed_count;
  }
  return 0;
}

double areaCoverage(int robots, double r, double d, int overlaps) {
  return std::max(0.0, robots * kPi * r * r - overlaps * lensArea(r, d));
}

int commsLinks(int robots) { return robots * (robots - 1) / 2; }

std::vector<double> normalise(std::span<const std::optional<double>> values, Sense sense,
                              Normalisation how, double flat_tolerance) {
  double lo = kInf, hi = -kInf;
  for (const auto& v : values) {
    if (!v) continue;
    lo = std::min(lo, *v);
    hi = std::max(hi, *v);
  }
  std::vector<double> out(values.size(), 0.0);
  if (!std::isfinite(lo)) return out;
  const bool flat = hi - lo <= flat_tolerance * std::max(std::abs(hi), std::abs(lo));
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i]) continue;
    const double x = *values[i];
    double f = 1.0;
    if (!flat) {
      switch (how) {
        case Normalisation::kMinMax:
          f = sense == Sense::kBenefit ? (x - lo) / (hi - lo) : (hi - x) / (hi - lo);
          break;
        case Normalisation::kDivideByMax:
          f = sense == Sense::kBenefit ? x / hi : 1.0 - x / hi;
          break;
        case Normalisation::kRatioToBest:
          f = sense == Sense::kBenefit ? x / hi : (x > 0.0 ? lo / x : 1.0);
          break;
      }
    }
    out[i] = std::clamp(f, 0.0, 1.0);
  }
  return out;
}

// ---- The formula fitness ---------------------------------------------------------------------

std::vector<std::optional<int>> monteCarloSpinesNeeded(const planner::Scenario& scenario,
                                                       const TradeStudyOptions& options,
                                                       std::span<const int> robots,
                                                       int hop_at_once) {
  checkRobots(robots);
  checkHopAtOnce(hop_at_once);
  options.validate();
  const MonteCarloOptions base = mcOptions(scenario, options);
  std::vector<std::optional<int>> out;
  for (int n_robots : robots) {
    if (hop_at_once >= n_robots) {
      out.emplace_back();
      continue;
    }
    std::unique_ptr<LoadModel> model;
    try {
      model = loadModelFor(scenario, options.load_model, n_robots, options.tethers);
    } catch (const InputError&) {
      out.emplace_back();  // no tether network of this size: no count
      continue;
    }
    std::map<int, double> cache;
    auto p = [&](int spines) {
      if (auto it = cache.find(spines); it != cache.end()) return it->second;
      MonteCarloOptions mc = base;
      mc.robots = {n_robots};
      mc.failing = {hop_at_once};
      mc.spines = {spines};
      const double v = runMonteCarlo(mc, *model).rows.front().p_fail;
      cache[spines] = v;
      return v;
    };
    // P(fall) falls with S: bracket the last S with P >= 0.5, then bisect.
    const double formula =
        spinesNeeded(n_robots, hop_at_once, scenario.robot.mass, scenario.body.surface_gravity,
                     scenario.microspines.capacity_mean);
    int lo = 0;  // P(fall) = 1 with no spines
    int hi = std::max(2, static_cast<int>(std::ceil(formula)) + 2);
    constexpr int kMaxSpines = 4096;
    while (p(hi) >= 0.5 && hi < kMaxSpines) {
      lo = hi;
      hi = std::min(kMaxSpines, 2 * hi);
    }
    if (p(hi) >= 0.5) {
      out.emplace_back();  // not bracketed: the formation cannot be held
      continue;
    }
    while (hi - lo > 1) {
      const int mid = lo + (hi - lo) / 2;
      (p(mid) >= 0.5 ? lo : hi) = mid;
    }
    out.emplace_back(hi);
  }
  return out;
}

FormulaStudy runFormulaStudy(const planner::Scenario& scenario, const TradeStudyOptions& o,
                             std::span<const int> robots, int hop_at_once,
                             const std::vector<std::optional<int>>* mc_spines) {
  checkRobots(robots);
  checkHopAtOnce(hop_at_once);
  o.validate();
  std::vector<std::optional<int>> computed;
  if (o.spines == SpineCountSource::kMonteCarlo && mc_spines == nullptr) {
    computed = monteCarloSpinesNeeded(scenario, o, robots, hop_at_once);
    mc_spines = &computed;
  }
  if (mc_spines != nullptr && mc_spines->size() != robots.size()) {
    throw std::invalid_argument("runFormulaStudy: mc_spines does not match robots");
  }

  // One robot's hops on its propellant do not depend on N; N sets how many groups take turns.
  GaitOptions gait;
  gait.hop_rise = o.hop_rise;
  gait.hop_at_once = hop_at_once;
  gait.accounting = o.accounting;
  planner::Scenario reference = scenario;
  reference.formation.robots = hop_at_once + 1;
  const ClimbBudget ref = fixedGaitBudget(reference, scenario.robot.propellant, gait);
  const double group_time = ref.feasible ? ref.time / ceilDiv(hop_at_once + 1, hop_at_once) : 0.0;

  FormulaStudy study;
  study.hop_at_once = hop_at_once;
  const std::size_t count = robots.size();
  std::vector<std::optional<double>> s(count), d(count), t(count), a(count), l(count);
  for (std::size_t i = 0; i < count; ++i) {
    const int n_robots = robots[i];
    FormulaRow row;
    row.robots = n_robots;
    row.feasible = hop_at_once < n_robots && ref.feasible;
    if (!ref.feasible) {
      row.reason = ref.reason;
    } else if (!row.feasible) {
      row.reason = "with " + std::to_string(hop_at_once) + " hopping no robot of " +
                   std::to_string(n_robots) + " stays anchored";
    }
    const double formula =
        spinesNeeded(n_robots, hop_at_once, scenario.robot.mass, scenario.body.surface_gravity,
                     scenario.microspines.capacity_mean);
    switch (o.spines) {
      case SpineCountSource::kFormula:
        row.raw.spines = formula;
        break;
      case SpineCountSource::kWhole:
        row.raw.spines = wholeSpines(formula);
        break;
      case SpineCountSource::kMonteCarlo:
        row.raw.spines = (*mc_spines)[i] ? static_cast<double>(*(*mc_spines)[i]) : kInf;
        break;
    }
    if (row.feasible && !std::isfinite(row.raw.spines)) {
      row.feasible = false;
      row.reason =
          "the Monte Carlo gives no spine count (none holds, or no tether network of "
          "this size)";
    }
    if (row.feasible) {
      // The budget of this N itself (equal to the reference's groups x group time).
      planner::Scenario sn = scenario;
      sn.formation.robots = n_robots;
      const ClimbBudget b = fixedGaitBudget(sn, scenario.robot.propellant, gait);
      row.raw.distance = b.climb;
      row.raw.time = b.time;
    } else {
      row.raw.distance = ref.climb;
      row.raw.time = ceilDiv(n_robots, hop_at_once) * group_time;
    }
    row.overlaps = overlapCount(o.overlaps, n_robots, o.overlap_count);
    row.raw.area = areaCoverage(n_robots, o.instrument_range, o.separation, row.overlaps);
    row.raw.links = commsLinks(n_robots);
    const bool in_range =
        row.feasible || (o.range_over == NormalisationRange::kAll && ref.feasible);
    if (row.feasible) s[i] = row.raw.spines;
    if (in_range) {
      d[i] = row.raw.distance;
      t[i] = row.raw.time;
      a[i] = row.raw.area;
      l[i] = row.raw.links;
    }
    study.rows.push_back(std::move(row));
  }
  const auto ns = normalise(s, Sense::kCost, o.normalisation);
  const auto nd = normalise(d, Sense::kBenefit, o.normalisation);
  const auto nt = normalise(t, Sense::kCost, o.normalisation);
  const auto na = normalise(a, Sense::kBenefit, o.normalisation);
  const auto nl = normalise(l, Sense::kCost, o.normalisation);
  std::vector<int> rs(robots.begin(), robots.end());
  std::vector<double> fit(count);
  std::vector<bool> feasible(count);
  for (std::size_t i = 0; i < count; ++i) {
    FormulaRow& row = study.rows[i];
    row.normalised = {ns[i], nd[i], nt[i], na[i], nl[i]};
    row.fitness = row.feasible ? ns[i] * nd[i] * nt[i] * na[i] * nl[i] : 0.0;
    fit[i] = row.fitness;
    feasible[i] = row.feasible;
  }
  const Best b = bestOf(rs, fit, feasible);
  study.best = b.best;
  study.ties = b.ties;
  study.lead = b.lead;
  return study;
}

namespace {

/// Monte Carlo spine counts for every N in 2–8 and every n asked for, computed once.
class SpineCache {
 public:
  SpineCache(const planner::Scenario& s, const TradeStudyOptions& o) : s_(s), o_(o) {}
  std::vector<std::optional<int>> get(std::span<const int> robots, int n) {
    auto it = by_n_.find(n);
    if (it == by_n_.end()) {
      static constexpr int kAll[] = {2, 3, 4, 5, 6, 7, 8};
      it = by_n_.emplace(n, monteCarloSpinesNeeded(s_, o_, kAll, n)).first;
    }
    std::vector<std::optional<int>> out;
    for (int r : robots) out.push_back(it->second[static_cast<std::size_t>(r - 2)]);
    return out;
  }

 private:
  const planner::Scenario& s_;
  TradeStudyOptions o_;
  std::map<int, std::vector<std::optional<int>>> by_n_;
};

FormulaStudy studyWith(const planner::Scenario& s, const TradeStudyOptions& o,
                       std::span<const int> robots, int n, SpineCache& cache) {
  if (o.spines == SpineCountSource::kMonteCarlo) {
    const auto mc = cache.get(robots, n);
    return runFormulaStudy(s, o, robots, n, &mc);
  }
  return runFormulaStudy(s, o, robots, n);
}

std::string rangeText(std::span<const int> robots) {
  std::vector<int> r(robots.begin(), robots.end());
  std::sort(r.begin(), r.end());
  bool contiguous = true;
  for (std::size_t i = 1; i < r.size(); ++i) contiguous = contiguous && r[i] == r[i - 1] + 1;
  if (contiguous && r.size() > 1) return std::to_string(r.front()) + "-" + std::to_string(r.back());
  std::string out;
  for (int v : r) out += (out.empty() ? "" : ",") + std::to_string(v);
  return out;
}

std::vector<int> rangeOf(int a, int b) {
  std::vector<int> r(static_cast<std::size_t>(b - a + 1));
  std::iota(r.begin(), r.end(), a);
  return r;
}

/// Values to sweep: \p candidates plus the options' own value, sorted, without repeats.
std::vector<double> withOwn(std::vector<double> candidates, double own) {
  candidates.push_back(own);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  return candidates;
}

}  // namespace

std::vector<SensitivityRow> formulaSensitivity(const planner::Scenario& scenario,
                                               const TradeStudyOptions& options,
                                               std::span<const int> robots,
                                               std::span<const int> hop_at_once) {
  checkRobots(robots);
  options.validate();
  SpineCache cache(scenario, options);
  std::vector<SensitivityRow> rows;
  auto add = [&](const std::string& choice, const std::string& value, bool is_default,
                 const TradeStudyOptions& o, std::span<const int> rs) {
    SensitivityRow row{choice, value, is_default, {}, {}, {}};
    for (int n : hop_at_once) {
      const FormulaStudy st = studyWith(scenario, o, rs, n, cache);
      row.best.push_back(st.best);
      row.lead.push_back(st.lead);
    }
    rows.push_back(std::move(row));
  };
  add("(the options)", "-", true, options, robots);
  auto sweepChoice = [&](const char* key, auto member, const auto& names) {
    for (const auto& c : names) {
      TradeStudyOptions o = options;
      o.*member = c.value;
      if constexpr (std::is_same_v<std::decay_t<decltype(c.value)>, OverlapModel>) {
        if (c.value == OverlapModel::kFixed && options.overlaps != OverlapModel::kFixed) continue;
      }
      add(key, std::string(c.name), options.*member == c.value, o, robots);
    }
  };
  sweepChoice("normalisation", &TradeStudyOptions::normalisation, kNormalisationNames);
  sweepChoice("spines", &TradeStudyOptions::spines, kSpineCountSourceNames);
  sweepChoice("range_over", &TradeStudyOptions::range_over, kNormalisationRangeNames);
  sweepChoice("overlaps", &TradeStudyOptions::overlaps, kOverlapModelNames);
  for (double r : withOwn({0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0}, options.instrument_range)) {
    TradeStudyOptions o = options;
    o.instrument_range = r;
    add("instrument_range_m", formatNumber(r), r == options.instrument_range, o, robots);
  }
  for (double d : withOwn({0.5, 1.0, 1.5, 2.0, 3.0}, options.separation)) {
    TradeStudyOptions o = options;
    o.separation = d;
    add("separation_m", formatNumber(d), d == options.separation, o, robots);
  }
  sweepChoice("accounting", &TradeStudyOptions::accounting, kAccountingNames);
  std::vector<std::vector<int>> ranges = {std::vector<int>(robots.begin(), robots.end()),
                                          rangeOf(2, 8), rangeOf(2, 6), rangeOf(3, 8),
                                          rangeOf(2, 7)};
  std::set<std::string> seen;
  for (const auto& rs : ranges) {
    const std::string text = rangeText(rs);
    if (!seen.insert(text).second) continue;
    add("robots", text, &rs == &ranges.front(), options, rs);
  }
  return rows;
}

std::vector<CapacityInterval> capacityIntervals(const planner::Scenario& scenario,
                                                const TradeStudyOptions& options,
                                                std::span<const int> robots, int hop_at_once,
                                                double from, double to, double step) {
  if (!(from > 0.0) || !(to > from) || !std::isfinite(to)) {
    throw InputError("the capacities must satisfy 0 < from < to, got " + formatNumber(from) +
                         " and " + formatNumber(to),
                     "capacity_mean_n");
  }
  if (!(step > 0.0) || step > to - from) {
    throw InputError(
        "the step must be in (0, " + formatNumber(to - from) + "], got " + formatNumber(step),
        "capacity_mean_n");
  }
  planner::Scenario s = scenario;
  auto bestAt = [&](double c) {
    s.microspines.capacity_mean = c;
    return runFormulaStudy(s, options, robots, hop_at_once).best;
  };
  const int steps = static_cast<int>(std::ceil((to - from) / step - 1e-9));
  std::vector<CapacityInterval> out;
  double prev_c = from;
  int prev_best = bestAt(from);
  out.push_back({from, from, prev_best});
  for (int i = 1; i <= steps; ++i) {
    const double c = i == steps ? to : from + i * step;
    const int best = bestAt(c);
    // Each change in (prev_c, c]: bisect to where the best stops being prev_best, start the
    // next interval there, and go on from it (more than one change may lie within a step).
    while (best != prev_best) {
      double lo = prev_c, hi = c;
      while (hi - lo > step * 1e-3) {
        const double mid = 0.5 * (lo + hi);
        (bestAt(mid) == prev_best ? lo : hi) = mid;
      }
      out.back().to = hi;
      prev_best = hi == c ? best : bestAt(hi);
      prev_c = hi;
      out.push_back({hi, hi, prev_best});
    }
    out.back().to = c;
    prev_c = c;
  }
  return out;
}

PaperCheck paperCheck(const planner::Scenario& scenario, const TradeStudyOptions& options) {
  options.validate();
  PaperCheck out;
  const std::vector<int> robots = rangeOf(2, 8);
  SpineCache cache(scenario, options);
  out.best_one = studyWith(scenario, options, robots, 1, cache).best;
  out.best_two = studyWith(scenario, options, robots, 2, cache).best;
  for (const auto& nm : kNormalisationNames) {
    for (const auto& sp : kSpineCountSourceNames) {
      for (const auto& rg : kNormalisationRangeNames) {
        for (const auto& ov : kOverlapModelNames) {
          if (ov.value == OverlapModel::kFixed) continue;
          TradeStudyOptions o = options;
          o.normalisation = nm.value;
          o.spines = sp.value;
          o.range_over = rg.value;
          o.overlaps = ov.value;
          o.overlap_count = 0;
          ++out.combinations;
          if (studyWith(scenario, o, robots, 1, cache).best == 4 &&
              studyWith(scenario, o, robots, 2, cache).best == 6) {
            out.matching.push_back(std::string(nm.name) + ", " + std::string(sp.name) + ", " +
                                   std::string(rg.name) + ", " + std::string(ov.name));
          }
        }
      }
    }
  }
  return out;
}

// ---- The measured fitness --------------------------------------------------------------------

planner::Scenario scenarioForRobots(const planner::Scenario& scenario, int robots,
                                    TetherScaling scaling) {
  if (robots == scenario.formation.robots) return scenario;
  if (robots < 2 || robots > 8) {
    throw InputError("must be in 2-8, got " + std::to_string(robots), "robots");
  }
  planner::Scenario s = scenario;
  s.formation.robots = robots;
  s.formation.positions = formation::FormationParams::defaultPositions(robots);
  try {
    if (scaling == TetherScaling::kScaled) {
      const double own = longestTether(scenario.tethers, scenario.formation.positions);
      const double here = longestTether(s.tethers, s.formation.positions);
      if (own > 0.0 && here > own) {
        const double f = here / own;
        s.tethers.rest_length *= f;
        s.tethers.max_length *= f;
      }
    }
    s.resolve();
  } catch (const InputError& e) {
    throw InputError("no formation of " + std::to_string(robots) + " robots with the scenario's " +
                         "tethers: " + std::string(e.what()),
                     "robots");
  }
  return s;
}

namespace {

constexpr double kWallSpacing = 0.01;  // as cliffhop plan's flat wall for the fixed gait

/// The flat wall of the planned climb: the formation's extent plus a margin, up to \p rise
/// above its top robot.
planner::FlatWallSites wallFor(const planner::Scenario& s, int wall_spines, double rise) {
  double z_max = 0.0;
  for (const auto& p : s.formation.positions) z_max = std::max(z_max, p.z());
  return planner::flatWallFor(s, wall_spines, z_max + rise + 1.0, kWallSpacing);
}

}  // namespace

bool gaitStancesHold(const planner::Scenario& sn, int wall_spines, int hop_at_once, double hop_rise,
                     std::string& why) {
  const int n = sn.formation.robots;
  checkHopAtOnce(hop_at_once);
  if (hop_at_once >= n) {
    why = "no robot stays anchored";
    return false;
  }
  const planner::FlatWallSites sites = wallFor(sn, wall_spines, hop_rise);
  const planner::FixedGaitOptions defaults;
  std::vector<std::uint32_t> stance = planner::layoutStance(sn, sites, defaults.site_radius, why);
  if (stance.empty()) return false;
  const planner::StanceChecker checker(sn, sites, defaults.stance);
  const planner::StanceVerdict first = checker.check(stance, sn.robot.mass, 0);
  if (!first.valid()) {
    why = "the start stance is not valid: " + first.reason;
    return false;
  }
  for (int g0 = 0; g0 < n; g0 += hop_at_once) {
    const int g1 = std::min(n, g0 + hop_at_once);
    const formation::RobotMask hopping = formation::robotRange(g0, g1);
    const planner::StanceVerdict before = checker.check(stance, sn.robot.mass, hopping);
    if (!before.valid()) {
      why = "before the hop of robot" + std::string(g1 - g0 == 1 ? " " : "s ") +
            std::to_string(g0 + 1) + (g1 - g0 == 1 ? "" : "-" + std::to_string(g1)) + ": " +
            before.reason;
      return false;
    }
    for (int k = g0; k < g1; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const Eigen::Vector3d ideal =
          sites.site(stance[ks]).position + Eigen::Vector3d(0.0, 0.0, hop_rise);
      const auto to = sites.nearestUsable(ideal, defaults.site_radius);
      if (!to) {
        why = "robot " + std::to_string(k + 1) + " finds no grip site";
        return false;
      }
      stance[ks] = *to;
    }
    const planner::StanceVerdict after = checker.check(stance, sn.robot.mass, 0);
    if (!after.valid()) {
      why = "the stance after the hop is not valid: " + after.reason;
      return false;
    }
  }
  return true;
}

std::vector<ClimbMeasurement> measureClimbs(const planner::Scenario& scenario,
                                            const TradeStudyOptions& o, std::span<const int> robots,
                                            int hop_at_once, const ProgressFn& progress) {
  checkRobots(robots);
  checkHopAtOnce(hop_at_once);
  o.validate();
  std::vector<ClimbMeasurement> out;
  int done = 0;
  for (int n_robots : robots) {
    ClimbMeasurement m;
    m.robots = n_robots;
    m.groups_per_round = ceilDiv(n_robots, hop_at_once);
    const auto t0 = std::chrono::steady_clock::now();
    if (hop_at_once >= n_robots) {
      m.reason = "with " + std::to_string(hop_at_once) + " hopping no robot of " +
                 std::to_string(n_robots) + " stays anchored";
    } else {
      std::optional<planner::Scenario> sn;
      try {
        sn = scenarioForRobots(scenario, n_robots, o.tethers);
      } catch (const InputError& e) {
        m.reason = e.detail();
      }
      if (sn && o.climb == ClimbSource::kBudget) {
        GaitOptions gait;
        gait.hop_rise = o.hop_rise;
        gait.hop_at_once = hop_at_once;
        gait.accounting = o.accounting;
        const ClimbBudget b = fixedGaitBudget(*sn, sn->robot.propellant, gait);
        if (!b.feasible || b.cycles == 0) {
          m.reason = b.feasible ? "no whole hop on the propellant aboard" : b.reason;
        } else {
          m.feasible = true;
          m.round_time = b.time / b.cycles;
          m.round_propellant = n_robots * (sn->robot.propellant - b.propellant_left) / b.cycles;
        }
      } else if (sn) {
        const double goal = o.plan_rounds * o.hop_rise - 0.5 * kWallSpacing;
        const planner::FlatWallSites sites = wallFor(*sn, o.engaged_spines, goal);
        planner::FixedGaitOptions gait;
        gait.hop_rise = o.hop_rise;
        gait.hop_at_once = hop_at_once;
        const planner::PlanResult r = planner::planFixedGait(*sn, sites, goal, gait);
        if (!r.solved()) {
          m.reason = r.reason;
        } else {
          // The planner stops as soon as the lowest robot reaches the goal, which can be
          // part-way through a round: average over the hops and hop groups planned.
          const auto& t = r.plan.totals;
          std::set<double> starts;
          for (const auto& h : r.plan.hops) starts.insert(h.start_time);
          if (r.plan.hops.empty()) {
            m.reason = "the planner planned no hop";
          } else {
            m.feasible = true;
            const double per_group = t.time / static_cast<double>(starts.size());
            const double per_hop =
                std::accumulate(t.propellant_used.begin(), t.propellant_used.end(), 0.0) /
                static_cast<double>(r.plan.hops.size());
            m.round_time = per_group * m.groups_per_round;
            m.round_propellant = per_hop * n_robots;
            m.worst_contingency = t.worst_contingency_margin;
          }
        }
      }
    }
    m.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.push_back(std::move(m));
    if (progress) {
      ++done;
      progress(static_cast<double>(done) / static_cast<double>(robots.size()),
               std::to_string(done) + " of " + std::to_string(robots.size()) + " formations");
    }
  }
  return out;
}

double FallTable::at(int n_robots, int failing, int n_spines) const {
  const auto ri = std::find(robots.begin(), robots.end(), n_robots);
  const auto si = std::find(spines.begin(), spines.end(), n_spines);
  if (ri == robots.end() || si == spines.end() || failing < 1 || failing > max_failing) {
    return kNaN;
  }
  const auto i = static_cast<std::size_t>(ri - robots.begin());
  const auto j = static_cast<std::size_t>(si - spines.begin());
  return p[(i * spines.size() + j) * static_cast<std::size_t>(max_failing) +
           static_cast<std::size_t>(failing - 1)];
}

FallTable fallTable(const planner::Scenario& scenario, const TradeStudyOptions& options,
                    TradeLoadModel model, std::span<const int> robots, std::span<const int> spines,
                    int max_failing) {
  checkRobots(robots);
  options.validate();
  FallTable t;
  t.model = model;
  t.robots.assign(robots.begin(), robots.end());
  t.spines.assign(spines.begin(), spines.end());
  t.max_failing = max_failing;
  t.p.assign(t.robots.size() * t.spines.size() * static_cast<std::size_t>(max_failing), kNaN);
  const MonteCarloOptions base = mcOptions(scenario, options);
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    const int n_robots = t.robots[i];
    std::unique_ptr<LoadModel> lm;
    try {
      lm = loadModelFor(scenario, model, n_robots, options.tethers);
    } catch (const InputError&) {
      continue;  // no network for this N: NaN, the row is infeasible
    }
    MonteCarloOptions mc = base;
    mc.robots = {n_robots};
    mc.failing.clear();
    for (int k = 1; k <= std::min(max_failing, n_robots - 1); ++k) mc.failing.push_back(k);
    mc.spines = t.spines;
    const MonteCarloResult r = runMonteCarlo(mc, *lm);
    for (const auto& row : r.rows) {
      const auto j = static_cast<std::size_t>(
          std::find(t.spines.begin(), t.spines.end(), row.spines) - t.spines.begin());
      t.p[(i * t.spines.size() + j) * static_cast<std::size_t>(max_failing) +
          static_cast<std::size_t>(row.failing - 1)] = row.p_fail;
    }
  }
  return t;
}

MeasuredStudy scoreMeasured(const TradeStudyOptions& o, std::span<const ClimbMeasurement> climbs,
                            int hop_at_once, const FallTable& falls) {
  checkHopAtOnce(hop_at_once);
  o.validate();
  MeasuredStudy st;
  st.hop_at_once = hop_at_once;
  const int rounds = std::max(1, static_cast<int>(std::ceil(o.mission_height / o.hop_rise - 1e-9)));
  // P(the formation falls) when a group of `size` hoppers hops: k of them miss (binomial in
  // grip_miss) and the rest hold with P(fall | k).
  auto groupFall = [&](int n_robots, int size, bool& known) {
    double q = 0.0;
    for (int k = 1; k <= size; ++k) {
      const double pf = falls.at(n_robots, k, o.engaged_spines);
      if (!std::isfinite(pf)) known = false;
      double binom = 1.0;
      for (int j = 1; j <= k; ++j) binom = binom * (size - k + j) / j;
      q += binom * std::pow(o.grip_miss, k) * std::pow(1.0 - o.grip_miss, size - k) * pf;
    }
    return q;
  };
  const std::size_t count = climbs.size();
  std::vector<std::optional<double>> t(count), pr(count), su(count), cv(count);
  for (std::size_t i = 0; i < count; ++i) {
    const ClimbMeasurement& c = climbs[i];
    MeasuredRow row;
    row.robots = c.robots;
    row.feasible = c.feasible;
    row.reason = c.reason;
    if (c.feasible) {
      bool known = true;
      const int full = c.robots / hop_at_once;
      const int rest = c.robots % hop_at_once;
      for (int k = 1; k <= hop_at_once; ++k) {
        row.p_fall.push_back(falls.at(c.robots, k, o.engaged_spines));
      }
      const double q_full = groupFall(c.robots, hop_at_once, known);
      const double q_rest = rest > 0 ? groupFall(c.robots, rest, known) : 0.0;
      if (!known) {
        row.feasible = false;
        row.reason = "the Monte Carlo has no load model for " + std::to_string(c.robots) +
                     " robots (their tethers)";
      } else {
        row.time = rounds * c.round_time;
        row.propellant = rounds * c.round_propellant;
        row.hop_events = rounds * c.groups_per_round;
        row.p_event = q_full;
        const double log_survive = rounds * (full * std::log1p(-std::min(q_full, 1.0)) +
                                             (rest > 0 ? std::log1p(-std::min(q_rest, 1.0)) : 0.0));
        row.p_loss = 0.0 - std::expm1(log_survive);  // never -0
        row.coverage = areaCoverage(c.robots, o.instrument_range, o.separation,
                                    overlapCount(o.overlaps, c.robots, o.overlap_count));
        t[i] = row.time;
        pr[i] = row.propellant;
        su[i] = std::exp(log_survive);
        cv[i] = row.coverage;
      }
    }
    st.rows.push_back(std::move(row));
  }
  const auto nt = normalise(t, Sense::kCost, o.normalisation, kMeasuredFlatTolerance);
  const auto np = normalise(pr, Sense::kCost, o.normalisation, kMeasuredFlatTolerance);
  const auto ns = normalise(su, Sense::kBenefit, o.normalisation);
  const auto nc = normalise(cv, Sense::kBenefit, o.normalisation);
  std::vector<int> rs;
  std::vector<double> fit;
  std::vector<bool> feasible;
  for (std::size_t i = 0; i < count; ++i) {
    MeasuredRow& row = st.rows[i];
    row.n_time = nt[i];
    row.n_propellant = np[i];
    row.n_success = ns[i];
    row.n_coverage = o.coverage_in_measured ? nc[i] : 1.0;
    row.fitness = row.feasible ? nt[i] * np[i] * ns[i] * row.n_coverage : 0.0;
    rs.push_back(row.robots);
    fit.push_back(row.fitness);
    feasible.push_back(row.feasible);
  }
  const Best b = bestOf(rs, fit, feasible);
  st.best = b.best;
  st.ties = b.ties;
  st.lead = b.lead;
  return st;
}

std::vector<SensitivityRow> measuredSensitivity(
    const planner::Scenario& scenario, const TradeStudyOptions& options,
    std::span<const int> robots, std::span<const int> hop_at_once,
    std::span<const std::vector<ClimbMeasurement>> climbs_per_n) {
  checkRobots(robots);
  options.validate();
  if (climbs_per_n.size() != hop_at_once.size()) {
    throw std::invalid_argument("measuredSensitivity: one climb list per hop_at_once");
  }
  std::vector<double> spine_values =
      withOwn({8, 10, 12, 15, 20, 30, 50}, static_cast<double>(options.engaged_spines));
  std::vector<int> spines;
  spines.reserve(spine_values.size());
  for (double v : spine_values) spines.push_back(static_cast<int>(v));
  const int max_failing = *std::max_element(hop_at_once.begin(), hop_at_once.end());
  std::vector<TradeLoadModel> models = {TradeLoadModel::kShared, TradeLoadModel::kTethered};
  if (options.load_model == TradeLoadModel::kDynamic) models.push_back(TradeLoadModel::kDynamic);
  std::map<TradeLoadModel, FallTable> tables;
  for (TradeLoadModel m : models) {
    tables.emplace(m, fallTable(scenario, options, m, robots, spines, max_failing));
  }
  // With the planner's climbs, the gait's stances are checked again at every other spine count.
  std::map<int, std::vector<std::vector<ClimbMeasurement>>> climbs_at;
  auto climbsAt = [&](int wall_spines) -> const std::vector<std::vector<ClimbMeasurement>>& {
    auto it = climbs_at.find(wall_spines);
    if (it != climbs_at.end()) return it->second;
    std::vector<std::vector<ClimbMeasurement>> all(climbs_per_n.begin(), climbs_per_n.end());
    if (options.climb == ClimbSource::kPlan && wall_spines != options.engaged_spines) {
      for (std::size_t j = 0; j < all.size(); ++j) {
        for (auto& c : all[j]) {
          if (!c.feasible) continue;
          std::string why;
          const planner::Scenario sn = scenarioForRobots(scenario, c.robots, options.tethers);
          if (!gaitStancesHold(sn, wall_spines, hop_at_once[j], options.hop_rise, why)) {
            c.feasible = false;
            c.reason = "with " + std::to_string(wall_spines) + " spines the gait fails: " + why;
          }
        }
      }
    }
    return climbs_at.emplace(wall_spines, std::move(all)).first->second;
  };
  std::vector<SensitivityRow> rows;
  auto add = [&](const std::string& choice, const std::string& value, bool is_default,
                 const TradeStudyOptions& o) {
    SensitivityRow row{choice, value, is_default, {}, {}, {}};
    const auto& climbs = climbsAt(o.engaged_spines);
    for (std::size_t j = 0; j < hop_at_once.size(); ++j) {
      const MeasuredStudy st = scoreMeasured(o, climbs[j], hop_at_once[j], tables.at(o.load_model));
      row.best.push_back(st.best);
      row.lead.push_back(st.lead);
      bool all_lost = st.best != 0;
      for (const auto& r : st.rows) all_lost = all_lost && (!r.feasible || r.p_loss > 0.99);
      const std::string at = ", " + std::to_string(hop_at_once[j]) + " at once";
      if (all_lost) {
        row.note +=
            std::string(row.note.empty() ? "" : "; ") + "every N lost (P(loss) > 0.99)" + at;
      } else if (st.best == 0) {
        row.note += std::string(row.note.empty() ? "" : "; ") + "no N feasible" + at;
      }
    }
    rows.push_back(std::move(row));
  };
  add("(the options)", "-", true, options);
  for (int s : spines) {
    TradeStudyOptions o = options;
    o.engaged_spines = s;
    add("engaged_spines", std::to_string(s), s == options.engaged_spines, o);
  }
  for (double p : withOwn({0.01, 0.05, 0.2, 0.5}, options.grip_miss)) {
    TradeStudyOptions o = options;
    o.grip_miss = p;
    add("grip_miss", formatNumber(p), p == options.grip_miss, o);
  }
  for (TradeLoadModel m : models) {
    TradeStudyOptions o = options;
    o.load_model = m;
    add("load_model", loadModelName(m), m == options.load_model, o);
  }
  for (const auto& c : kNormalisationNames) {
    TradeStudyOptions o = options;
    o.normalisation = c.value;
    add("normalisation", std::string(c.name), c.value == options.normalisation, o);
  }
  for (bool on : {false, true}) {
    TradeStudyOptions o = options;
    o.coverage_in_measured = on;
    add("coverage_in_measured", on ? "true" : "false", on == options.coverage_in_measured, o);
  }
  for (double h : withOwn({25.4, 254.0, 1000.0}, options.mission_height)) {
    TradeStudyOptions o = options;
    o.mission_height = h;
    add("mission_height_m", formatNumber(h), h == options.mission_height, o);
  }
  return rows;
}

}  // namespace cliffhop::analysis
