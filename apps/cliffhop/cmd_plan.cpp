// `cliffhop plan`: plan a climb of the formation up a cliff, every hop optimised, every stance
// checked, and write the plan for `cliffhop simulate`.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/cliffhop.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/format.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace cliffhop::app {

namespace {

// The names a choice flag takes: the request's own.
template <class E, std::size_t K>
std::vector<std::string> namesOf(const Choice<E> (&choices)[K]) {
  std::vector<std::string> out;
  for (const auto& c : choices) out.emplace_back(c.name);
  return out;
}

// The flags' defaults, shown by --help, are the request's own.
const planner::PlanRequest kRequest{};

struct PlanOptions {
  CommonOptions common;
  double goal_height{kRequest.goal_height_m};
  std::vector<double> goal_place;
  double goal_radius{kRequest.goal_radius_m};
  std::string planner{kRequest.plannerName()};
  std::string objective{kRequest.objectiveName()};
  int hop_at_once{kRequest.hop_at_once};
  double hop_rise{kRequest.hop_rise_m};
  double wall_spines{*Terrain().wallSpines()};
  double wall_height{0.0};
  bool dynamic_catch{kRequest.dynamic_catch};
  std::string out;
  std::string terrain;
  double site_radius{kRequest.site_radius_m};
  double start_search_radius{kRequest.start_search_radius_m};
  int seed{kRequest.seed};
  std::vector<double> weights;
  double time_limit{kRequest.time_limit_s};
  double horizon{kRequest.horizon_m};
  double heuristic_weight{kRequest.heuristic_weight};
};

// The request: the scenario's `plan:` section, each field a flag gave overridden by it.
planner::PlanRequest requestFrom(const PlanOptions& o, const CLI::App& sub,
                                 planner::PlanRequest req) {
  const auto given = [&](const char* flag) { return sub.count(flag) > 0; };
  if (given("--goal-height") && given("--goal")) {
    throw InputError("give a height (--goal-height) or a place (--goal X,Z), not both", "--goal");
  }
  if (given("--goal-height")) {
    req.goal = planner::GoalKind::height;
    req.goal_height_m = o.goal_height;
  }
  if (given("--goal")) {
    req.goal = planner::GoalKind::place;
    req.goal_x_m = o.goal_place[0];
    req.goal_z_m = o.goal_place[1];
  }
  if (given("--goal-radius")) req.goal_radius_m = o.goal_radius;
  if (given("--planner")) {
    for (const auto& c : planner::kPlannerKindNames) {
      if (c.name == o.planner) req.planner = c.value;
    }
  }
  if (given("--objective")) {
    for (const auto& c : planner::kPlanObjectiveNames) {
      if (c.name == o.objective) req.objective = c.value;
    }
  }
  if (given("--weights")) {
    if (req.objective != planner::PlanObjective::weighted) {
      throw InputError(
          "--weights needs --objective weighted, got --objective " + req.objectiveName(),
          "--weights");
    }
    req.weight_propellant_per_kg = o.weights[0];
    req.weight_time_per_s = o.weights[1];
    req.weight_risk = o.weights[2];
  } else if (given("--objective") && req.objective == planner::PlanObjective::weighted) {
    throw InputError("--objective weighted needs --weights P,T,R (three numbers)", "--weights");
  }
  if (given("--hop-at-once")) req.hop_at_once = o.hop_at_once;
  if (given("--hop-rise")) req.hop_rise_m = o.hop_rise;
  if (given("--site-radius")) req.site_radius_m = o.site_radius;
  if (given("--start-search-radius")) req.start_search_radius_m = o.start_search_radius;
  if (given("--seed")) req.seed = o.seed;
  if (given("--time-limit")) req.time_limit_s = o.time_limit;
  if (given("--horizon")) req.horizon_m = o.horizon;
  if (given("--heuristic-weight")) req.heuristic_weight = o.heuristic_weight;
  if (given("--dynamic-catch")) req.dynamic_catch = o.dynamic_catch;
  return req;
}

// A field of the request or the terrain named by the flag that gave its value.
InputError asFlag(const InputError& e, const CLI::App& sub) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"plan.goal_height_m", "--goal-height"},
      {"plan.goal", "--goal"},
      {"plan.goal_x_m", "--goal"},
      {"plan.goal_z_m", "--goal"},
      {"plan.goal_radius_m", "--goal-radius"},
      {"plan.hop_at_once", "--hop-at-once"},
      {"plan.hop_rise_m", "--hop-rise"},
      {"plan.site_radius_m", "--site-radius"},
      {"plan.start_search_radius_m", "--start-search-radius"},
      {"plan.seed", "--seed"},
      {"plan.time_limit_s", "--time-limit"},
      {"plan.horizon_m", "--horizon"},
      {"plan.heuristic_weight", "--heuristic-weight"},
      {"plan.weight_propellant_per_kg", "--weights"},
      {"plan.weight_time_per_s", "--weights"},
      {"plan.weight_risk", "--weights"},
      {"terrain.spines_per_grip", "--wall-spines"},
      {"terrain.top_m", "--wall-height"},
  };
  for (const auto& [field, flag] : kFlags) {
    if (e.key() == field && e.file().empty() && sub.count(flag) > 0) {
      return InputError(e.detail(), flag);
    }
  }
  return e;
}

