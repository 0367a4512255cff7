// `cliffhop hop`: one least-propellant hop, optimised by Ipopt (or NLopt), cross-checked by
// the other optimiser and proven by replaying it in the 6-DOF model.

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/hop/hop_replay.hpp"
#include "cliffhop/hop/hop_shooting.hpp"
#include "commands.hpp"

namespace cliffhop::app {
namespace {

using hop::HopSolution;
using hop::HopStatus;

void writeTrajectoryCsv(const std::string& path, const hop::HopReplay& replay) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,mass_kg,thrust_x_n,thrust_y_n,thrust_z_n,"
           "qw,qx,qy,qz,wheel_x_rad_s,wheel_y_rad_s,wheel_z_rad_s\n";
    out.precision(10);
    for (const auto& s : replay.samples) {
      const auto& x = s.state;
      out << s.t << ',' << x.p_W.x() << ',' << x.p_W.y() << ',' << x.p_W.z() << ',' << x.v_W.x()
          << ',' << x.v_W.y() << ',' << x.v_W.z() << ',' << x.mass << ',' << s.thrust_W.x() << ','
          << s.thrust_W.y() << ',' << s.thrust_W.z() << ',' << x.q_WB.w() << ',' << x.q_WB.x()
          << ',' << x.q_WB.y() << ',' << x.q_WB.z() << ',' << s.wheel_speed.x() << ','
          << s.wheel_speed.y() << ',' << s.wheel_speed.z() << '\n';
    }
  });
}

double percent(double a, double b) { return b != 0.0 ? 100.0 * (a - b) / b : 0.0; }

struct HopOptions {
  CommonOptions common;
  RobotOverrides robot;
  double rise{0.0};
  double across{0.0};
  std::string solver{"ipopt"};
  std::string trajectory;
  double clearance{0.0};
  std::optional<double> touchdown_speed;
  bool no_cross_check{false};
  bool ground{false};
};

/// The hop asked for: from rest at the start to (across, rise) up the wall, or along the
/// ground with --ground. Throws InputError naming the flag of a bad value.
hop::HopRequest requestFrom(const HopOptions& o, const planner::Scenario& s) {
  checkOption("--rise", o.rise, Bounds::any(), "m");
  checkOption("--across", o.across, Bounds::any(), "m");
  checkOption("--clearance", o.clearance, Bounds::nonNegative(), "m");

  hop::HopRequest req;
  req.robot = s.robot;
  req.gravity = dynamics::GravityField::of(s.body);
  const double r = s.robot.radius();
  if (o.ground) {
    req.start_W = Eigen::Vector3d(0.0, 0.0, r);
    req.target_W = Eigen::Vector3d(o.across, 0.0, r + o.rise);
    req.terrain = SignedDistance{[](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
      if (grad) *grad = Eigen::Vector3d::UnitZ();
      return p.z();
    }};
  } else {
    req.start_W = Eigen::Vector3d(0.0, r, 0.0);
    req.target_W = Eigen::Vector3d(o.across, r, o.rise);
  }
  req.limits.clearance_margin = o.clearance;
  req.limits.touchdown_speed_max = s.microspines.touchdown_speed_max;
  if (o.touchdown_speed) {
    checkOption("--touchdown-speed", *o.touchdown_speed, Bounds::positive(), "m/s");
    req.limits.touchdown_speed_max = *o.touchdown_speed;
  }
  if (std::hypot(o.across, o.rise) < 1e-6) {
    throw InputError("and --across put the target on the start; give a hop of some length",
                     "--rise");
  }
  return req;
}

/// The optimised hop and what it is checked against.
struct HopOutcome {
  HopSolution primary;                      ///< the --solver's
  std::optional<HopSolution> other;         ///< the other optimiser's, for an optimal primary
  std::optional<hop::HopReplay> replay;     ///< the 6-DOF replay of an optimal primary
  std::optional<hop::BurnCoastHop> closed;  ///< the closed form, for a hop straight up
  [[nodiscard]] bool ok() const { return primary.status == HopStatus::kOptimal; }
};

