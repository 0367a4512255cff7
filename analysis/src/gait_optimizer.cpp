#include "cliffhop/analysis/gait_optimizer.hpp"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/planner/stance_checker.hpp"

namespace cliffhop::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The grip sites of one round of a fixed gait on the flat wall y = 0: site r is robot r's
/// start, site N + r the same raised by the rise. Exact positions, so that the stance checker
/// sees the rise itself and not the nearest site of a grid.
class RoundSites final : public planner::SiteSource {
 public:
  RoundSites(const planner::Scenario& s, double rise, const formation::GripCapacity& grip) {
    for (int raised = 0; raised < 2; ++raised) {
      for (const Eigen::Vector3d& p : s.formation.positions) {
        planner::PlannerSite site;
        site.position = Eigen::Vector3d(p.x(), 0.0, p.z() + raised * rise);
        site.grip = grip;
        sites_.push_back(site);
      }
    }
  }
  [[nodiscard]] std::size_t size() const override { return sites_.size(); }
  [[nodiscard]] const planner::PlannerSite& site(std::size_t i) const override { return sites_[i]; }
  void near(const Eigen::Vector3d& p, double radius,
            std::vector<std::uint32_t>& out) const override {
    out.clear();
    for (std::size_t i = 0; i < sites_.size(); ++i) {
      if ((sites_[i].position - p).norm() <= radius) out.push_back(static_cast<std::uint32_t>(i));
    }
  }
  [[nodiscard]] std::optional<SignedDistance> clearance() const override { return std::nullopt; }

 private:
  std::vector<planner::PlannerSite> sites_;
};

void checkOptions(const GaitSearchOptions& o) {
  auto positive = [](double v, const char* key, const char* unit) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError("must be > 0" + std::string(unit) + ", got " + formatNumber(v), key);
    }
  };
  positive(o.wall_spines, "wall_spines", "");
  positive(o.rise_min, "rise_min_m", " m");
  positive(o.rise_step, "rise_step_m", " m");
  positive(o.rise_tol, "rise_tol_m", " m");
  if (!(o.contingency_margin_min >= 1.0) || !std::isfinite(o.contingency_margin_min)) {
    throw InputError("must be >= 1, got " + formatNumber(o.contingency_margin_min),
                     "contingency_margin_min");
  }
  if (o.max_evaluations < 10) {
    throw InputError("must be >= 10, got " + std::to_string(o.max_evaluations), "max_evaluations");
  }
  if (o.hop_at_once_max < 0) {
    throw InputError("must be >= 0, got " + std::to_string(o.hop_at_once_max), "hop_at_once_max");
  }
}

GaitOptions massAware(GaitOptions g) {
  g.accounting = PropellantAccounting::kMassAware;
  return g;
}

/// The NLopt problem of one hop_at_once: maximise the continuous climb over (rise, throttle),
/// the variables whose range is not empty (\ref free) given to NLopt, the others held.
struct ClimbObjective {
  const planner::Scenario* scenario;
  double propellant;
  GaitOptions gait;
  std::array<double, 2> point{};  // (rise, throttle); the held variables keep their value
  std::vector<int> free;          // which of them NLopt varies
  int evaluations{0};
  std::exception_ptr error;

  double climb(double rise, double throttle) {
    ++evaluations;
    GaitOptions g = gait;
    g.hop_rise = rise;
    g.throttle = throttle;
    const ClimbBudget b = fixedGaitBudget(*scenario, propellant, g);
    return b.feasible ? rise * b.fractionalHops() : 0.0;
  }
};

double objectiveFn(unsigned n, const double* x, double* grad, void* data) {
  auto* o = static_cast<ClimbObjective*>(data);
  if (grad) std::fill(grad, grad + n, 0.0);  // derivative-free: never asked
  try {
    std::array<double, 2> p = o->point;
    for (unsigned i = 0; i < n; ++i) p[static_cast<std::size_t>(o->free[i])] = x[i];
    return o->climb(p[0], p[1]);
  } catch (...) {  // never through NLopt's C frames
    o->error = std::current_exception();
    return 0.0;
  }
}

