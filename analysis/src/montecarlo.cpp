#include "cliffhop/analysis/montecarlo.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>

#include "cliffhop/analysis/tether_load_model.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/core/random.hpp"

namespace cliffhop::analysis {

namespace {

constexpr int kMinRobots = 2;
constexpr int kMaxRobots = 8;
constexpr int kMaxSpines = 100000;
constexpr std::int64_t kMaxTrials = 1'000'000'000'000;
constexpr int kMaxThreads = 1024;
/// Generator lanes per block: trial j of a block uses lane j mod kLanes. Part of the
/// reproducibility contract, like the block size.
constexpr std::size_t kLanes = 16;
using Lanes = Xoshiro256StarStarLanes<kLanes>;
static_assert(kMonteCarloBlockTrials % static_cast<std::int64_t>(kLanes) == 0);

// The hot loop: n draws of each lane summed as doubles in [1, 2). Built twice on x86-64, for
// AVX2 and for the baseline, and chosen at load time (an ifunc; no -march=native, which the
// project forbids). Both versions do the same integer steps and the same additions lane by
// lane in the same order, so they give bit-identical sums.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(__SANITIZE_ADDRESS__)
#define CLIFFHOP_MC_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CLIFFHOP_MC_CLONES
#endif
CLIFFHOP_MC_CLONES void sumUniform12(Lanes& gen, double* acc, int n) noexcept {
  gen.addUniform12(acc, n);
}

constexpr std::string_view kModelNames[] = {"shared", "tethered", "dynamic"};
constexpr std::string_view kCapacityNames[] = {"uniform", "normal", "fixed"};

std::string listText(const std::vector<int>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
  return out;
}

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// Mass of normal(mean, sd) inside [lo, hi].
double normalMassInside(const CapacityDistribution& d) {
  return normalCdf((d.hi - d.mean) / d.sd) - normalCdf((d.lo - d.mean) / d.sd);
}

// ---- spine samplers: one capacity [N] from lane l ------------------------------------------

struct NormalSampler {
  double mean, sd, lo, hi;
  double operator()(Lanes& g, std::size_t l) const noexcept {
    for (;;) {  // Marsaglia's polar method, truncated by rejection
      const double u = 2.0 * uniform01Fine(g.nextLane(l)) - 1.0;
      const double v = 2.0 * uniform01Fine(g.nextLane(l)) - 1.0;
      const double s = u * u + v * v;
      if (s <= 0.0 || s >= 1.0) continue;
      const double x = mean + sd * u * std::sqrt(-2.0 * std::log(s) / s);
      if (x >= lo && x <= hi) return x;
    }
  }
};

struct FixedSampler {
  double value;
  double operator()(Lanes& /*g*/, std::size_t /*l*/) const noexcept { return value; }
};

// ---- one row of the sweep, ready to run ----------------------------------------------------

struct RowPlan {
  int robots{0};
  int failing{0};
  int spines{0};
  std::int64_t trials{0};
  std::uint64_t stream{0};
  std::int64_t blocks{0};
  std::vector<formation::RobotMask> sets;  ///< the C(N, k) failing sets
  /// Pooled: requirement [N] of each set. Per anchor: unused.
  std::vector<double> pooled_load;
  /// Pooled uniform: the requirement in units of the sum of n doubles in [1, 2).
  std::vector<double> pooled_u;
  /// Per anchor: loads of every failing mask (index = mask), shared by the rows of one N.
  const std::vector<std::vector<double>>* table{nullptr};
};

void checkLoads(const std::vector<double>& loads, std::size_t want, const LoadModel& model,
                int robots, formation::RobotMask failing) {
  if (loads.size() != want) {
    throw std::invalid_argument("load model '" + model.name() + "' gave " +
                                std::to_string(loads.size()) + " loads for failing set " +
                                std::to_string(failing) + " of " + std::to_string(robots) +
                                " robots, expected " + std::to_string(want));
  }
  for (double x : loads) {
    if (std::isnan(x)) {
      throw std::invalid_argument("load model '" + model.name() + "' gave NaN for failing set " +
                                  std::to_string(failing) + " of " + std::to_string(robots) +
                                  " robots");
    }
  }
}

/// Runs the blocks of rows. Stateless apart from the configuration: any thread may run any
/// block and gets the same count.
class Kernel {
 public:
  Kernel(const MonteCarloOptions& o, bool pooled) : opts_(o), pooled_(pooled) {}