HopOutcome solveHop(const HopOptions& o, const hop::HopRequest& req, const planner::Scenario& s) {
  const bool ipopt_first = o.solver == "ipopt";
  HopOutcome h;
  h.primary = ipopt_first ? hop::optimizeHop(req) : hop::optimizeHopShooting(req);
  if (!o.no_cross_check && h.ok()) {
    h.other = ipopt_first ? hop::optimizeHopShooting(req) : hop::optimizeHop(req);
  }
  if (h.ok()) h.replay = hop::replayHop(h.primary, req);
  if (o.across == 0.0 && o.rise > 0.0 && req.gravity.isUniform()) {
    h.closed = hop::burnCoastForRise(req.takeoffMass(), s.robot.thruster.thrust_max,
                                     s.robot.thruster.isp, s.body.surface_gravity, o.rise);
  }
  return h;
}

void printHopJson(const HopOptions& o, const planner::Scenario& s, const HopOutcome& h) {
  const HopSolution& primary = h.primary;
  nlohmann::ordered_json j;
  j["body"] = s.body.name;
  j["rise_m"] = o.rise;
  j["across_m"] = o.across;
  j["surface"] = o.ground ? "ground" : "wall";
  j["status"] = hop::toString(primary.status);
  if (!h.ok()) j["reason"] = primary.reason;
  j["solver"] = primary.solver;
  j["propellant_kg"] = primary.propellant;
  j["flight_time_s"] = primary.flight_time;
  j["burn_time_s"] = primary.burn_time;
  j["touchdown_speed_m_s"] = primary.touchdown_speed;
  j["impulsive_bound_kg"] = primary.impulsive_bound;
  j["iterations"] = primary.iterations;
  j["wall_time_s"] = primary.solve_time_s;
  if (h.other) {
    j["cross_check"] = {{"solver", h.other->solver},
                        {"status", hop::toString(h.other->status)},
                        {"propellant_kg", h.other->propellant},
                        {"wall_time_s", h.other->solve_time_s},
                        {"difference_percent", percent(h.other->propellant, primary.propellant)}};
  }
  if (h.closed) {
    j["closed_form"] = {{"propellant_kg", h.closed->propellant},
                        {"flight_time_s", h.closed->flight_time},
                        {"burn_time_s", h.closed->burn_time},
                        {"difference_percent", percent(primary.propellant, h.closed->propellant)}};
  }
  if (h.replay) {
    j["validation"] = {{"ok", h.replay->ok},
                       {"landing_error_m", h.replay->landing_error},
                       {"propellant_kg", h.replay->propellant},
                       {"touchdown_speed_m_s", h.replay->touchdown_speed},
                       {"max_pointing_error_deg", h.replay->max_pointing_error_deg}};
  }
  printJson(j);
}

/// One row per solution: the optimisers', the closed form's, the impulsive bound's and the
/// replay's.
void printHopTable(const HopOutcome& h) {
  const HopSolution& primary = h.primary;
  Table t({"", "propellant [g]", "flight [s]", "burn [s]", "solve [ms]", "note"});
  auto row = [&](const std::string& name, double prop, double flight, double burn, double solve,
                 const std::string& note) {
    t.add({name, formatNumber(prop * 1000.0, 5), formatNumber(flight, 4), formatNumber(burn, 4),
           solve >= 0 ? formatNumber(solve * 1000.0, 3) : "-", note});
  };
  row(primary.solver, primary.propellant, primary.flight_time, primary.burn_time,
      primary.solve_time_s, std::to_string(primary.iterations) + " iterations");
  if (h.other) {
    row(h.other->solver, h.other->propellant, h.other->flight_time, h.other->burn_time,
        h.other->solve_time_s,
        "cross-check, " + formatNumber(percent(h.other->propellant, primary.propellant), 2) + " %");
  }
  if (h.closed) {
    row("closed form", h.closed->propellant, h.closed->flight_time, h.closed->burn_time, -1,
        "burn-coast, optimiser " +
            formatNumber(percent(primary.propellant, h.closed->propellant), 2) + " % off");
  }
  row("impulsive bound", primary.impulsive_bound, 0, 0, -1, "lower bound");
  if (h.replay) {
    row("6-DOF replay", h.replay->propellant, primary.flight_time, primary.burn_time, -1,
        "lands " + formatNumber(h.replay->landing_error * 1000.0, 3) +
            " mm off, pointing error <= " + formatNumber(h.replay->max_pointing_error_deg, 3) +
            " deg");
  }
  t.print(std::cout);
}

