#include "cliffhop/dynamics/hop_optimizer.hpp"

#include <cmath>

#include <Eigen/Core>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::dynamics {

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

HopSolution optimizeHop(const HopRequest& request, const HopOptimizerOptions& options) {
  HopSolution sol = precheckHop(request, "ipopt");
  if (!sol.reason.empty()) return sol;
  HopCollocation nlp(request, options.mesh);
  NlpResult r = solveWithIpopt(nlp, options.ipopt);
  // A hop that cannot arrive slowly enough on a coast alone gets a braking burn.
  if ((r.status == NlpStatus::kInfeasible || r.status == NlpStatus::kFailed ||
       r.status == NlpStatus::kIterationLimit) &&
      options.mesh.brake_intervals == 0) {
    HopMesh braking = options.mesh;
    braking.brake_intervals = 3;
    HopCollocation retry(request, braking);
    const NlpResult r2 = solveWithIpopt(retry, options.ipopt);
    if (r2.status == NlpStatus::kSolved || r2.status == NlpStatus::kSolvedAcceptable) {
      HopSolution decoded = retry.decode(r2.x);
      decoded.solver = sol.solver;
      decoded.impulsive_bound = sol.impulsive_bound;
      decoded.iterations = r.iterations + r2.iterations;
      decoded.solve_time_s = r.solve_time_s + r2.solve_time_s;
      decoded.status = HopStatus::kOptimal;
      return decoded;
    }
  }
  HopSolution decoded = nlp.decode(r.x);
  decoded.solver = sol.solver;
  decoded.impulsive_bound = sol.impulsive_bound;
  decoded.iterations = r.iterations;
  decoded.solve_time_s = r.solve_time_s;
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

}  // namespace cliffhop::dynamics