  std::int64_t runBlock(const RowPlan& row, std::int64_t block) const {
    const std::int64_t first = block * kMonteCarloBlockTrials;
    const std::int64_t count = std::min(kMonteCarloBlockTrials, row.trials - first);
    Lanes gen(blockSeed(opts_.seed, row.stream, static_cast<std::uint64_t>(block)));
    const CapacityDistribution& d = opts_.capacity;
    switch (d.kind) {
      case CapacityDistribution::Kind::kUniform:
        return pooled_ ? pooledUniform(row, gen, first, count)
                       : perAnchor(row, gen, first, count, UniformTag{});
      case CapacityDistribution::Kind::kNormal: {
        const NormalSampler s{d.mean, d.sd, d.lo, d.hi};
        return pooled_ ? pooledGeneric(row, gen, first, count, s)
                       : perAnchor(row, gen, first, count, s);
      }
      case CapacityDistribution::Kind::kFixed: {
        const FixedSampler s{d.mean};
        return pooled_ ? pooledGeneric(row, gen, first, count, s)
                       : perAnchor(row, gen, first, count, s);
      }
    }
    return 0;
  }

 private:
  struct UniformTag {};

  static std::int64_t pooledUniform(const RowPlan& row, Lanes& gen, std::int64_t first,
                                    std::int64_t count) {
    const int n = (row.robots - row.failing) * row.spines;
    const auto sets = static_cast<std::int64_t>(row.sets.size());
    const bool one_threshold = std::all_of(row.pooled_u.begin(), row.pooled_u.end(),
                                           [&](double x) { return x == row.pooled_u.front(); });
    std::int64_t failures = 0;
    for (std::int64_t base = first; base < first + count;
         base += static_cast<std::int64_t>(kLanes)) {
      alignas(64) std::array<double, kLanes> acc{};
      sumUniform12(gen, acc.data(), n);
      const auto valid =
          static_cast<std::size_t>(std::min<std::int64_t>(kLanes, first + count - base));
      if (one_threshold) {
        const double thr = row.pooled_u.front();
        for (std::size_t l = 0; l < valid; ++l) failures += acc[l] < thr ? 1 : 0;
      } else {
        for (std::size_t l = 0; l < valid; ++l) {
          const auto t = base + static_cast<std::int64_t>(l);
          failures += acc[l] < row.pooled_u[static_cast<std::size_t>(t % sets)] ? 1 : 0;
        }
      }
    }
    return failures;
  }

  template <class Sampler>
  static std::int64_t pooledGeneric(const RowPlan& row, Lanes& gen, std::int64_t first,
                                    std::int64_t count, const Sampler& sample) {
    const int n = (row.robots - row.failing) * row.spines;
    const auto sets = static_cast<std::int64_t>(row.sets.size());
    std::int64_t failures = 0;
    for (std::int64_t base = first; base < first + count;
         base += static_cast<std::int64_t>(kLanes)) {
      const auto valid =
          static_cast<std::size_t>(std::min<std::int64_t>(kLanes, first + count - base));
      for (std::size_t l = 0; l < kLanes; ++l) {
        double total = 0.0;
        for (int i = 0; i < n; ++i) total += sample(gen, l);
        if (l < valid) {
          const auto t = base + static_cast<std::int64_t>(l);
          failures += total < row.pooled_load[static_cast<std::size_t>(t % sets)] ? 1 : 0;
        }
      }
    }
    return failures;
  }