// How the hops of a terrain plan fly alone in the 6-DOF model: the wheels' verdict.
struct Flown {
  static constexpr double kTolerance = 0.05;  // [m]
  std::size_t hops{0};                        // hops flown alone
  std::size_t off{0};                         // of them landing more than kTolerance off
  std::size_t off_shooting{0};                // of those, made by the shooting
  double worst{0.0};                          // [m]
};

Flown flownOf(const planner::Plan& plan) {
  Flown f;
  for (const planner::PlannedHop& h : plan.hops) {
    if (!h.flown_miss) continue;
    ++f.hops;
    f.worst = std::max(f.worst, *h.flown_miss);
    if (*h.flown_miss > Flown::kTolerance) {
      ++f.off;
      if (h.solver != "ipopt") ++f.off_shooting;
    }
  }
  return f;
}

void printJsonSummary(const planner::PlanResult& r, const nlohmann::ordered_json& pj,
                      double seconds, const std::string& out) {
  const Flown flown = flownOf(r.plan);
  nlohmann::ordered_json j;
  j["succeeded"] = r.solved();
  j["status"] = choiceName(planner::kPlanStatusNames, r.status);
  if (!r.solved()) j["reason"] = r.reason;
  if (r.no_route) {
    const planner::NoRoute& nr = *r.no_route;
    nlohmann::ordered_json band = nullptr;
    if (nr.blocked_z_m) {
      band = nlohmann::ordered_json::array();
      band.push_back((*nr.blocked_z_m)[0]);
      band.push_back((*nr.blocked_z_m)[1]);
    }
    j["no_route"] = {{"highest_m", nr.highest_m},
                     {"cause", planner::toString(nr.cause)},
                     {"reason", nr.reason},
                     {"blocked_z_m", band}};
  } else {
    j["no_route"] = nullptr;
  }
  j["planner"] = r.plan.planner;
  j["wall_time_s"] = seconds;
  j["repairs"] = r.repairs;
  // Where the time went, for a plan made by searches (null for the fixed gait).
  j["search_s"] = r.search_s ? nlohmann::ordered_json(*r.search_s) : nullptr;
  j["exact_hops_s"] = r.exact_s ? nlohmann::ordered_json(*r.exact_s) : nullptr;
  j["exact_solves"] = r.search_s ? nlohmann::ordered_json(r.exact_solves) : nullptr;
  if (flown.hops > 0) {
    j["flown"] = {{"hops", flown.hops},
                  {"missing_over_m", Flown::kTolerance},
                  {"missing", flown.off},
                  {"missing_by_shooting", flown.off_shooting},
                  {"worst_miss_m", flown.worst}};
  }
  j["totals"] = pj["totals"];
  if (!out.empty() && r.solved()) j["plan_file"] = out;
  printJson(j);
}

