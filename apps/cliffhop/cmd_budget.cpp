// `cliffhop budget`: how far the formation climbs on the propellant it carries, and how long
// it takes, for the paper's fixed gait; counted as the paper does and with each hop at the
// robot's actual mass; then the gait (hop rise, throttle, robots hopping at once) that climbs
// highest within the stances' constraints (analysis/gait_optimizer.hpp), and why.

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/analysis/budget.hpp"
#include "cliffhop/analysis/gait_optimizer.hpp"
#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/hop/burn_coast.hpp"
#include "commands.hpp"

namespace cliffhop::app {
namespace {

nlohmann::ordered_json toJson(const analysis::ClimbBudget& b) {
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

nlohmann::ordered_json toJson(const analysis::GaitChoice& c) {
  nlohmann::ordered_json j;
  j["feasible"] = c.budget.feasible;
  if (!c.budget.feasible) j["reason"] = c.budget.reason;
  j["climb_m"] = c.budget.climb;
  j["time_s"] = c.budget.time;
  j["hop_rise_m"] = c.gait.hop_rise;
  j["throttle"] = c.gait.throttle;
  j["hop_at_once"] = c.gait.hop_at_once;
  j["dwell_s"] = c.gait.dwell;
  j["hops_per_robot"] = c.budget.hops_per_robot;
  j["hop_time_s"] = c.budget.hop_time;
  j["first_hop_propellant_kg"] = c.budget.first_hop_propellant;
  j["propellant_left_kg"] = c.budget.propellant_left;
  j["final_mass_kg"] = c.budget.final_mass;
  j["rise_bound_m"] = c.bound.rise_max;
  j["rise_bound_limit"] = analysis::toString(c.bound.limit);
  j["rise_bound_reason"] = c.bound.reason;
  j["rise_bound_at_rest_m"] = c.bound.rise_max_at_rest;
  j["rise_bound_at_rest_limit"] = analysis::toString(c.bound.limit_at_rest);
  if (c.budget.feasible) {
    j["contingency_margin"] = c.round.contingency_margin;
    j["equilibrium_margin"] = c.round.equilibrium_margin;
  }
  nlohmann::ordered_json binding = nlohmann::ordered_json::array();
  nlohmann::ordered_json words = nlohmann::ordered_json::array();
  for (analysis::GaitLimit l : c.binding) {
    binding.push_back(analysis::toString(l));
    words.push_back(analysis::describe(l));
  }
  j["binding"] = binding;
  j["binding_text"] = words;
  j["nlopt_evaluations"] = c.evaluations;
  j["nlopt_status"] = c.nlopt_status;
  return j;
}

/// A margin with three decimals: 1.000 is a margin just kept, which "1" would hide.
std::string margin(double m) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.3f", m);
  return buf.data();
}

std::string pct(double fraction) { return formatNumber(100.0 * fraction, 3) + " %"; }

/// "12.3 m (4.5 %) farther than" or, for a loss, "12.3 m (4.5 %) less far than".
std::string farther(double gain, double fraction) {
  return formatNumber(std::abs(gain), 4) + " m (" + pct(std::abs(fraction)) + ")" +
         (gain >= 0.0 ? " farther than" : " less far than");
}

/// The optimiser's choice for each hop_at_once, a row each, the chosen one starred.
void printGaitTable(const analysis::GaitOptimum& opt, const analysis::GaitSearchOptions& so) {
  std::cout << "\nOptimised gait (NLopt over hop rise and throttle for each hop-at-once, each hop "
               "at the robot's mass; every stance checked on the flat wall, "
            << formatNumber(so.wall_spines, 4) << " spines per grip"
            << (so.dynamic_catch ? ", with the dynamic catch" : "")
            << (so.contingency_margin_min > 1.0
                    ? ", contingency margin >= " + formatNumber(so.contingency_margin_min, 3)
                    : std::string())
            << "):\n";
  Table t({"at once", "rise bound [m]", "limited by", "rise [m]", "throttle", "climb [m]",
           "time [s]", "contingency margin"});
  for (const analysis::GaitChoice& c : opt.per_gait) {
    const bool chosen =
        opt.feasible &&
        &c == &opt.per_gait[static_cast<std::size_t>(opt.best.gait.hop_at_once - 1)];
    if (!c.budget.feasible) {
      t.add({std::to_string(c.gait.hop_at_once), formatNumber(c.bound.rise_max, 5),
             analysis::toString(c.bound.limit), "-", "-", "-", "-", "-"});
      continue;
    }
    t.add({std::to_string(c.gait.hop_at_once) + (chosen ? " *" : ""),
           formatNumber(c.bound.rise_max, 5), analysis::toString(c.bound.limit),
           formatNumber(c.gait.hop_rise, 5), formatNumber(c.gait.throttle, 4),
           formatNumber(c.budget.climb, 5), formatNumber(c.budget.time, 5),
           margin(c.round.contingency_margin)});
  }
  t.print(std::cout);
}

/// The best gait, how much farther it climbs than the given one and the paper's count, and
/// what binds it.
void printBestGait(const analysis::GaitOptimum& opt, const analysis::ClimbBudget& paper_count) {
  const analysis::GaitChoice& b = opt.best;
  std::cout << "Best: " << b.gait.hop_at_once << " at a time, hops of "
            << formatNumber(b.gait.hop_rise, 4) << " m at throttle "
            << formatNumber(b.gait.throttle, 4) << ": " << formatNumber(b.budget.climb, 5)
            << " m in " << formatNumber(b.budget.time, 5) << " s, "
            << (opt.baseline.feasible && opt.baseline.climb > 0.0
                    ? farther(opt.gain, opt.gain_fraction) +
                          " the given gait counted the same way (" +
                          formatNumber(opt.baseline.climb, 5) + " m)"
                    : std::string("where the given gait does not climb at all"));
  if (paper_count.feasible && paper_count.climb > 0.0 && paper_count.climb != opt.baseline.climb) {
    std::cout << " and "
              << farther(b.budget.climb - paper_count.climb,
                         b.budget.climb / paper_count.climb - 1.0)
              << " the paper's count (" << formatNumber(paper_count.climb, 5) << " m)";
  }
  std::cout << ".\nBinding at the optimum:\n";
  for (analysis::GaitLimit l : b.binding) {
    std::cout << "  - " << analysis::describe(l);
    if (l == b.bound.limit && l != analysis::GaitLimit::kThrustLimit) {
      std::cout << " (beyond " << formatNumber(b.bound.rise_max, 5) << " m: " << b.bound.reason
                << ")";
    }
    std::cout << "\n";
  }
  if (b.bound.rise_max_at_rest > b.bound.rise_max + 1e-3) {
    std::cout << "  At rest (nobody slipping) the stances would hold up to "
              << formatNumber(b.bound.rise_max_at_rest, 5) << " m ("
              << analysis::toString(b.bound.limit_at_rest) << ").\n";
  }
}

/// Why the best gait climbs farther: the burn-coast cost per metre and the gravity loss.
void printWhy(const planner::Scenario& s, double propellant, const analysis::GaitOptions& given,
              const analysis::GaitChoice& b) {
  const double m0 = s.robot.dryMass() + propellant;
  const double g = s.body.surface_gravity;
  const double thrust = s.robot.thruster.thrust_max;
  const double isp = s.robot.thruster.isp;
  auto per_metre = [&](double rise, double throttle) {
    const auto h = hop::burnCoastForRise(m0, throttle * thrust, isp, g, rise);
    return h ? 1000.0 * h->propellant / rise : std::nan("");
  };
  const double n = b.gait.throttle * thrust / (m0 * g);
  std::cout << "Why: a burn-coast hop of rise d at thrust-to-weight n burns (m/c) sqrt(2 g d) "
               "sqrt(n/(n-1))\n  of propellant (c = Isp g0): per metre it costs less the longer "
               "the hop (1/sqrt(d))\n  and the harder it thrusts. At "
            << formatNumber(m0, 4)
            << " kg and full thrust: " << formatNumber(per_metre(given.hop_rise, 1.0), 4)
            << " g/m at " << formatNumber(given.hop_rise, 4) << " m, "
            << formatNumber(per_metre(b.gait.hop_rise, 1.0), 4) << " g/m at "
            << formatNumber(b.gait.hop_rise, 4) << " m.\n  So the climb grows about as sqrt(d) "
            << "(sqrt(" << formatNumber(b.gait.hop_rise, 4) << "/"
            << formatNumber(given.hop_rise, 4)
            << ") = " << formatNumber(std::sqrt(b.gait.hop_rise / given.hop_rise), 4)
            << "):\n  the longest hop the stances allow wins.\n  Full thrust (n = "
            << formatNumber(n, 3)
            << ") still spends sqrt(n/(n-1)) = " << formatNumber(std::sqrt(n / (n - 1.0)), 3)
            << " times an impulsive kick:\n  a stronger engine would climb farther.\n"
               "  The time is the propellant's, (Isp g0/g) ln(m0/m_end) per group of hoppers\n"
               "  whatever the hop: only hopping more at once shortens it.\n";
}

/// The optimised gait for people: one row per hop_at_once, the choice, and why.
void printOptimum(const planner::Scenario& s, double propellant, const analysis::GaitOptions& given,
                  const analysis::ClimbBudget& paper_count, const analysis::GaitOptimum& opt,
                  const analysis::GaitSearchOptions& so) {
  printGaitTable(opt, so);
  if (opt.baseline_round.valid) {
    std::cout << "The given gait's stances are valid (contingency margin "
              << margin(opt.baseline_round.contingency_margin) << ").\n";
  } else {
    std::cout << "The given gait (hops of " << formatNumber(given.hop_rise, 4) << " m, "
              << given.hop_at_once << " at a time) fails the stance checks ("
              << opt.baseline_round.reason << "), so it is no candidate.\n";
  }
  if (!opt.feasible) {
    std::cout << "No gait climbs: " << opt.reason << "\n";
    return;
  }
  printBestGait(opt, paper_count);
  printWhy(s, propellant, given, opt.best);
  if (opt.best.round.contingency_margin < 1.1) {
    std::cout << "Note: the chosen gait's contingency margin is only "
              << margin(opt.best.round.contingency_margin)
              << "; --contingency-margin asks for more.\n";
  }
}

struct BudgetOptions {
  CommonOptions common;
  RobotOverrides robot;
  std::optional<double> propellant;
  analysis::GaitOptions gait;
  std::string accounting{"first-hop"};
  bool no_optimise{false};
  analysis::GaitSearchOptions search;
};

/// The given gait counted both ways, and the optimised gait unless --no-optimise.
struct Budgets {
  analysis::ClimbBudget first_hop;   ///< every hop at the first hop's cost (the paper's count)
  analysis::ClimbBudget mass_aware;  ///< each hop at the robot's mass
  analysis::GaitOptimum optimum;
};

Budgets computeBudgets(const BudgetOptions& o, const planner::Scenario& s, double propellant) {
  analysis::GaitOptions paper = o.gait;
  paper.accounting = analysis::PropellantAccounting::kFirstHop;
  analysis::GaitOptions aware = o.gait;
  aware.accounting = analysis::PropellantAccounting::kMassAware;
  Budgets out;
  try {
    out.first_hop = analysis::fixedGaitBudget(s, propellant, paper);
    out.mass_aware = analysis::fixedGaitBudget(s, propellant, aware);
    if (!o.no_optimise) out.optimum = analysis::optimiseGait(s, propellant, o.gait, o.search);
  } catch (const InputError& e) {
    const std::string key = e.key() == "hop_rise_m"               ? "--hop-rise"
                            : e.key() == "hop_at_once"            ? "--hop-at-once"
                            : e.key() == "throttle"               ? "--throttle"
                            : e.key() == "dwell_s"                ? "--dwell"
                            : e.key() == "wall_spines"            ? "--wall-spines"
                            : e.key() == "contingency_margin_min" ? "--contingency-margin"
                                                                  : "--propellant-kg";
    throw InputError(e.detail(), key);
  }
  return out;
}

/// The optimiser's part of the JSON: its search options, the optimum and every gait it tried.
void addOptimumJson(nlohmann::ordered_json& j, const BudgetOptions& o, const Budgets& bud) {
  const analysis::GaitOptimum& opt = bud.optimum;
  j["given_gait_valid"] = opt.baseline_round.valid;
  if (!opt.baseline_round.valid) j["given_gait_reason"] = opt.baseline_round.reason;
  j["wall_spines"] = o.search.wall_spines;
  j["dynamic_catch"] = o.search.dynamic_catch;
  j["contingency_margin_min"] = o.search.contingency_margin_min;
  j["optimised_feasible"] = opt.feasible;
  if (opt.feasible) {
    j["optimised"] = toJson(opt.best);
    // Over the given gait counted as the optimum is (mass-aware), and over the
    // paper's count (every hop at the first hop's cost).
    const analysis::ClimbBudget& a = bud.first_hop;
    j["gain_m"] = opt.gain;
    j["gain_percent"] = 100.0 * opt.gain_fraction;
    j["gain_over_first_hop_count_m"] = opt.best.budget.climb - a.climb;
    j["gain_over_first_hop_count_percent"] =
        a.climb > 0.0 ? 100.0 * (opt.best.budget.climb / a.climb - 1.0) : 0.0;
  } else {
    j["optimised"] = nullptr;
    j["optimised_reason"] = opt.reason;
  }
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const auto& c : opt.per_gait) all.push_back(toJson(c));
  j["optimised_per_gait"] = all;
}

void printBudgetJson(const BudgetOptions& o, const planner::Scenario& s, double propellant,
                     const Budgets& bud) {
  const bool mass_aware = o.accounting == "mass-aware";
  nlohmann::ordered_json j = toJson(mass_aware ? bud.mass_aware : bud.first_hop);
  j["accounting"] = o.accounting;
  j["robots"] = s.formation.robots;
  j["body"] = s.body.name;
  j["propellant_per_robot_kg"] = propellant;
  j["hop_rise_m"] = o.gait.hop_rise;
  j["hop_at_once"] = o.gait.hop_at_once;
  j["throttle"] = o.gait.throttle;
  j["first_hop"] = toJson(bud.first_hop);
  j["mass_aware"] = toJson(bud.mass_aware);
  if (!o.no_optimise) addOptimumJson(j, o, bud);
  printJson(j);
}

void printBudgetSummary(const BudgetOptions& o, const planner::Scenario& s, double propellant,
                        const Budgets& bud) {
  const analysis::ClimbBudget& a = bud.first_hop;
  const analysis::ClimbBudget& b = bud.mass_aware;
  std::cout << s.formation.robots << " robots on " << s.body.name << ", "
            << formatNumber(propellant, 4) << " kg of propellant each, hops of "
            << formatNumber(o.gait.hop_rise, 4) << " m, " << o.gait.hop_at_once << " at a time\n";
  if (!a.feasible) {
    std::cout << "  cannot climb: " << a.reason << "\n";
  } else {
    Table t({"accounting", "climb [m]", "time [s]", "hops/robot", "first hop [g]", "last hop [g]"});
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
  if (!o.no_optimise) printOptimum(s, propellant, o.gait, a, bud.optimum, o.search);
}

int runBudget(const BudgetOptions& o) {
  planner::Scenario s = resolveScenario(o.common);
  applyRobotOverrides(o.robot, s);
  const double propellant = o.propellant.value_or(s.robot.propellant);
  checkOption("--propellant-kg", propellant, Bounds::nonNegative(), "kg");
  const Budgets bud = computeBudgets(o, s, propellant);
  if (o.common.json) {
    printBudgetJson(o, s, propellant, bud);
  } else {
    printBudgetSummary(o, s, propellant, bud);
  }
  return bud.first_hop.feasible ? int{kExitOk} : int{kExitInfeasible};
}

}  // namespace

Runner addBudgetCommand(CLI::App& app) {
  auto o = std::make_shared<BudgetOptions>();
  CLI::App* sub = app.add_subcommand(
      "budget",
      "How far the formation climbs on its propellant and how long it takes, for a fixed gait: "
      "every robot in turn (or --hop-at-once at a time) hops --hop-rise straight up. Counted as "
      "the paper does (every hop costs what the first does: 4 robots, 1 kg, Mars: 254 m in "
      "1200 s) and with each hop at the robot's actual mass. Then the gait that climbs highest "
      "on the same propellant (NLopt over hop rise and throttle, for every hop-at-once), every "
      "stance valid on the paper's flat wall (tethers within their stop, anchors holding, and "
      "holding a hopping robot that fails to grip), how much farther it climbs and what binds.");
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
  sub->add_flag("--no-optimise", o->no_optimise, "only the given gait, no optimised one");
  sub->add_option("--wall-spines", o->search.wall_spines,
                  "optimiser: engaged spines per grip on the flat wall (each holding "
                  "microspines.capacity_mean_n), as cliffhop plan")
      ->capture_default_str();
  sub->add_option("--contingency-margin", o->search.contingency_margin_min,
                  "optimiser: smallest capacity/load an anchor must keep with the hopping "
                  "robots hanging (>= 1)")
      ->capture_default_str();
  sub->add_flag("--dynamic-catch", o->search.dynamic_catch,
                "optimiser: the anchors must also hold the snatch of the fall (slow: a minute "
                "or two)");
  return [o]() { return runBudget(*o); };
}

}  // namespace cliffhop::app