  template <class Sampler>
  std::int64_t perAnchor(const RowPlan& row, Lanes& gen, std::int64_t first, std::int64_t count,
                         const Sampler& sample) const {
    const int anchors = row.robots - row.failing;
    const int s = row.spines;
    const auto sets = static_cast<std::int64_t>(row.sets.size());
    const double lo = opts_.capacity.lo;
    const double width = opts_.capacity.hi - opts_.capacity.lo;
    const formation::RobotMask all = formation::allRobots(row.robots);
    // caps[a * kLanes + l]: capacity [N] of anchor a (a-th gripping robot) in lane l.
    std::vector<double> caps(static_cast<std::size_t>(anchors) * kLanes);
    std::int64_t failures = 0;
    for (std::int64_t base = first; base < first + count;
         base += static_cast<std::int64_t>(kLanes)) {
      for (int a = 0; a < anchors; ++a) {
        double* c = caps.data() + static_cast<std::size_t>(a) * kLanes;
        if constexpr (std::is_same_v<Sampler, UniformTag>) {
          alignas(64) std::array<double, kLanes> acc{};
          sumUniform12(gen, acc.data(), s);
          for (std::size_t l = 0; l < kLanes; ++l) c[l] = lo * s + width * (acc[l] - s);
        } else {
          for (std::size_t l = 0; l < kLanes; ++l) {
            double total = 0.0;
            for (int i = 0; i < s; ++i) total += sample(gen, l);
            c[l] = total;
          }
        }
      }
      const auto valid =
          static_cast<std::size_t>(std::min<std::int64_t>(kLanes, first + count - base));
      for (std::size_t l = 0; l < valid; ++l) {
        const auto t = base + static_cast<std::int64_t>(l);
        formation::RobotMask failed = row.sets[static_cast<std::size_t>(t % sets)];
        std::array<double, kMaxRobots> robot_cap{};
        for (int r = 0, a = 0; r < row.robots; ++r) {
          if (!formation::contains(failed, r))
            robot_cap[static_cast<std::size_t>(r)] = caps[a++ * kLanes + l];
        }
        for (;;) {  // the cascade: overloaded anchors let go, the rest are loaded again
          const std::vector<double>& loads = (*row.table)[failed];
          formation::RobotMask newly = 0;
          for (int r = 0, j = 0; r < row.robots; ++r) {
            if (formation::contains(failed, r)) continue;
            if (!(robot_cap[static_cast<std::size_t>(r)] >= loads[static_cast<std::size_t>(j)]))
              newly |= formation::robotBit(r);
            ++j;
          }
          if (newly == 0) break;
          failed |= newly;
          if (failed == all) {
            ++failures;
            break;
          }
        }
      }
    }
    return failures;
  }

