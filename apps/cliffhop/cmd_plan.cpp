// `cliffhop plan`: plan a climb of the formation up a cliff, every hop optimised, every stance
// checked, and write the plan for `cliffhop simulate`.

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/plan.hpp"
#include "cliffhop/planner/stance_search.hpp"
#include "cliffhop/planner/terrain_sites.hpp"
#include "cliffhop/terrain/terrain.hpp"
#include "commands.hpp"

namespace cliffhop::app {

Runner addPlanCommand(CLI::App& app) {
  struct Options {
    CommonOptions common;
    double goal_height{10.0};
    std::string planner{"fixed-gait"};
    std::string objective{"propellant"};
    int hop_at_once{1};
    double hop_rise{1.27};
    double wall_spines{30.0};
    double wall_height{0.0};
    bool dynamic_catch{false};
    std::string out;
    std::string terrain;
    double site_radius{0.35};
    std::vector<double> weights;
    double time_limit{0.0};
    double horizon{4.0};
    double heuristic_weight{3.0};
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Plan the formation's climb to --goal-height: every stance in equilibrium with what its "
      "sites hold and safe if the hopping robot fails to grip, every hop optimised for least "
      "propellant. Without a terrain the cliff is the paper's idealised flat wall, every grip "
      "holding --wall-spines engaged spines. Exit code 3, saying where and why, when no route "
      "exists.");
  addCommonOptions(*sub, o->common);
  sub->add_option("--goal-height", o->goal_height,
                  "height every robot must reach above the start [m]")
      ->capture_default_str();
  sub->add_option("--planner", o->planner,
                  "fixed-gait (the paper's gait: each robot in turn hops --hop-rise straight up), "
                  "stance-search (ours: weighted A* over grip-site stances in segments of "
                  "--horizon, an ompl::base::Planner, minimising --objective), or one of OMPL's "
                  "control planners on the same problem, a hop being a control: rrt, kpiece, "
                  "sst, est, pdst (they sample hops; expect them to reach a few metres)")
      ->check(CLI::IsMember({"fixed-gait", "stance-search", "rrt", "kpiece", "sst", "est", "pdst"}))
      ->capture_default_str();
  sub->add_option("--terrain", o->terrain,
                  "cliff to climb (.bt or .ot from cliffhop terrain generate/import, its .sites "
                  "beside it); default: the paper's flat wall");
  sub->add_option("--site-radius", o->site_radius,
                  "how far from its ideal point (and from its start) a robot may grip [m]")
      ->capture_default_str();
  sub->add_option("--objective", o->objective,
                  "what the search minimises (an OMPL optimization objective): propellant [kg], "
                  "time [s], risk (sum over hops of -log P(grip holds)), or weighted (--weights)")
      ->check(CLI::IsMember({"propellant", "time", "risk", "weighted"}))
      ->capture_default_str();
  sub->add_option("--weights", o->weights,
                  "weights of propellant [1/kg], time [1/s] and risk [-] for --objective "
                  "weighted, e.g. --weights 1,0.001,0.01")
      ->delimiter(',')
      ->expected(3);
  sub->add_option("--time-limit", o->time_limit,
                  "stop the search after this long [s] (default: none for stance-search, 10 s "
                  "for OMPL's planners)");
  sub->add_option("--horizon", o->horizon,
                  "stance-search: progress each committed segment makes [m]; 0 searches the "
                  "whole climb at once")
      ->capture_default_str();
  sub->add_option("--heuristic-weight", o->heuristic_weight,
                  "stance-search: w of weighted A* (a segment costs at most w times the best; "
                  "1 is optimal within its moves)")
      ->capture_default_str();
  sub->add_option("--hop-at-once", o->hop_at_once, "robots hopping at the same time")
      ->capture_default_str();
  sub->add_option("--hop-rise", o->hop_rise, "rise of a fixed-gait hop [m]")->capture_default_str();
  sub->add_option("--wall-spines", o->wall_spines,
                  "engaged spines per grip on the flat wall (each holding capacity_mean_n)")
      ->capture_default_str();
  sub->add_option("--wall-height", o->wall_height,
                  "height of the flat wall's grip sites above the start [m] (default: goal + 5)");
  sub->add_flag("--dynamic-catch", o->dynamic_catch,
                "also require every stance to survive the snatch of a fall (slower)");
  sub->add_option("--out", o->out, "write the plan (JSON) here, for cliffhop simulate");

  return [o]() {
    planner::Scenario s = resolveScenario(o->common);
    checkOption("--goal-height", o->goal_height, Bounds::positive(), "m");
    checkOption("--wall-spines", o->wall_spines, Bounds::positive(), "spines");
    const double wall_top = o->wall_height > 0.0 ? o->wall_height : o->goal_height + 5.0;
    checkOption("--wall-height", wall_top, Bounds::positive(), "m");

    checkOption("--site-radius", o->site_radius, Bounds::positive(), "m");
    const double shear = o->wall_spines * s.microspines.capacity_mean;
    std::unique_ptr<planner::SiteSource> sites;
    if (o->terrain.empty()) {
      double x_min = 0.0, x_max = 0.0, z_min = 0.0;
      for (const auto& p : s.formation.positions) {
        x_min = std::min(x_min, p.x());
        x_max = std::max(x_max, p.x());
        z_min = std::min(z_min, p.z());
      }
      // Sites every 1 cm for the fixed gait (its hops land where it says), every 5 cm for the
      // search (each expansion ranks every site within reach).
      const double spacing = o->planner == "fixed-gait" ? 0.01 : 0.05;
      sites = std::make_unique<planner::FlatWallSites>(
          x_min - 1.0, x_max + 1.0, z_min - 0.5, wall_top, spacing,
          dynamics::GripCapacity::isotropic(shear, s.microspines.pull_off_fraction));
    } else {
      auto t = std::make_shared<const terrain::Terrain>(
          terrain::Terrain::load(o->terrain, s.microspines));
      sites = std::make_unique<planner::TerrainSites>(t, s.robot.mass, s.robot.radius(),
                                                      s.body.surface_gravity);
    }

    const bool tty = isatty(STDERR_FILENO) != 0;
    auto last = std::chrono::steady_clock::now();
    const auto t0 = last;
    auto progress = [&](std::size_t hops, double height) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(tty ? 200 : 2000)) return;
      last = now;
      std::cerr << (tty ? "\r" : "") << "plan: " << hops << " hops, " << formatNumber(height, 4)
                << " of " << formatNumber(o->goal_height, 4) << " m" << (tty ? "   " : "\n")
                << std::flush;
    };
    planner::PlanResult r;
    if (o->planner == "fixed-gait") {
      planner::FixedGaitOptions gait;
      gait.hop_at_once = o->hop_at_once;
      gait.hop_rise = o->hop_rise;
      gait.site_radius = o->site_radius;
      gait.stance.dynamic_catch = o->dynamic_catch;
      r = planner::planFixedGait(s, *sites, o->goal_height, gait, progress);
    } else {
      planner::SearchOptions so;
      so.planner = o->planner;
      so.hop_at_once = o->hop_at_once;
      so.stance.dynamic_catch = o->dynamic_catch;
      checkOption("--time-limit", o->time_limit, Bounds::nonNegative(), "s");
      checkOption("--horizon", o->horizon, Bounds::nonNegative(), "m");
      checkOption("--heuristic-weight", o->heuristic_weight, Bounds::closed(1.0, 1e6), "");
      so.time_limit = o->time_limit;
      so.horizon = o->horizon;
      so.heuristic_weight = o->heuristic_weight;
      if (o->objective == "weighted") {
        if (o->weights.size() != 3) {
          throw InputError("--objective weighted needs --weights P,T,R (three numbers)",
                           "--weights");
        }
        for (double w : o->weights) checkOption("--weights", w, Bounds::nonNegative(), "");
        so.objective = planner::SearchObjective{o->weights[0], o->weights[1], o->weights[2]};
      } else if (!o->weights.empty()) {
        throw InputError("--weights needs --objective weighted, got --objective " + o->objective,
                         "--weights");
      } else {
        so.objective = o->objective == "propellant" ? planner::SearchObjective{1.0, 0.0, 0.0}
                       : o->objective == "time"     ? planner::SearchObjective{0.0, 1.0, 0.0}
                                                    : planner::SearchObjective{0.0, 0.0, 1.0};
      }
      if (tty) std::cerr << "plan: tabulating hops (NLopt) ...";
      dynamics::HopLimits limits;
      limits.touchdown_speed_max = s.microspines.touchdown_speed_max;
      const planner::HopCostModel table(s.robot, dynamics::GravityField::of(s.body), limits);
      std::string why;
      const auto start = planner::startStance(s, *sites, o->site_radius, why);
      if (start.empty()) {
        r.reason = why;
      } else {
        // Every hop solved exactly; one that cannot be is planned round.
        r = planner::planClimb(s, *sites, table, start, o->goal_height, so, o->objective);
      }
    }
    if (tty) std::cerr << "\r" << std::string(60, ' ') << "\r";
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    planner::Plan plan = r.plan;
    plan.objective = o->planner == "fixed-gait" ? "none (fixed gait)" : o->objective;
    if (o->terrain.empty()) plan.wall_spines = o->wall_spines;  // for cliffhop simulate
    if (!o->terrain.empty()) plan.terrain_file = o->terrain;    // the replay draws it