void printHopSummary(const HopOptions& o, const planner::Scenario& s, const hop::HopRequest& req,
                     const HopOutcome& h) {
  std::cout << "Hop " << (o.ground ? "along the ground" : "up a wall") << " on " << s.body.name
            << ": rise " << formatNumber(o.rise, 4) << " m, across " << formatNumber(o.across, 4)
            << " m, robot " << formatNumber(req.takeoffMass(), 4) << " kg, "
            << formatNumber(s.robot.thruster.thrust_max, 4) << " N, "
            << formatNumber(s.robot.thruster.isp, 4) << " s\n";
  if (!h.ok()) {
    std::cout << "  no hop: " << h.primary.reason << "\n";
  } else {
    printHopTable(h);
  }
  if (!o.trajectory.empty() && h.replay) std::cerr << "wrote " << o.trajectory << "\n";
}

int runHop(const HopOptions& o) {
  planner::Scenario s = resolveScenario(o.common);
  applyRobotOverrides(o.robot, s);
  const hop::HopRequest req = requestFrom(o, s);
  const HopOutcome h = solveHop(o, req, s);
  if (h.replay && !o.trajectory.empty()) writeTrajectoryCsv(o.trajectory, *h.replay);
  if (o.common.json) {
    printHopJson(o, s, h);
  } else {
    printHopSummary(o, s, req, h);
  }
  return h.ok() ? int{kExitOk} : int{kExitInfeasible};
}

}  // namespace

Runner addHopCommand(CLI::App& app) {
  auto o = std::make_shared<HopOptions>();
  CLI::App* sub = app.add_subcommand(
      "hop",
      "Optimise one least-propellant hop up a wall from rest at the origin to (across, rise), "
      "on a flat vertical wall unless a terrain is given. The other optimiser cross-checks the "
      "result and a 6-DOF simulation with the PD attitude loop replays it. Exit code 3 when no "
      "hop can meet the request.");
  addCommonOptions(*sub, o->common);
  addRobotOverrides(*sub, o->robot);
  sub->add_option("--rise", o->rise, "height of the target above the start [m]");
  sub->add_option("--across", o->across, "distance of the target along the wall [m]");
  sub->add_option("--solver", o->solver,
                  "primary optimiser: ipopt (collocation) or nlopt (shooting)")
      ->check(CLI::IsMember({"ipopt", "nlopt"}));
  sub->add_option("--clearance", o->clearance,
                  "extra clearance from the wall in mid-flight, tapered to 0 at the ends [m]");
  sub->add_option("--touchdown-speed", o->touchdown_speed,
                  "fastest arrival allowed [m/s] (default: the spines' touchdown_speed_max)");
  sub->add_flag("--no-cross-check", o->no_cross_check, "skip the second optimiser");
  sub->add_flag("--ground", o->ground,
                "hop along level ground (the plane z = 0, as in the paper's Fig. 3 top) instead "
                "of up a wall: --across is the distance, --rise a change of height");
  sub->add_option("--trajectory", o->trajectory,
                  "write the replayed 6-DOF trajectory as CSV (t, position, velocity, mass, "
                  "thrust, attitude quaternion, wheel speeds)");
  return [o]() { return runHop(*o); };
}

}  // namespace cliffhop::app
