#include "cliffhop/hop/hop_optimizer.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::hop {

double impulsiveBound(const HopRequest& r) {
  double dv = 0.0;
  if (r.gravity.isUniform()) {
    // The slowest ballistic arc through a point h up and d across: v^2 = g (h + sqrt(h^2 + d^2))
    // (straight up it is sqrt(2 g h)).
    const Eigen::Vector3d d = r.target_W - r.start_W;
    const double h = d.z(), across = std::hypot(d.x(), d.y());
    dv = std::sqrt(r.gravity.surfaceGravity() * (h + std::hypot(h, across)));
  } else {
    // Energy alone: a kick of sqrt(2 dPhi) at least.
    const double dphi = r.gravity.potential(r.target_W) - r.gravity.potential(r.start_W);
    dv = dphi > 0.0 ? std::sqrt(2.0 * dphi) : 0.0;
  }
  return r.takeoffMass() * (1.0 - std::exp(-dv / (r.robot.thruster.isp * kStandardGravity)));
}

namespace {

// A hop whose guess lands faster than this many times the touchdown limit is solved with a
// braking burn first. A heuristic of the order of the attempts only, not of the answer; a hop
// 3 m across and 5 m up on Mars lands its guess at 1.5 times the limit and still has a
// coast-only optimum.
constexpr double kBrakeFirst = 1.75;

// Why the request cannot be met without solving anything; empty when it may be feasible.
std::string whyInfeasible(const HopRequest& r, HopStatus& status) {
  const double m0 = r.takeoffMass();
  const double weight = m0 * r.gravity.surfaceGravity();
  const double twr = r.robot.thruster.thrust_max / weight;
  status = HopStatus::kInfeasible;
  if (!(twr > 1.0)) {
    return "thrust-to-weight ratio " + formatNumber(twr, 4) +
           " <= 1: " + formatNumber(r.robot.thruster.thrust_max, 4) + " N of thrust cannot lift " +
           formatNumber(m0, 4) + " kg against " + formatNumber(r.gravity.surfaceGravity(), 4) +
           " m/s^2";
  }
  const double aboard = m0 - r.robot.dryMass();
  const double bound = impulsiveBound(r);
  if (bound > aboard) {
    return "needs at least " + formatNumber(bound * 1000.0, 4) +
           " g of propellant (impulsive bound), " + formatNumber(aboard * 1000.0, 4) + " g aboard";
  }
  if (!r.gravity.isUniform()) {
    // The target must be bound to the body: reaching it from rest must need less energy than
    // escape from the start (otherwise it lies beyond escape and no hop comes back).
    const double dphi = r.gravity.potential(r.target_W) - r.gravity.potential(r.start_W);
    const double escape = -r.gravity.potential(r.start_W);
    if (dphi >= escape) {
      status = HopStatus::kEscape;
      return "the target lies beyond escape: it needs " + formatNumber(std::sqrt(2 * dphi), 4) +
             " m/s, escape speed is " + formatNumber(std::sqrt(2 * escape), 4) + " m/s";
    }
  }
  if ((r.target_W - r.start_W).norm() < 1e-9) return "start and target coincide";
  status = HopStatus::kOptimal;
  return {};
}

}  // namespace

HopSolution precheckHop(const HopRequest& request, std::string solver) {
  HopSolution sol;
  sol.solver = std::move(solver);
  sol.impulsive_bound = impulsiveBound(request);
  HopStatus status = HopStatus::kOptimal;
  sol.reason = whyInfeasible(request, status);
  sol.status = sol.reason.empty() ? HopStatus::kNotConverged : status;
  return sol;
}