/// The end of the run of valid rises from rise_min (the file comment of the header).
struct RunBound {
  double rise{0.0};
  GaitLimit limit{GaitLimit::kNone};
  planner::StanceCode code{planner::StanceCode::kValid};
  std::string reason;
  double contingency_margin{0.0};
};

RunBound runBound(const planner::Scenario& s, double mass, int hop_at_once,
                  const GaitSearchOptions& o, bool contingency) {
  RunBound b;
  const double cap = 2.0 * s.tethers.max_length;
  RoundVerdict v = checkGaitRound(s, mass, o.rise_min, hop_at_once, o, contingency);
  if (!v.valid) {
    b.limit = v.limit;
    b.code = v.code;
    b.reason = v.reason;
    return b;
  }
  double ok = o.rise_min, ok_margin = v.contingency_margin;
  double bad = -1.0;
  for (int i = 1;; ++i) {
    const double d = o.rise_min + i * o.rise_step;
    if (d > cap + 1e-12) break;
    v = checkGaitRound(s, mass, d, hop_at_once, o, contingency);
    if (!v.valid) {
      bad = d;
      b.limit = v.limit;
      b.code = v.code;
      b.reason = v.reason;
      break;
    }
    ok = d;
    ok_margin = v.contingency_margin;
  }
  if (bad < 0.0) {
    b.rise = ok;
    b.limit = GaitLimit::kRiseCap;
    b.reason = "no stance fails up to " + formatNumber(cap, 4) + " m";
    b.contingency_margin = ok_margin;
    return b;
  }
  while (bad - ok > o.rise_tol) {
    const double mid = 0.5 * (ok + bad);
    v = checkGaitRound(s, mass, mid, hop_at_once, o, contingency);
    if (v.valid) {
      ok = mid;
      ok_margin = v.contingency_margin;
    } else {
      bad = mid;
      b.limit = v.limit;
      b.code = v.code;
      b.reason = v.reason;
    }
  }
  b.rise = ok;
  b.contingency_margin = ok_margin;
  return b;
}

/// The better of two choices: the higher whole-hop climb, then the shorter time.
bool better(const ClimbBudget& a, const ClimbBudget& b) {
  if (!b.feasible) return a.feasible;
  if (!a.feasible) return false;
  const double tol = 1e-9 * std::max(1.0, b.climb);
  if (a.climb > b.climb + tol) return true;
  if (a.climb < b.climb - tol) return false;
  return a.time < b.time * (1.0 - 1e-12);
}