    // How the hops fly alone in the 6-DOF model (terrain plans): the wheels' verdict.
    constexpr double kFlownTolerance = 0.05;  // [m]
    std::size_t flown = 0, flown_off = 0, flown_off_shooting = 0;
    double flown_worst = 0.0;
    for (const planner::PlannedHop& h : plan.hops) {
      if (!h.flown_miss) continue;
      ++flown;
      flown_worst = std::max(flown_worst, *h.flown_miss);
      if (*h.flown_miss > kFlownTolerance) {
        ++flown_off;
        if (h.solver != "ipopt") ++flown_off_shooting;
      }
    }
    const nlohmann::ordered_json pj = planner::toJson(plan);
    if (!o->out.empty() && r.solved) {
      writeTextFileAtomically(o->out, pj.dump(1) + "\n");
    }
    if (o->common.json) {
      nlohmann::ordered_json j;
      j["solved"] = r.solved;
      if (!r.solved) j["reason"] = r.reason;
      j["planner"] = plan.planner;
      j["planning_time_s"] = seconds;
      j["repairs"] = r.repairs;
      if (flown > 0) {
        j["flown"] = {{"hops", flown},
                      {"missing_over_m", kFlownTolerance},
                      {"missing", flown_off},
                      {"missing_by_shooting", flown_off_shooting},
                      {"worst_miss_m", flown_worst}};
      }
      j["totals"] = pj["totals"];
      if (!o->out.empty() && r.solved) j["plan_file"] = o->out;
      printJson(j);
    } else {
      std::cout << "Plan (" << plan.planner << ") of " << s.formation.robots << " robots on "
                << s.body.name << " to " << formatNumber(o->goal_height, 4) << " m on "
                << (o->terrain.empty() ? "a flat wall, " + formatNumber(o->wall_spines, 3) +
                                             " spines per grip (" + formatNumber(shear, 4) + " N)"
                                       : o->terrain)
                << "\n";
      if (!r.solved) std::cout << "  no route: " << r.reason << "\n";
      const auto& t = plan.totals;
      std::cout << "  hops " << plan.hops.size() << ", climbed "
                << formatNumber(t.height_climbed, 5) << " m in " << formatNumber(t.time, 5)
                << " s, worst contingency margin " << formatNumber(t.worst_contingency_margin, 3)
                << " (planned in " << formatNumber(seconds, 3) << " s";
      if (r.repairs > 0) {
        std::cout << "; " << r.repairs << " hops replanned round, no exact solve made them";
      }
      std::cout << ")\n";
      if (flown > 0) {
        std::cout << "  flown alone in the 6-DOF model (open-loop, the PD loop steering): "
                  << flown - flown_off << " of " << flown << " hops land within "
                  << formatNumber(kFlownTolerance * 100.0, 3) << " cm, worst "
                  << formatNumber(flown_worst, 3) << " m";
        if (flown_off > 0) {
          std::cout << "; " << flown_off << " (" << flown_off_shooting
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
      if (!o->out.empty() && r.solved) std::cerr << "wrote " << o->out << "\n";
    }
    return r.solved ? int{kExitOk} : int{kExitInfeasible};
  };
}

}  // namespace cliffhop::app