namespace {

HopSolution optimizeHopAtMesh(const HopRequest& request, const HopOptimizerOptions& options) {
  HopSolution sol = precheckHop(request, "ipopt");
  if (!sol.reason.empty()) return sol;
  int iterations = 0;
  double solve_time = 0.0;
  auto solve = [&](const HopCollocation& nlp, const IpoptSettings& settings) {
    NlpResult r = solveWithIpopt(nlp, settings);
    iterations += r.iterations;
    solve_time += r.solve_time_s;
    return r;
  };
  auto solved = [](const NlpResult& r) {
    return r.status == NlpStatus::kSolved || r.status == NlpStatus::kSolvedAcceptable;
  };
  auto brakingMesh = [&] {
    HopMesh braking = options.mesh;
    braking.brake_intervals = 3;
    return braking;
  };
  auto braked = [&](const HopCollocation& retry, const NlpResult& r2) {
    HopSolution decoded = retry.decode(r2.x);
    decoded.solver = sol.solver;
    decoded.impulsive_bound = sol.impulsive_bound;
    decoded.iterations = iterations;
    decoded.solve_time_s = solve_time;
    decoded.status = HopStatus::kOptimal;
    return decoded;
  };
  HopCollocation nlp(request, options.mesh);
  // When even the guess's coast, the slowest ballistic arc through the target, lands much too
  // fast (a level or downward hop), no coast-only hop will do: the braking burn comes first,
  // instead of after the hundred iterations it takes Ipopt to prove the coast-only hop
  // infeasible. The braking mesh holds every coast-only hop too.
  const bool brake_first =
      options.mesh.brake_intervals == 0 && nlp.decode(nlp.initialGuess()).touchdown_speed >
                                               kBrakeFirst * request.limits.touchdown_speed_max;
  if (brake_first) {
    HopCollocation retry(request, brakingMesh());
    const NlpResult r2 = solve(retry, options.ipopt);
    if (solved(r2)) return braked(retry, r2);
  }
  NlpResult r;
  bool cold = true;
  if (options.warm_start) {
    // The guess is near the optimum for most hops: a small barrier keeps Ipopt near it, where
    // Ipopt's default (mu 0.1, bound_push 0.01) first leads the iterates along the central path
    // far from it, and some twenty iterations bring them back. A warm start that finds the
    // coast-only hop infeasible goes straight to the braking burn, whose mesh holds every
    // coast-only hop too.
    IpoptSettings warm = options.ipopt;
    warm.warm_start = true;
    warm.mu_init = options.warm_mu_init;
    warm.max_iterations = std::min(options.warm_iterations, options.ipopt.max_iterations);
    r = solve(nlp, warm);
    cold = !solved(r) && r.status != NlpStatus::kInfeasible;
  }
  if (cold) r = solve(nlp, options.ipopt);
  // A hop that cannot arrive slowly enough on a coast alone gets a braking burn.
  if ((r.status == NlpStatus::kInfeasible || r.status == NlpStatus::kFailed ||
       r.status == NlpStatus::kIterationLimit) &&
      options.mesh.brake_intervals == 0 && !brake_first) {
    HopCollocation retry(request, brakingMesh());
    const NlpResult r2 = solve(retry, options.ipopt);
    if (solved(r2)) return braked(retry, r2);
  }
  HopSolution decoded = nlp.decode(r.x);
  decoded.solver = sol.solver;
  decoded.impulsive_bound = sol.impulsive_bound;
  decoded.iterations = iterations;
  decoded.solve_time_s = solve_time;
  switch (r.status) {
    case NlpStatus::kSolved:
    case NlpStatus::kSolvedAcceptable:
      decoded.status = HopStatus::kOptimal;
      break;
    case NlpStatus::kInfeasible:
      decoded.status = HopStatus::kInfeasible;
      decoded.reason = "no hop meets the limits (Ipopt: " + r.message + ")";
      break;
    default:
      decoded.status = HopStatus::kNotConverged;
      decoded.reason = "Ipopt: " + r.message;
      break;
  }
  if (decoded.status == HopStatus::kOptimal && !request.gravity.isUniform()) {
    for (const HopNode& n : decoded.nodes) {
      const double esc = std::sqrt(-2.0 * request.gravity.potential(n.p_W));
      if (n.v_W.norm() >= esc) {
        decoded.status = HopStatus::kEscape;
        decoded.reason = "the hop would exceed the local escape speed";
      }
    }
  }
  return decoded;
}

}  // namespace

HopSolution optimizeHop(const HopRequest& request, const HopOptimizerOptions& options) {
  HopSolution full = optimizeHopAtMesh(request, options);
  // No nodes: refused before any solve (precheckHop), which no throttle helps.
  const bool failed =
      full.status == HopStatus::kInfeasible || full.status == HopStatus::kNotConverged;
  if (!failed || !options.throttle_fallback || !options.mesh.full_thrust || full.nodes.empty()) {
    return full;
  }
  // Bang-bang is the optimum of a hop the wheels can steer; where its burns are too short for
  // them to turn the thrust, a throttled one may be long enough.
  HopOptimizerOptions throttled = options;
  throttled.mesh.full_thrust = false;
  throttled.warm_start = false;  // the warm start's guess is the full-thrust burn that failed
  HopSolution t = optimizeHopAtMesh(request, throttled);
  t.iterations += full.iterations;
  t.solve_time_s += full.solve_time_s;
  if (t.status == HopStatus::kOptimal || t.status == HopStatus::kEscape) return t;
  full.iterations = t.iterations;
  full.solve_time_s = t.solve_time_s;
  return full;
}

}  // namespace cliffhop::hop