/// The best gait with \p hop_at_once robots at a time (its rise bound already found).
GaitChoice optimiseOne(const planner::Scenario& s, double propellant, const GaitOptions& baseline,
                       const RoundVerdict& baseline_round, const RiseBound& bound, int hop_at_once,
                       const GaitSearchOptions& o) {
  GaitChoice c;
  c.bound = bound;
  c.gait = massAware(baseline);
  c.gait.hop_at_once = hop_at_once;
  if (!(bound.rise_max > 0.0)) {
    c.budget.reason = "no rise of at least " + formatNumber(o.rise_min, 3) +
                      " m has valid stances: " + bound.reason;
    return c;
  }
  const double m0 = s.robot.dryMass() + propellant;
  const double g = s.body.surface_gravity;
  const double lift = m0 * g / s.robot.thruster.thrust_max;  // throttle that just hovers
  if (!(lift < 1.0)) {
    c.budget.reason = "thrust-to-weight ratio " + formatNumber(1.0 / lift, 4) +
                      " <= 1 at full thrust: the robot cannot lift off";
    return c;
  }
  const double rise_lo = std::min(o.rise_min, bound.rise_max);
  // Throttle from just above hover (below it the robot cannot lift off) to full.
  const double throttle_lo = 1.01 * lift < 1.0 ? 1.01 * lift : 0.5 * (1.0 + lift);
  const std::array<double, 2> lo{rise_lo, throttle_lo};
  const std::array<double, 2> hi{bound.rise_max, 1.0};
  std::array<double, 2> x{std::clamp(baseline.hop_rise, lo[0], hi[0]),
                          std::clamp(baseline.throttle, lo[1], hi[1])};

  ClimbObjective obj{&s, propellant, c.gait, x, {}, 0, {}};
  for (int i = 0; i < 2; ++i) {
    if (hi[static_cast<std::size_t>(i)] - lo[static_cast<std::size_t>(i)] > 1e-9) {
      obj.free.push_back(i);
    }
  }
  double f = 0.0;
  nlopt_result rc = NLOPT_SUCCESS;
  if (!obj.free.empty()) {
    // BOBYQA (a quadratic model in a trust region, bounds respected) for two variables; it
    // needs two, so a lone one (the rise has a single valid value) goes to Sbplx.
    const auto n = static_cast<unsigned>(obj.free.size());
    nlopt_opt opt = nlopt_create(n == 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX, n);
    std::vector<double> l, h, z, step, xtol;
    for (int i : obj.free) {
      const auto k = static_cast<std::size_t>(i);
      l.push_back(lo[k]);
      h.push_back(hi[k]);
      z.push_back(x[k]);
      step.push_back(0.25 * (hi[k] - lo[k]));
      xtol.push_back(i == 0 ? 0.1 * o.rise_tol : 1e-7);
    }
    nlopt_set_lower_bounds(opt, l.data());
    nlopt_set_upper_bounds(opt, h.data());
    nlopt_set_max_objective(opt, objectiveFn, &obj);
    nlopt_set_initial_step(opt, step.data());
    nlopt_set_xtol_abs(opt, xtol.data());
    nlopt_set_ftol_rel(opt, 1e-12);
    nlopt_set_maxeval(opt, o.max_evaluations);
    rc = nlopt_optimize(opt, z.data(), &f);
    nlopt_destroy(opt);
    if (obj.error) std::rethrow_exception(obj.error);
    for (std::size_t i = 0; i < obj.free.size(); ++i) {
      x[static_cast<std::size_t>(obj.free[i])] = z[i];
    }
  } else {
    f = obj.climb(x[0], x[1]);
  }
  c.evaluations = obj.evaluations;
  c.nlopt_status = static_cast<int>(rc);
  // The bounds are where the optimum is expected (the file comment): BOBYQA stops within its
  // tolerance of them; put it on them when that is no worse.
  for (int i = 0; i < 2; ++i) {
    const double tol = i == 0 ? o.rise_tol : 1e-6;
    if (hi[i] - x[i] < tol && obj.climb(i == 0 ? hi[0] : x[0], i == 1 ? hi[1] : x[1]) >= f) {
      x[i] = hi[i];
      f = obj.climb(x[0], x[1]);
    }
  }

  GaitOptions best = c.gait;
  best.hop_rise = x[0];
  best.throttle = x[1];
  ClimbBudget best_b = fixedGaitBudget(s, propellant, best);
  bool trimmed = false;
  // Whole hops: with H hops at the optimum, the longest rise that still allows H + j hops
  // (hops fall with the rise) climbs (H + j) times it, which may beat H times the optimum's
  // rise; if H + 1 does not, H + 2 cannot (a shorter rise and no leftover).
  for (int j = 0; j < 2 && best_b.feasible; ++j) {
    const int want = best_b.hops_per_robot + 1;
    GaitOptions t = best;
    t.hop_rise = lo[0];
    if (fixedGaitBudget(s, propellant, t).hops_per_robot < want) break;
    double a = lo[0], b = best.hop_rise;
    while (b - a > 1e-9 * b) {
      t.hop_rise = 0.5 * (a + b);
      (fixedGaitBudget(s, propellant, t).hops_per_robot >= want ? a : b) = t.hop_rise;
    }
    t.hop_rise = a;
    const ClimbBudget tb = fixedGaitBudget(s, propellant, t);
    if (!better(tb, best_b)) break;
    best_b = tb;
    c.gait = t;
    trimmed = true;
  }
  if (!trimmed) c.gait = best;
  c.budget = best_b;
  // The given gait competes when its stances are valid with this hop_at_once.
  if (baseline.hop_at_once == hop_at_once && baseline_round.valid) {
    const ClimbBudget bb = fixedGaitBudget(s, propellant, massAware(baseline));
    if (better(bb, c.budget)) {
      c.budget = bb;
      c.gait = massAware(baseline);
      trimmed = false;
    }
  }
  // The scan steps rise_step: make sure no narrower gap of invalid rises hides under the choice.
  c.round = checkGaitRound(s, m0, c.gait.hop_rise, hop_at_once, o);
  if (!c.round.valid) {
    c.budget.feasible = false;
    c.budget.reason = "the chosen rise " + formatNumber(c.gait.hop_rise, 5) +
                      " m has an invalid stance: " + c.round.reason;
    return c;
  }
  if (c.gait.hop_rise >= bound.rise_max - 2.0 * o.rise_tol || trimmed) {
    c.binding.push_back(bound.limit);
  }
  if (trimmed) c.binding.push_back(GaitLimit::kWholeHops);
  if (c.gait.throttle >= 1.0 - 1e-6) c.binding.push_back(GaitLimit::kThrustLimit);
  return c;
}

}  // namespace

