#include "cliffhop/planner/exact_hop.hpp"

#include "cliffhop/core/format.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/hop/hop_replay.hpp"
#include "cliffhop/hop/hop_shooting.hpp"

namespace cliffhop::planner {

hop::HopOptimizerOptions exactHopOptions() {
  hop::HopOptimizerOptions options;
  options.ipopt.max_iterations = kExactHopIpoptIterations;
  options.ipopt.options.push_back({"max_resto_iter", "5"});
  return options;
}

hop::HopRequest scenarioHop(const Scenario& s, const Eigen::Vector3d& start_W,
                            const Eigen::Vector3d& target_W, double mass) {
  hop::HopRequest req;
  req.robot = s.robot;
  req.mass = mass;
  req.gravity = dynamics::GravityField::of(s.body);
  req.limits.touchdown_speed_max = s.microspines.touchdown_speed_max;
  req.start_W = start_W;
  req.target_W = target_W;
  return req;
}

std::optional<PlannedHop> solveExactHop(const Scenario& s, const SiteSource& sites, int robot,
                                        std::uint32_t from, std::uint32_t to, double mass,
                                        double start_time, std::string& why, HopRefusal* refusal) {
  if (refusal) *refusal = HopRefusal::none;
  const double r = s.robot.radius();
  hop::HopRequest req = scenarioHop(s, sites.robotCentre(from, r), sites.robotCentre(to, r), mass);
  req.terrain = sites.clearance();
  // A hop that Ipopt has not solved in kExactHopIpoptIterations is one it stalls on (about rough
  // rock); the shooting below then answers in milliseconds.
  hop::HopSolution hop = hop::optimizeHop(req, exactHopOptions());
  if (hop.status == hop::HopStatus::kNotConverged || hop.status == hop::HopStatus::kInfeasible) {
    // Ipopt's collocation stalls on a few hops about rough rock (a local infeasibility of the
    // clearance rows): the second optimiser, shooting (coast-only, then with a braking burn),
    // from its own guess.
    hop::HopSolution shot = hop::optimizeHopShooting(req);
    if (shot.status == hop::HopStatus::kOptimal) hop = std::move(shot);
  }
  const Eigen::Vector3d& p = sites.site(to).position;
  if (hop.status != hop::HopStatus::kOptimal) {
    why = "robot " + std::to_string(robot + 1) + "'s hop to (" + formatNumber(p.x(), 4) + ", " +
          formatNumber(p.z(), 4) + ") cannot be made: " + hop.reason;
    if (refusal) *refusal = HopRefusal::unsolved;
    return std::nullopt;
  }
  const double left = s.robot.propellant - (s.robot.mass - mass);
  if (hop.propellant > left) {
    why = "robot " + std::to_string(robot + 1) + " has " + formatNumber(left * 1000.0, 4) +
          " g of propellant left, its next hop needs " + formatNumber(hop.propellant * 1000.0, 4) +
          " g";
    if (refusal) *refusal = HopRefusal::out_of_propellant;
    return std::nullopt;
  }
  PlannedHop ph;
  ph.robot = robot + 1;
  ph.from_site = from;
  ph.to_site = to;
  ph.from_W = req.start_W;
  ph.to_W = req.target_W;
  ph.start_time = start_time;
  ph.duration = hop.flight_time;
  ph.propellant = hop.propellant;
  ph.mass_before = mass;
  ph.solver = hop.solver;
  ph.thrust = hop.thrustProfile();
  // Can the robot fly it? Its replay in the 6-DOF model with the PD loop (microseconds).
  hop::ReplayOptions replay;
  replay.sample_interval = 0.0;
  const hop::HopReplay flown = hop::replayHop(hop, req, replay);
  if (flown.ok) {
    ph.flown_miss = flown.landing_error;
    ph.flown_pointing_error_deg = flown.max_pointing_error_deg;
  }
  return ph;
}

}  // namespace cliffhop::planner