void printSummary(const planner::PlanResult& r, const std::string& cliff, double seconds) {
  const planner::Plan& plan = r.plan;
  const planner::Scenario& s = plan.scenario;
  const std::string to = s.plan.goal == planner::GoalKind::place
                             ? s.plan.climbGoal().text()
                             : formatNumber(plan.goal_height, 4) + " m";
  std::cout << "Plan (" << plan.planner << ") of " << s.formation.robots << " robots on "
            << s.body.name << " to " << to << " on " << cliff << "\n";
  if (!r.solved()) {
    std::cout << "  not solved (" << choiceName(planner::kPlanStatusNames, r.status)
              << "): " << r.reason << "\n";
  }
  if (r.no_route) {
    const planner::NoRoute& nr = *r.no_route;
    std::cout << "  no route: the formation grips at most " << formatNumber(nr.highest_m, 4)
              << " m above its start";
    if (nr.blocked_z_m) {
      std::cout << ", blocked from z = " << formatNumber((*nr.blocked_z_m)[0], 4) << " to "
                << formatNumber((*nr.blocked_z_m)[1], 4) << " m";
    }
    std::cout << ": " << nr.reason << "\n";
  }
  const auto& t = plan.totals;
  std::cout << "  hops " << plan.hops.size() << ", climbed " << formatNumber(t.height_climbed, 5)
            << " m in " << formatNumber(t.time, 5) << " s";
  // A plan without hops has no contingency to state.
  if (!plan.hops.empty()) {
    std::cout << ", worst contingency margin " << formatNumber(t.worst_contingency_margin, 3);
  }
  std::cout << " (planned in " << formatNumber(seconds, 3) << " s";
  if (r.repairs > 0) {
    std::cout
        << "; " << r.repairs
        << " hops replanned round: no exact solve made them, or flown they took a tether taut";
  }
  std::cout << ")\n";
  const Flown flown = flownOf(plan);
  if (flown.hops > 0) {
    std::cout << "  flown alone in the 6-DOF model (open-loop, the PD loop steering): "
              << flown.hops - flown.off << " of " << flown.hops << " hops land within "
              << formatNumber(Flown::kTolerance * 100.0, 3) << " cm, worst "
              << formatNumber(flown.worst, 3) << " m";
    if (flown.off > 0) {
      std::cout << "; " << flown.off << " (" << flown.off_shooting
                << " by the shooting) turn the thrust faster than the wheels follow";
    }
    std::cout << "\n";
  }
  Table tab({"robot", "propellant used [g]", "left [g]"});
  for (std::size_t k = 0; k < t.propellant_used.size(); ++k) {
    tab.add({std::to_string(k + 1), formatNumber(t.propellant_used[k] * 1000.0, 5),
             formatNumber(t.propellant_left[k] * 1000.0, 5)});
  }
  tab.print(std::cout);
  std::cout.flush();
}

