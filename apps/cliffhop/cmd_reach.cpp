// `cliffhop reach`: how high one hop on a given propellant climbs, on one body or on every
// known one (the paper's Fig. 4).

#include <cmath>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/hop/vertical_reach.hpp"
#include "commands.hpp"

namespace cliffhop::app {
namespace {

nlohmann::ordered_json toJson(const dynamics::Body& b, const hop::VerticalReach& r) {
  nlohmann::ordered_json j;
  j["body"] = b.name;
  j["gravity_model"] = choiceName(dynamics::kGravityModelNames, b.gravity_model);
  j["surface_gravity_m_s2"] = b.surface_gravity;
  j["lifts"] = r.lifts;
  j["escapes"] = r.escapes;
  // Infinite (escaping) values are null in JSON.
  j["rise_m"] = std::isfinite(r.rise) ? nlohmann::ordered_json(r.rise) : nlohmann::ordered_json();
  j["flight_time_s"] = std::isfinite(r.flight_time) ? nlohmann::ordered_json(r.flight_time)
                                                    : nlohmann::ordered_json();
  j["burn_time_s"] = r.burn_time;
  j["burnout_speed_m_s"] = r.burnout_speed;
  j["escape_speed_m_s"] = std::isfinite(r.escape_speed) ? nlohmann::ordered_json(r.escape_speed)
                                                        : nlohmann::ordered_json();
  return j;
}

}  // namespace

Runner addReachCommand(CLI::App& app) {
  struct Options {
    CommonOptions common;
    RobotOverrides robot;
    double propellant{0.005};
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "reach",
      "How high one vertical full-thrust hop climbs on a given propellant, then coasting to the "
      "apex: for --body, or for every known body (the paper's Fig. 4). Inverse-square bodies "
      "(Phobos, Ceres) are integrated; a hop faster than escape speed is flagged.");
  addCommonOptions(*sub, o->common);
  addRobotOverrides(*sub, o->robot);
  sub->add_option("--propellant-kg", o->propellant,
                  "propellant burnt in the hop [kg] (paper: 0.005)");

  return [o]() {
    planner::Scenario s = resolveScenario(o->common);
    applyRobotOverrides(o->robot, s);
    checkOption("--propellant-kg", o->propellant, Bounds::positive(), "kg");
    if (o->propellant > s.robot.propellant) {
      throw InputError("exceeds the propellant aboard (" + formatNumber(s.robot.propellant) +
                           " kg), got " + formatNumber(o->propellant),
                       "--propellant-kg");
    }
    std::vector<dynamics::Body> bodies;
    if (!o->robot.body.empty()) {
      bodies.push_back(s.body);
    } else {
      bodies.assign(dynamics::knownBodies().begin(), dynamics::knownBodies().end());
    }
    std::vector<hop::VerticalReach> results;
    results.reserve(bodies.size());
    for (const auto& b : bodies) {
      results.push_back(hop::verticalReach(s.robot, dynamics::GravityField::of(b), o->propellant));
    }
    if (o->common.json) {
      nlohmann::ordered_json j;
      j["propellant_kg"] = o->propellant;
      j["thrust_max_n"] = s.robot.thruster.thrust_max;
      j["isp_s"] = s.robot.thruster.isp;
      j["mass_kg"] = s.robot.mass;
      if (bodies.size() == 1) {
        const nlohmann::ordered_json one = toJson(bodies[0], results[0]);
        for (const auto& [k, v] : one.items()) j[k] = v;
      } else {
        auto arr = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < bodies.size(); ++i)
          arr.push_back(toJson(bodies[i], results[i]));
        j["bodies"] = arr;
      }
      printJson(j);
      return int{kExitOk};
    }
    std::cout << "One vertical hop on " << formatNumber(o->propellant * 1000.0, 4)
              << " g of propellant (" << formatNumber(s.robot.mass, 4) << " kg robot, "
              << formatNumber(s.robot.thruster.thrust_max, 4) << " N, "
              << formatNumber(s.robot.thruster.isp, 4) << " s)\n\n";
    Table t({"body", "g [m/s^2]", "gravity", "rise [m]", "flight [s]", "burn-out [m/s]",
             "escape [m/s]"});
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const auto& r = results[i];
      const auto& b = bodies[i];
      t.add({b.name, formatNumber(b.surface_gravity, 4),
             choiceName(dynamics::kGravityModelNames, b.gravity_model),
             !r.lifts ? "cannot lift" : (r.escapes ? "ESCAPES" : formatNumber(r.rise, 5)),
             r.escapes || !r.lifts ? "-" : formatNumber(r.flight_time, 4),
             r.lifts ? formatNumber(r.burnout_speed, 4) : "-",
             r.lifts && std::isfinite(r.escape_speed) ? formatNumber(r.escape_speed, 4) : "-"});
    }
    t.print(std::cout);
    return int{kExitOk};
  };
}

}  // namespace cliffhop::app