  const MonteCarloOptions& opts_;
  bool pooled_;
};

}  // namespace

// ---- load models ---------------------------------------------------------------------------

SharedLoadModel::SharedLoadModel(double robot_mass, double gravity)
    : mass_(robot_mass), gravity_(gravity) {
  if (!(std::isfinite(robot_mass) && robot_mass > 0.0)) {
    throw InputError("must be > 0 kg, got " + formatNumber(robot_mass), "robot.mass_kg");
  }
  if (!(std::isfinite(gravity) && gravity > 0.0)) {
    throw InputError("must be > 0 m/s^2, got " + formatNumber(gravity),
                     "body.surface_gravity_m_s2");
  }
}

std::vector<double> SharedLoadModel::anchorLoads(int robots,
                                                 formation::RobotMask /*failing*/) const {
  return {static_cast<double>(robots) * mass_ * gravity_};
}

std::span<const std::string_view> knownLoadModelNames() { return kModelNames; }

std::unique_ptr<LoadModel> makeLoadModel(std::string_view name, const planner::Scenario& scenario) {
  if (name == "shared") {
    return std::make_unique<SharedLoadModel>(scenario.robot.mass, scenario.body.surface_gravity);
  }
  if (name == "tethered" || name == "dynamic") return makeTetherLoadModel(name, scenario);
  throw InputError("must be one of shared, tethered, dynamic, got '" + std::string(name) + "'",
                   "model");
}

// ---- capacity distributions ----------------------------------------------------------------

std::span<const std::string_view> capacityDistributionNames() { return kCapacityNames; }

std::string CapacityDistribution::name() const {
  return std::string(kCapacityNames[static_cast<std::size_t>(kind)]);
}

std::string CapacityDistribution::describe() const {
  switch (kind) {
    case Kind::kUniform:
      return "uniform [" + formatNumber(lo) + ", " + formatNumber(hi) + "] N";
    case Kind::kNormal:
      return "normal(" + formatNumber(mean) + ", " + formatNumber(sd) + ") in [" +
             formatNumber(lo) + ", " + formatNumber(hi) + "] N";
    case Kind::kFixed:
      return "fixed " + formatNumber(mean) + " N";
  }
  return "?";
}

double CapacityDistribution::expectedValue() const {
  switch (kind) {
    case Kind::kUniform:
      return 0.5 * (lo + hi);
    case Kind::kNormal: {
      const double a = (lo - mean) / sd;
      const double b = (hi - mean) / sd;
      const double phi_a = std::exp(-0.5 * a * a) / std::sqrt(2.0 * 3.14159265358979323846);
      const double phi_b = std::exp(-0.5 * b * b) / std::sqrt(2.0 * 3.14159265358979323846);
      return mean + sd * (phi_a - phi_b) / normalMassInside(*this);
    }
    case Kind::kFixed:
      return mean;
  }
  return mean;
}

void CapacityDistribution::validate() const {
  auto positive = [](double x, const char* key) {
    if (!(std::isfinite(x) && x > 0.0)) {
      throw InputError("must be > 0 N, got " + formatNumber(x), key);
    }
  };
  switch (kind) {
    case Kind::kFixed:
      positive(mean, "capacity.value");
      return;
    case Kind::kUniform:
    case Kind::kNormal:
      positive(lo, "capacity.lo");
      positive(hi, "capacity.hi");
      if (lo > hi) {
        throw InputError(
            "must not exceed capacity.hi (" + formatNumber(hi) + " N), got " + formatNumber(lo),
            "capacity.lo");
      }
      break;
  }
  if (kind == Kind::kNormal) {
    if (!std::isfinite(mean))
      throw InputError("must be finite, got " + formatNumber(mean), "capacity.mean");
    if (!(std::isfinite(sd) && sd > 0.0)) {
      throw InputError("must be > 0 N, got " + formatNumber(sd), "capacity.sd");
    }
    const double kept = normalMassInside(*this);
    if (!(kept >= 1e-3)) {
      throw InputError("normal(" + formatNumber(mean) + ", " + formatNumber(sd) + ") keeps only " +
                           formatNumber(kept, 3) + " of its mass in [" + formatNumber(lo) + ", " +
                           formatNumber(hi) +
                           "] N (at least 0.001 needed); widen the interval or move the mean",
                       "capacity.sd");
    }
  }
}

// ---- options -------------------------------------------------------------------------------

void MonteCarloOptions::validate() const {
  if (robots.empty()) throw InputError("must name at least one formation size", "robots");
  for (int n : robots) {
    if (n < kMinRobots || n > kMaxRobots) {
      throw InputError("must be in 2-8, got " + std::to_string(n), "robots");
    }
  }
  if (failing.empty()) throw InputError("must name at least one count", "failing");
  const int most = *std::max_element(robots.begin(), robots.end());
  for (int k : failing) {
    if (k < 1) throw InputError("must be >= 1, got " + std::to_string(k), "failing");
    if (k >= most) {
      throw InputError("must be less than the number of robots (" + listText(robots) + "), got " +
                           std::to_string(k),
                       "failing");
    }
  }
  for (int s : spines) {
    if (s < 1 || s > kMaxSpines) {
      throw InputError("must be in 1-" + std::to_string(kMaxSpines) + ", got " + std::to_string(s),
                       "spines");
    }
  }
  if (trials < 1 || trials > kMaxTrials) {
    throw InputError(
        "must be in 1-" + std::to_string(kMaxTrials) + ", got " + std::to_string(trials), "trials");
  }
  if (threads < 0 || threads > kMaxThreads) {
    throw InputError("must be in 0-" + std::to_string(kMaxThreads) + " (0: all cores), got " +
                         std::to_string(threads),
                     "threads");
  }
  capacity.validate();
}

MonteCarloOptions MonteCarloOptions::normalized() const {
  validate();
  MonteCarloOptions o = *this;
  auto tidy = [](std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  tidy(o.robots);
  tidy(o.failing);
  if (o.spines.empty()) {
    for (int s = 1; s <= 40; ++s) o.spines.push_back(s);
  }
  tidy(o.spines);
  return o;
}

MonteCarloOptions monteCarloOptionsFor(const planner::Scenario& scenario) {
  MonteCarloOptions o;
  o.capacity = CapacityDistribution::uniform(scenario.microspines.capacity.lo,
                                             scenario.microspines.capacity.hi);
  return o;
}

// ---- statistics ----------------------------------------------------------------------------

WilsonInterval wilsonInterval(std::int64_t successes, std::int64_t trials, double z) {
  if (trials <= 0) throw std::invalid_argument("wilsonInterval: trials must be > 0");
  if (successes < 0 || successes > trials) {
    throw std::invalid_argument("wilsonInterval: successes must be in [0, trials]");
  }
  const auto n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  WilsonInterval w{std::max(0.0, centre - half), std::min(1.0, centre + half)};
  if (successes == 0) w.low = 0.0;
  if (successes == trials) w.high = 1.0;
  return w;
}

std::vector<CriticalSpines> criticalSpines(std::span<const FailureRow> rows) {
  std::map<std::pair<int, int>, std::vector<const FailureRow*>> groups;
  for (const auto& r : rows) groups[{r.robots, r.failing}].push_back(&r);
  std::vector<CriticalSpines> out;
  for (const auto& [key, group] : groups) {
    CriticalSpines c{key.first, key.second, 0, false};
    int smallest = std::numeric_limits<int>::max();
    for (const FailureRow* r : group) {
      smallest = std::min(smallest, r->spines);
      if (r->p_fail >= 0.5) c.spines = std::max(c.spines, r->spines);
    }
    if (c.spines == 0) {
      c.bracketed = smallest == 1;
    } else {
      c.bracketed = std::any_of(group.begin(), group.end(), [&](const FailureRow* r) {
        return r->spines > c.spines && r->p_fail < 0.5;
      });
    }
    out.push_back(c);
  }
  return out;
}

std::vector<formation::RobotMask> failingSets(int robots, int failing) {
  std::vector<formation::RobotMask> out;
  if (robots < 1 || robots > 31 || failing < 0 || failing > robots) return out;
  for (formation::RobotMask m = 0; m < (formation::RobotMask{1} << robots); ++m) {
    if (std::popcount(m) == failing) out.push_back(m);
  }
  return out;
}

// ---- the run -------------------------------------------------------------------------------

namespace {

/// A row's requirement \p load [N] for the pooled uniform kernel: in units of the sum of
/// \p draws doubles in [1, 2), since the sum of draws capacities is
/// lo * draws + (hi - lo) * (that sum - draws).
double pooledThreshold(const CapacityDistribution& capacity, double load, double draws) {
  const double width = capacity.hi - capacity.lo;
  return width > 0.0 ? (load - capacity.lo * draws) / width + draws
                     : (load > capacity.lo * draws ? std::numeric_limits<double>::infinity()
                                                   : -std::numeric_limits<double>::infinity());
}

/// The pooled requirement of each failing set of \p sets, N = \p n.
std::vector<double> pooledLoads(const LoadModel& model, int n,
                                const std::vector<formation::RobotMask>& sets) {
  std::vector<double> pooled_load;
  for (formation::RobotMask f : sets) {
    const auto loads = model.anchorLoads(n, f);
    checkLoads(loads, 1, model, n, f);
    pooled_load.push_back(loads.front());
  }
  return pooled_load;
}

/// Fills \p table (per failing mask, the loads per anchor, N = \p n) for every mask the
/// cascade after k = \p failing failures can reach, those with at least k robots failed and at
/// least one anchored; masks already filled are kept.
void fillLoadTable(std::vector<std::vector<double>>& table, const LoadModel& model, int n,
                   int failing) {
  if (table.empty()) table.resize(std::size_t{1} << n);
  for (formation::RobotMask m = 1; m + 1 < (formation::RobotMask{1} << n); ++m) {
    const int failed = std::popcount(m);
    if (failed < failing || !table[m].empty()) continue;
    table[m] = model.anchorLoads(n, m);
    checkLoads(table[m], static_cast<std::size_t>(n - failed), model, n, m);
  }
}

RowPlan rowPlan(const MonteCarloOptions& o, int n, int k, int s,
                const std::vector<formation::RobotMask>& sets,
                const std::vector<double>& pooled_load) {
  RowPlan p;
  p.robots = n;
  p.failing = k;
  p.spines = s;
  p.trials = o.trials;
  p.stream = (static_cast<std::uint64_t>(n) << 48) ^ (static_cast<std::uint64_t>(k) << 32) ^
             static_cast<std::uint64_t>(s);
  p.blocks = (o.trials + kMonteCarloBlockTrials - 1) / kMonteCarloBlockTrials;
  p.sets = sets;
  p.pooled_load = pooled_load;
  const double draws = static_cast<double>((n - k) * s);
  for (double w : pooled_load) p.pooled_u.push_back(pooledThreshold(o.capacity, w, draws));
  return p;
}

/// The loads of every failing set, per N and mask for a per-anchor model.
using LoadTables = std::map<int, std::vector<std::vector<double>>>;

/// The rows of the sweep in (N, k, S) order, their loads computed once per failing set before
/// any thread starts; a per-anchor row points into \p tables.
std::vector<RowPlan> planRows(const MonteCarloOptions& o, const LoadModel& model,
                              LoadTables& tables) {
  const bool pooled = model.pooled();
  std::vector<RowPlan> plans;
  for (int n : o.robots) {
    for (int k : o.failing) {
      if (k >= n) continue;
      const std::vector<formation::RobotMask> sets = failingSets(n, k);
      std::vector<double> pooled_load;
      if (pooled) {
        pooled_load = pooledLoads(model, n, sets);
      } else {
        fillLoadTable(tables[n], model, n, k);
      }
      for (int s : o.spines) plans.push_back(rowPlan(o, n, k, s, sets, pooled_load));
    }
  }
  for (auto& p : plans) {
    if (!pooled) p.table = &tables.at(p.robots);
  }
  return plans;
}

/// One block of one row; each writes its own count.
struct Task {
  std::size_t row;
  std::int64_t block;
  std::int64_t work;  ///< capacities drawn, for the progress
};

/// The tasks of \p plans, row-major.
std::vector<Task> tasksOf(const std::vector<RowPlan>& plans) {
  std::vector<Task> tasks;
  for (std::size_t r = 0; r < plans.size(); ++r) {
    const auto per_trial =
        static_cast<std::int64_t>(plans[r].robots - plans[r].failing) * plans[r].spines;
    for (std::int64_t b = 0; b < plans[r].blocks; ++b) {
      const std::int64_t n =
          std::min(kMonteCarloBlockTrials, plans[r].trials - b * kMonteCarloBlockTrials);
      tasks.push_back({r, b, n * per_trial});
    }
  }
  return tasks;
}

/// The count of every task, run by \p threads threads (0: one per core, never more than the
/// tasks), the caller's among them; only the caller reports progress.
std::vector<std::int64_t> runTasks(const Kernel& kernel, const std::vector<RowPlan>& plans,
                                   const std::vector<Task>& tasks, int threads_option,
                                   const ProgressFn& progress) {
  std::int64_t total_work = 0;
  for (const Task& t : tasks) total_work += t.work;
  std::vector<std::int64_t> counts(tasks.size(), 0);
  std::atomic<std::size_t> next{0};
  std::atomic<std::int64_t> done_work{0};
  auto worker = [&](bool caller) {
    using Clock = std::chrono::steady_clock;
    auto last = Clock::now();
    for (;;) {
      const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= tasks.size()) return;
      counts[i] = kernel.runBlock(plans[tasks[i].row], tasks[i].block);
      const std::int64_t d =
          done_work.fetch_add(tasks[i].work, std::memory_order_relaxed) + tasks[i].work;
      if (caller && progress) {
        const auto now = Clock::now();
        if (now - last >= std::chrono::milliseconds(100)) {
          last = now;
          progress(static_cast<double>(d) / static_cast<double>(total_work), {});
        }
      }
    }
  };

  unsigned threads = threads_option > 0 ? static_cast<unsigned>(threads_option)
                                        : std::max(1U, std::thread::hardware_concurrency());
  threads =
      static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, tasks.size())));
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  try {
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker, false);
  } catch (...) {
    next.store(tasks.size());
    for (auto& th : pool) th.join();
    throw;
  }
  worker(true);
  for (auto& th : pool) th.join();
  return counts;
}

