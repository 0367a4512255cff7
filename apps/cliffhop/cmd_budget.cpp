// `cliffhop budget`: how far the formation climbs on the propellant it carries, and how long
// it takes, for the paper's fixed gait; counted as the paper does and with each hop at the
// robot's actual mass.

#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/budget.hpp"
#include "commands.hpp"

namespace cliffhop::app {
namespace {

nlohmann::ordered_json toJson(const planner::ClimbBudget& b) {
  nlohmann::ordered_json j;
  j["feasible"] = b.feasible;
  if (!b.feasible) j["reason"] = b.reason;
  j["climb_m"] = b.climb;
  j["time_s"] = b.time;
  j["hops_per_robot"] = b.hops_per_robot;
  j["hop_time_s"] = b.hop_time;
  j["first_hop_propellant_kg"] = b.first_hop_propellant;
  j["last_hop_propellant_kg"] = b.last_hop_propellant;
  j["propellant_left_kg"] = b.propellant_left;
  j["final_mass_kg"] = b.final_mass;
  return j;
}

}  // namespace

Runner addBudgetCommand(CLI::App& app) {
  struct Options {
    CommonOptions common;
    RobotOverrides robot;
    std::optional<double> propellant;
    planner::GaitOptions gait;
    std::string accounting{"first-hop"};
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "budget",
      "How far the formation climbs on its propellant and how long it takes, for a fixed gait: "
      "every robot in turn (or --hop-at-once at a time) hops --hop-rise straight up. Counted as "
      "the paper does (every hop costs what the first does: 4 robots, 1 kg, Mars: 254 m in "
      "1200 s) and with each hop at the robot's actual mass.");
  addCommonOptions(*sub, o->common);
  addRobotOverrides(*sub, o->robot);
  sub->add_option("--propellant-kg", o->propellant,
                  "propellant per robot [kg] (default: the scenario's robot.propellant_kg)");
  sub->add_option("--hop-rise", o->gait.hop_rise, "rise of every hop [m]")->capture_default_str();
  sub->add_option("--hop-at-once", o->gait.hop_at_once, "robots hopping at the same time")
      ->capture_default_str();
  sub->add_option("--throttle", o->gait.throttle, "thrust as a fraction of the largest, (0, 1]")
      ->capture_default_str();
  sub->add_option("--dwell", o->gait.dwell, "time to grip and settle after each hop [s]")
      ->capture_default_str();
  sub->add_option("--accounting", o->accounting,
                  "headline figures: first-hop (the paper's) or mass-aware")
      ->capture_default_str()
      ->check(CLI::IsMember({"first-hop", "mass-aware"}));

  return [o]() {
    planner::Scenario s = resolveScenario(o->common);
    applyRobotOverrides(o->robot, s);
    const double propellant = o->propellant.value_or(s.robot.propellant);
    checkOption("--propellant-kg", propellant, Bounds::nonNegative(), "kg");
    planner::GaitOptions paper = o->gait;
    paper.accounting = planner::PropellantAccounting::kFirstHop;
    planner::GaitOptions aware = o->gait;
    aware.accounting = planner::PropellantAccounting::kMassAware;
    planner::ClimbBudget a, b;
    try {
      a = planner::fixedGaitBudget(s, propellant, paper);
      b = planner::fixedGaitBudget(s, propellant, aware);
    } catch (const InputError& e) {
      const std::string key = e.key() == "hop_rise_m"    ? "--hop-rise"
                              : e.key() == "hop_at_once" ? "--hop-at-once"
                              : e.key() == "throttle"    ? "--throttle"
                              : e.key() == "dwell_s"     ? "--dwell"
                                                         : "--propellant-kg";
      throw InputError(e.detail(), key);
    }
    const bool mass_aware = o->accounting == "mass-aware";
    const planner::ClimbBudget& head = mass_aware ? b : a;
    if (o->common.json) {
      nlohmann::ordered_json j = toJson(head);
      j["accounting"] = o->accounting;
      j["robots"] = s.formation.robots;
      j["body"] = s.body.name;
      j["propellant_per_robot_kg"] = propellant;
      j["hop_rise_m"] = o->gait.hop_rise;
      j["hop_at_once"] = o->gait.hop_at_once;
      j["throttle"] = o->gait.throttle;
      j["first_hop"] = toJson(a);
      j["mass_aware"] = toJson(b);
      printJson(j);
    } else {
      std::cout << s.formation.robots << " robots on " << s.body.name << ", "
                << formatNumber(propellant, 4) << " kg of propellant each, hops of "
                << formatNumber(o->gait.hop_rise, 4) << " m, " << o->gait.hop_at_once
                << " at a time\n";
      if (!a.feasible) {
        std::cout << "  cannot climb: " << a.reason << "\n";
      } else {
        Table t(
            {"accounting", "climb [m]", "time [s]", "hops/robot", "first hop [g]", "last hop [g]"});
        for (const auto* r : {&a, &b}) {
          t.add({r == &a ? "first hop (paper)" : "mass-aware", formatNumber(r->climb, 5),
                 formatNumber(r->time, 5), std::to_string(r->hops_per_robot),
                 formatNumber(r->first_hop_propellant * 1000.0, 4),
                 formatNumber(r->last_hop_propellant * 1000.0, 4)});
        }
        t.print(std::cout);
        const double m0 = s.robot.dryMass() + propellant;
        std::cout << "The paper counts " << formatNumber(a.first_hop_propellant * 1000.0, 3)
                  << " g for every hop; the robot burns "
                  << formatNumber(100.0 * (m0 - b.final_mass) / m0, 3)
                  << " % of its mass, so later hops cost less and it climbs "
                  << formatNumber(100.0 * (b.climb / a.climb - 1.0), 3) << " % farther.\n";
      }
    }
    return a.feasible ? int{kExitOk} : int{kExitInfeasible};
  };
}

}  // namespace cliffhop::app