const char* toString(GaitLimit limit) noexcept {
  switch (limit) {
    case GaitLimit::kNone:
      return "none";
    case GaitLimit::kTetherReach:
      return "tether_reach";
    case GaitLimit::kAnchorGrip:
      return "anchor_grip";
    case GaitLimit::kContingency:
      return "contingency";
    case GaitLimit::kOverlap:
      return "overlap";
    case GaitLimit::kStatics:
      return "statics";
    case GaitLimit::kRiseCap:
      return "rise_cap";
    case GaitLimit::kThrustLimit:
      return "thrust_limit";
    case GaitLimit::kWholeHops:
      return "whole_hops";
  }
  return "none";
}

GaitLimit limitOf(planner::StanceCode code) noexcept {
  switch (code) {
    case planner::StanceCode::kTetherOverStretched:
    case planner::StanceCode::kEquilibriumOverStretched:
      return GaitLimit::kTetherReach;
    case planner::StanceCode::kAnchorOverloaded:
      return GaitLimit::kAnchorGrip;
    case planner::StanceCode::kContingencyAnchorOverloaded:
    case planner::StanceCode::kContingencyOverStretched:
    case planner::StanceCode::kContingencyNoEquilibrium:
    case planner::StanceCode::kCatchFailed:
    case planner::StanceCode::kCatchAnchorOverloaded:
      return GaitLimit::kContingency;
    case planner::StanceCode::kRobotsOverlap:
      return GaitLimit::kOverlap;
    case planner::StanceCode::kValid:
      return GaitLimit::kNone;
    case planner::StanceCode::kStaticsFailed:
    case planner::StanceCode::kUnusableSite:
      return GaitLimit::kStatics;
  }
  return GaitLimit::kStatics;
}

std::string describe(GaitLimit limit) {
  switch (limit) {
    case GaitLimit::kNone:
      return "no constraint";
    case GaitLimit::kTetherReach:
      return "tether reach: a longer hop stretches a tether beyond its stop";
    case GaitLimit::kAnchorGrip:
      return "anchor grip: a longer hop pulls the tethers taut and overloads an anchor at rest";
    case GaitLimit::kContingency:
      return "contingency: after a longer hop the anchors could not hold a hopping robot that "
             "fails to grip";
    case GaitLimit::kOverlap:
      return "overlap: a longer hop puts two robots in the same place";
    case GaitLimit::kStatics:
      return "statics: the equilibrium of a longer hop's stance was not found";
    case GaitLimit::kRiseCap:
      return "the search's cap on the rise, twice the tethers' stop";
    case GaitLimit::kThrustLimit:
      return "thrust limit: full thrust, the least gravity loss";
    case GaitLimit::kWholeHops:
      return "whole hops: the rise is trimmed so that a whole number of hops uses all the "
             "propellant";
  }
  return "no constraint";
}

