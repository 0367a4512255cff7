#include "cliffhop/planner/exact_hop.hpp"

#include <algorithm>
#include <array>

#include "cliffhop/core/enclosing_ball.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/hop/hop_replay.hpp"
#include "cliffhop/hop/hop_shooting.hpp"

namespace cliffhop::planner {

namespace {

// The centre every kFlownPathInterval s from take-off, and at the end, of a replay that recorded
// every step: cubic Hermite between steps on position and velocity (exact on a coast's
// parabola, where the integrator's steps are longest).
std::vector<Eigen::Vector3d> resample(const std::vector<hop::ReplaySample>& steps) {
  std::vector<Eigen::Vector3d> out;
  if (steps.empty()) return out;
  const double t_end = steps.back().t;
  std::size_t i = 0;
  for (int k = 0;; ++k) {
    const double t = k * kFlownPathInterval;
    if (t > t_end) break;
    while (i + 1 < steps.size() && steps[i + 1].t < t) ++i;
    if (i + 1 >= steps.size()) {
      out.push_back(steps.back().state.p_W);
      continue;
    }
    const hop::ReplaySample& a = steps[i];
    const hop::ReplaySample& b = steps[i + 1];
    const double h = b.t - a.t;
    if (!(h > 0.0)) {
      out.push_back(b.state.p_W);
      continue;
    }
    const double u = std::clamp((t - a.t) / h, 0.0, 1.0);
    const double u2 = u * u, u3 = u2 * u;
    out.push_back((2 * u3 - 3 * u2 + 1) * a.state.p_W + (u3 - 2 * u2 + u) * h * a.state.v_W +
                  (-2 * u3 + 3 * u2) * b.state.p_W + (u3 - u2) * h * b.state.v_W);
  }
  if (out.empty() || t_end > (static_cast<double>(out.size()) - 1.0) * kFlownPathInterval) {
    out.push_back(steps.back().state.p_W);
  }
  return out;
}

}  // namespace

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
                                        double start_time, std::string& why, HopRefusal* refusal,
                                        std::vector<Eigen::Vector3d>* flown_path,
                                        std::span<const hop::TetherReach> reach) {
  if (refusal) *refusal = HopRefusal::none;
  if (flown_path) flown_path->clear();
  const double r = s.robot.radius();
  hop::HopRequest req = scenarioHop(s, sites.robotCentre(from, r), sites.robotCentre(to, r), mass);
  req.terrain = sites.clearance();
  req.reach.assign(reach.begin(), reach.end());
  for (hop::TetherReach& t : req.reach) {
    // Ends already beyond the margin (kReachMargin) stay where they are: the flown path's check
    // decides on them.
    t.length_m = std::max(
        {t.length_m, (req.start_W - t.anchor_W).norm(), (req.target_W - t.anchor_W).norm()});
  }
  // A hop that Ipopt has not solved in kExactHopIpoptIterations is one it stalls on (about rough
  // rock); the shooting below then answers in milliseconds.
  hop::HopSolution hop = hop::optimizeHop(req, exactHopOptions());
  if (hop.status == hop::HopStatus::kNotConverged || hop.status == hop::HopStatus::kInfeasible) {
    // Ipopt's collocation stalls on a few hops about rough rock (a local infeasibility of the
    // clearance rows): the second optimiser, shooting (coast-only, then with a braking burn),
    // from its own guess.
    hop::HopSolution shot = hop::optimizeHopShooting(req);
    if (shot.status == hop::HopStatus::kOptimal) {
      hop = std::move(shot);
    } else if (hop.status == hop::HopStatus::kNotConverged) {
      // Neither has it: Ipopt again, for as long as the slowest hops that converge take.
      hop::HopOptimizerOptions patient = exactHopOptions();
      patient.ipopt.max_iterations = kPatientHopIpoptIterations;
      hop::HopSolution again = hop::optimizeHop(req, patient);
      again.iterations += hop.iterations;
      again.solve_time_s += hop.solve_time_s;
      hop = std::move(again);
    }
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
  if (flown_path) {
    // As the simulation flies it: guided to the site. Every integrator step recorded.
    hop::ReplayOptions guided;
    guided.guided = true;
    guided.sample_interval = 1e-9;
    const hop::HopReplay path = hop::replayHop(hop, req, guided);
    if (path.ok) *flown_path = resample(path.samples);
  }
  return ph;
}

std::vector<hop::TetherReach> tethersHeldSlack(const formation::TetherParams& tethers,
                                               std::span<const Eigen::Vector3d> centres,
                                               std::span<const int> movers, int robot,
                                               double reach) {
  const auto moving = [&](int r) {
    return std::find(movers.begin(), movers.end(), r) != movers.end();
  };
  const int node = robot + 1;
  bool hub = false;
  std::vector<hop::TetherReach> out;
  std::vector<Eigen::Vector3d> hub_tied;
  for (const std::array<int, 2>& e :
       formation::resolveTetherEdges(tethers, static_cast<int>(centres.size()))) {
    const int lo = std::min(e[0], e[1]), hi = std::max(e[0], e[1]);
    if (lo == 0) {
      if (hi == node) hub = true;
      if (!moving(hi - 1)) hub_tied.push_back(centres[static_cast<std::size_t>(hi - 1)]);
      continue;
    }
    const int other = lo == node ? hi : (hi == node ? lo : 0);
    if (other == 0 || moving(other - 1)) continue;
    out.push_back({centres[static_cast<std::size_t>(other - 1)], reach});
  }
  if (hub && !hub_tied.empty()) out.push_back({enclosingBall(hub_tied).centre, reach});
  return out;
}

std::optional<TautFlight> tautAlongFlights(const formation::TetherParams& tethers,
                                           std::vector<Eigen::Vector3d> centres,
                                           std::span<const int> movers,
                                           std::span<const std::vector<Eigen::Vector3d>> paths,
                                           double interval, double reach) {
  const std::vector<std::array<int, 2>> edges =
      formation::resolveTetherEdges(tethers, static_cast<int>(centres.size()));
  // Each mover's tethers: the ones it ends, and all of the hub's when it is tied to the hub.
  std::vector<std::vector<std::array<int, 2>>> own(movers.size());
  for (std::size_t j = 0; j < movers.size(); ++j) {
    const int node = movers[j] + 1;
    bool hub = false;
    for (const std::array<int, 2>& e : edges) {
      if (e[0] != node && e[1] != node) continue;
      if (e[0] == 0 || e[1] == 0) {
        hub = true;
      } else {
        own[j].push_back(e);
      }
    }
    if (hub) {
      for (const std::array<int, 2>& e : edges) {
        if (e[0] == 0 || e[1] == 0) own[j].push_back(e);
      }
    }
  }
  std::size_t samples = 0;
  for (const std::vector<Eigen::Vector3d>& path : paths) samples = std::max(samples, path.size());
  std::optional<TautFlight> worst;
  for (std::size_t i = 0; i < samples; ++i) {
    for (std::size_t j = 0; j < movers.size() && j < paths.size(); ++j) {
      if (paths[j].empty()) continue;
      centres[static_cast<std::size_t>(movers[j])] = paths[j][std::min(i, paths[j].size() - 1)];
    }
    for (std::size_t j = 0; j < movers.size(); ++j) {
      if (own[j].empty()) continue;
      const double span = formation::slackSpan(centres, own[j]);
      if (span > reach && (!worst || span > worst->span)) {
        worst = TautFlight{movers[j], span, static_cast<double>(i) * interval};
      }
    }
  }
  return worst;
}

}  // namespace cliffhop::planner
