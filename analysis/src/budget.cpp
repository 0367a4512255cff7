#include "cliffhop/analysis/budget.hpp"

#include <cmath>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/hop/burn_coast.hpp"

namespace cliffhop::analysis {

ClimbBudget fixedGaitBudget(const planner::Scenario& s, double propellant,
                            const GaitOptions& gait) {
  const int n = s.formation.robots;
  if (!(gait.hop_rise > 0.0) || !std::isfinite(gait.hop_rise)) {
    throw InputError("must be > 0 m, got " + formatNumber(gait.hop_rise), "hop_rise_m");
  }
  if (gait.hop_at_once < 1 || gait.hop_at_once >= n) {
    throw InputError("must be in [1, " + std::to_string(n - 1) + "] for " + std::to_string(n) +
                         " robots (someone must stay anchored), got " +
                         std::to_string(gait.hop_at_once),
                     "hop_at_once");
  }
  if (!(gait.throttle > 0.0 && gait.throttle <= 1.0)) {
    throw InputError("must be in (0, 1], got " + formatNumber(gait.throttle), "throttle");
  }
  if (!(gait.dwell >= 0.0) || !std::isfinite(gait.dwell)) {
    throw InputError("must be >= 0 s, got " + formatNumber(gait.dwell), "dwell_s");
  }
  if (!(propellant >= 0.0) || propellant > s.robot.mass - 1e-9 || !std::isfinite(propellant)) {
    throw InputError("must be in [0, robot mass), got " + formatNumber(propellant),
                     "propellant_kg");
  }

  ClimbBudget b;
  const double g = s.body.surface_gravity;
  const double thrust = gait.throttle * s.robot.thruster.thrust_max;
  const double isp = s.robot.thruster.isp;
  // The robot carries `propellant`; its dry mass is what the scenario's robot has without its own.
  const double m0 = s.robot.dryMass() + propellant;
  const auto first = hop::burnCoastForRise(m0, thrust, isp, g, gait.hop_rise);
  if (!first) {
    b.reason = "thrust-to-weight ratio " + formatNumber(thrust / (m0 * g), 4) +
               " <= 1: the robot cannot lift off";
    return b;
  }
  b.feasible = true;
  b.hop_time = first->flight_time;
  b.first_hop_propellant = first->propellant;

  double left = propellant;
  double mass = m0;
  double flight = 0.0;  // summed flight time of one robot's hops
  while (true) {
    double cost = first->propellant, dt = first->flight_time;
    if (gait.accounting == PropellantAccounting::kMassAware) {
      const auto h = hop::burnCoastForRise(mass, thrust, isp, g, gait.hop_rise);
      cost = h->propellant;
      dt = h->flight_time;
    }
    // A hop is made only with the propellant for all of it (1e-12 kg of rounding allowed).
    if (cost > left + 1e-12) {
      b.next_hop_propellant = cost;
      break;
    }
    left -= cost;
    mass -= cost;
    flight += dt;
    b.last_hop_propellant = cost;
    ++b.hops_per_robot;
  }
  b.cycles = b.hops_per_robot;
  b.climb = b.hops_per_robot * gait.hop_rise;
  // Each round: ceil(N / n) groups hop one after the other.
  const int groups = (n + gait.hop_at_once - 1) / gait.hop_at_once;
  b.time = groups * (flight + b.hops_per_robot * gait.dwell);
  b.propellant_left = std::max(left, 0.0);
  b.final_mass = mass;
  return b;
}

}  // namespace cliffhop::analysis