// The options of `cliffhop plan`, each the flag of a field of the request or the terrain.
void addPlanOptions(CLI::App& sub, PlanOptions& o) {
  addCommonOptions(sub, o.common);
  sub.add_option("--goal-height", o.goal_height,
                 "height every robot must reach above the start [m]")
      ->capture_default_str();
  sub.add_option("--goal", o.goal_place,
                 "a place to reach instead of a height: X,Z along the wall, frame W [m] (a "
                 "science target); every robot must grip within --goal-radius of it, reached by "
                 "climbing, traversing or descending (the stance search)")
      ->expected(2)
      ->delimiter(',');
  sub.add_option("--goal-radius", o.goal_radius,
                 "how near the --goal place every robot must grip [m]; the formation must fit")
      ->capture_default_str();
  sub.add_option("--planner", o.planner,
                 "auto (the best planner, on the flat wall and a --terrain alike: "
                 "stance-search), fixed-gait (the paper's gait, the baseline: each robot in turn "
                 "hops --hop-rise straight up), "
                 "stance-search (ours: weighted A* over grip-site stances in segments of "
                 "--horizon, an ompl::base::Planner, minimising --objective), or one of OMPL's "
                 "control planners on the same problem, a hop being a control: rrt, kpiece, "
                 "sst, est, pdst (they sample hops; expect them to reach a few metres)")
      ->check(CLI::IsMember(namesOf(planner::kPlannerKindNames)))
      ->capture_default_str();
  sub.add_option("--terrain", o.terrain,
                 "cliff to climb (.bt or .ot from cliffhop terrain generate/import, its .sites "
                 "beside it); default: the paper's flat wall");
  sub.add_option("--site-radius", o.site_radius,
                 "how far from its ideal point (and from its start) a robot may grip [m]")
      ->capture_default_str();
  sub.add_option("--start-search-radius", o.start_search_radius,
                 "how far the planner may move the formation from its scenario positions to "
                 "find a valid start stance [m]; 0: anywhere along the foot of the cliff (the "
                 "fixed gait starts where the formation is put)")
      ->capture_default_str();
  sub.add_option("--seed", o.seed,
                 "seed of OMPL's sampling planners (rrt, kpiece, sst, est, pdst): the same seed, "
                 "the same plan; the stance search and the fixed gait draw no random numbers")
      ->capture_default_str();
  sub.add_option("--objective", o.objective,
                 "what the search minimises (an OMPL optimization objective): propellant [kg], "
                 "time [s], risk (sum over hops of -log P(grip holds)), or weighted (--weights)")
      ->check(CLI::IsMember(namesOf(planner::kPlanObjectiveNames)))
      ->capture_default_str();
  sub.add_option("--weights", o.weights,
                 "weights of propellant [1/kg], time [1/s] and risk [-] for --objective "
                 "weighted, e.g. --weights 1,0.001,0.01")
      ->delimiter(',')
      ->expected(3);
  sub.add_option(
      "--time-limit", o.time_limit,
      "stop the search after this long [s]; for stance-search, which solves each segment's "
      "hops as it goes, the hops' solves count (default: none for stance-search, 10 s "
      "for OMPL's planners)");
  sub.add_option("--horizon", o.horizon,
                 "stance-search: progress each committed segment makes [m]; 0 searches the "
                 "whole climb at once")
      ->capture_default_str();
  sub.add_option("--heuristic-weight", o.heuristic_weight,
                 "stance-search: w of weighted A* (a segment costs at most w times the best; "
                 "1 is optimal within its moves)")
      ->capture_default_str();
  sub.add_option("--hop-at-once", o.hop_at_once, "robots hopping at the same time")
      ->capture_default_str();
  sub.add_option("--hop-rise", o.hop_rise, "rise of a fixed-gait hop [m]")->capture_default_str();
  sub.add_option("--wall-spines", o.wall_spines,
                 "engaged spines per grip on the flat wall (each holding capacity_mean_n)")
      ->capture_default_str();
  sub.add_option("--wall-height", o.wall_height,
                 "height of the flat wall's grip sites above the start [m] (default: goal + 5)");
  sub.add_flag("--dynamic-catch", o.dynamic_catch,
               "also require every stance to survive the snatch of a fall (slower)");
  sub.add_option("--out", o.out, "write the plan (JSON) here, for cliffhop simulate");
}

}  // namespace

Runner addPlanCommand(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Plan the formation's climb to --goal-height, or to a place --goal X,Z: every stance in "
      "equilibrium with what its sites hold and safe if the hopping robot fails to grip, every "
      "hop optimised for least propellant. Without a terrain the cliff is the paper's idealised "
      "flat wall, every grip "
      "holding --wall-spines engaged spines. Exit code 3, saying where and why, when no route "
      "exists.");
  addPlanOptions(*sub, *o);

  return [o, sub]() {
    const planner::Scenario s = resolveScenario(o->common);
    const planner::PlanRequest req = requestFrom(*o, *sub, s.plan);

    StatusLine status("plan");
    planner::PlanResult r;
    try {
      req.validate(s.formation.robots);
      const Terrain terrain = o->terrain.empty() ? Terrain::flatWall(o->wall_spines, o->wall_height)
                                                 : Terrain::load(o->terrain, s.microspines);
      ClimbPlanner climb(s, terrain);
      if (status.tty() && req.planner != planner::PlannerKind::fixed_gait) {
        std::cerr << "plan: tabulating hops (NLopt) ...";
      }
      r = climb.plan(req, status.callback());
    } catch (const InputError& e) {
      throw asFlag(e, *sub);
    }
    status.finish();
    const double seconds = status.seconds();

    const nlohmann::ordered_json pj = planner::toJson(r.plan);
    if (!o->out.empty() && r.solved()) writeTextFileAtomically(o->out, pj.dump(1) + "\n");
    if (o->common.json) {
      printJsonSummary(r, pj, seconds, o->out);
    } else {
      const double shear = o->wall_spines * s.microspines.capacity_mean;
      printSummary(r,
                   o->terrain.empty() ? "a flat wall, " + formatNumber(o->wall_spines, 3) +
                                            " spines per grip (" + formatNumber(shear, 4) + " N)"
                                      : o->terrain,
                   seconds);
      if (!o->out.empty() && r.solved()) std::cerr << "wrote " << o->out << "\n";
    }
    return r.solved() ? int{kExitOk} : int{kExitInfeasible};
  };
}

}  // namespace cliffhop::app