RoundVerdict checkGaitRound(const planner::Scenario& s, double mass, double rise, int hop_at_once,
                            const GaitSearchOptions& o, bool contingency) {
  const int n = s.formation.robots;
  const RoundSites sites(
      s, rise,
      formation::GripCapacity::isotropic(o.wall_spines * s.microspines.capacity_mean,
                                         s.microspines.pull_off_fraction));
  planner::StanceOptions so;
  so.dynamic_catch = o.dynamic_catch;
  const planner::StanceChecker checker(s, sites, so);
  std::vector<std::uint32_t> stance(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) stance[static_cast<std::size_t>(r)] = static_cast<std::uint32_t>(r);
  RoundVerdict v;
  v.equilibrium_margin = v.contingency_margin = kInf;
  auto take = [&](const planner::StanceVerdict& sv) {
    if (!sv.valid()) {
      v.reason = sv.reason;
      v.code = sv.code;
      v.limit = limitOf(sv.code);
      return false;
    }
    v.equilibrium_margin = std::min(v.equilibrium_margin, sv.equilibrium_margin);
    v.contingency_margin = std::min(v.contingency_margin, sv.contingency_margin);
    if (sv.contingency_margin < o.contingency_margin_min) {
      v.reason = "contingency: margin " + formatNumber(sv.contingency_margin, 4) + " below the " +
                 formatNumber(o.contingency_margin_min, 4) + " required";
      v.limit = GaitLimit::kContingency;
      return false;
    }
    return true;
  };
  for (int g0 = 0; g0 < n; g0 += hop_at_once) {
    const int g1 = std::min(n, g0 + hop_at_once);
    const formation::RobotMask hopping = formation::robotRange(g0, g1);
    if (!take(checker.check(stance, mass, contingency ? hopping : 0))) return v;
    for (int k = g0; k < g1; ++k) {
      stance[static_cast<std::size_t>(k)] += static_cast<std::uint32_t>(n);
    }
    if (!take(checker.check(stance, mass, 0))) return v;
  }
  v.valid = true;
  return v;
}

RiseBound riseBound(const planner::Scenario& s, double mass, int hop_at_once,
                    const GaitSearchOptions& o) {
  checkOptions(o);
  const int n = s.formation.robots;
  if (hop_at_once < 1 || hop_at_once >= n) {
    throw InputError(
        "must be in [1, " + std::to_string(n - 1) + "], got " + std::to_string(hop_at_once),
        "hop_at_once");
  }
  RiseBound b;
  const RunBound full = runBound(s, mass, hop_at_once, o, true);
  b.rise_max = full.rise;
  b.limit = full.limit;
  b.code = full.code;
  b.reason = full.reason;
  b.contingency_margin = full.contingency_margin;
  const RunBound rest = runBound(s, mass, hop_at_once, o, false);
  b.rise_max_at_rest = rest.rise;
  b.limit_at_rest = rest.limit;
  b.code_at_rest = rest.code;
  return b;
}

GaitOptimum optimiseGait(const planner::Scenario& s, double propellant, const GaitOptions& baseline,
                         const GaitSearchOptions& o) {
  checkOptions(o);
  GaitOptimum out;
  // Validates the baseline and the propellant (InputError).
  out.baseline = fixedGaitBudget(s, propellant, massAware(baseline));
  const double m0 = s.robot.dryMass() + propellant;
  out.baseline_round = checkGaitRound(s, m0, baseline.hop_rise, baseline.hop_at_once, o);
  const int n = s.formation.robots;
  const int k_max = o.hop_at_once_max > 0 ? std::min(o.hop_at_once_max, n - 1) : n - 1;
  for (int k = 1; k <= k_max; ++k) {
    const RiseBound bound = riseBound(s, m0, k, o);
    out.per_gait.push_back(optimiseOne(s, propellant, baseline, out.baseline_round, bound, k, o));
  }
  const GaitChoice* best = nullptr;
  for (const GaitChoice& c : out.per_gait) {
    if (c.budget.feasible && (!best || better(c.budget, best->budget))) best = &c;
  }
  if (!best) {
    out.reason = out.per_gait.empty() ? "no gait to try" : out.per_gait.front().budget.reason;
    return out;
  }
  out.feasible = true;
  out.best = *best;
  const double base = out.baseline.feasible ? out.baseline.climb : 0.0;
  out.gain = out.best.budget.climb - base;
  out.gain_fraction = base > 0.0 ? out.gain / base : 0.0;
  return out;
}

double burnCoastPropellantPerMetre(double mass, double thrust, double isp, double g, double rise) {
  const double n = thrust / (mass * g);
  if (!(n > 1.0) || !(rise > 0.0)) return kInf;
  const double c = isp * kStandardGravity;
  return (mass / c) * std::sqrt(2.0 * g / rise) * std::sqrt(n / (n - 1.0));
}

}  // namespace cliffhop::analysis