/// The rows of the result: each row's failures summed over its blocks in block order, with
/// its Wilson interval.
std::vector<FailureRow> failureRows(const std::vector<RowPlan>& plans,
                                    const std::vector<Task>& tasks,
                                    const std::vector<std::int64_t>& counts) {
  std::vector<FailureRow> rows;
  rows.reserve(plans.size());
  std::vector<std::int64_t> failures(plans.size(), 0);
  for (std::size_t i = 0; i < tasks.size(); ++i) failures[tasks[i].row] += counts[i];
  for (std::size_t r = 0; r < plans.size(); ++r) {
    FailureRow row;
    row.robots = plans[r].robots;
    row.failing = plans[r].failing;
    row.spines = plans[r].spines;
    row.trials = plans[r].trials;
    row.failures = failures[r];
    row.p_fail = static_cast<double>(row.failures) / static_cast<double>(row.trials);
    const WilsonInterval w = wilsonInterval(row.failures, row.trials);
    row.ci_low = w.low;
    row.ci_high = w.high;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

MonteCarloResult runMonteCarlo(const MonteCarloOptions& options, const LoadModel& model,
                               const ProgressFn& progress) {
  const MonteCarloOptions o = options.normalized();
  LoadTables tables;  // outlives the rows that point into it
  const std::vector<RowPlan> plans = planRows(o, model, tables);
  const std::vector<Task> tasks = tasksOf(plans);
  const Kernel kernel(o, model.pooled());
  const std::vector<std::int64_t> counts = runTasks(kernel, plans, tasks, o.threads, progress);
  if (progress) progress(1.0, {});

  MonteCarloResult result;
  result.model = model.name();
  result.rows = failureRows(plans, tasks, counts);
  result.critical = criticalSpines(result.rows);
  return result;
}

}  // namespace cliffhop::analysis
