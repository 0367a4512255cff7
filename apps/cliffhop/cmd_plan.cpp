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
                  "fixed-gait (the paper's gait: each robot in turn hops --hop-rise straight up)")
      ->check(CLI::IsMember({"fixed-gait"}))
      ->capture_default_str();
  sub->add_option("--objective", o->objective,
                  "what the search minimises: propellant, time or risk")
      ->check(CLI::IsMember({"propellant", "time", "risk"}))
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

    double x_min = 0.0, x_max = 0.0, z_min = 0.0;
    for (const auto& p : s.formation.positions) {
      x_min = std::min(x_min, p.x());
      x_max = std::max(x_max, p.x());
      z_min = std::min(z_min, p.z());
    }
    const double shear = o->wall_spines * s.microspines.capacity_mean;
    const planner::FlatWallSites sites(
        x_min - 1.0, x_max + 1.0, z_min - 0.5, wall_top, 0.01,
        dynamics::GripCapacity::isotropic(shear, s.microspines.pull_off_fraction));

    planner::FixedGaitOptions gait;
    gait.hop_at_once = o->hop_at_once;
    gait.hop_rise = o->hop_rise;
    gait.stance.dynamic_catch = o->dynamic_catch;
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
    const planner::PlanResult r = planner::planFixedGait(s, sites, o->goal_height, gait, progress);
    if (tty) std::cerr << "\r" << std::string(60, ' ') << "\r";
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    planner::Plan plan = r.plan;
    plan.objective = o->planner == "fixed-gait" ? "none (fixed gait)" : o->objective;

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
      j["totals"] = pj["totals"];
      if (!o->out.empty() && r.solved) j["plan_file"] = o->out;
      printJson(j);
    } else {
      std::cout << "Plan (" << plan.planner << ") of " << s.formation.robots << " robots on "
                << s.body.name << " to " << formatNumber(o->goal_height, 4) << " m on a flat wall, "
                << formatNumber(o->wall_spines, 3) << " spines per grip (" << formatNumber(shear, 4)
                << " N)\n";
      if (!r.solved) std::cout << "  no route: " << r.reason << "\n";
      const auto& t = plan.totals;
      std::cout << "  hops " << plan.hops.size() << ", climbed "
                << formatNumber(t.height_climbed, 5) << " m in " << formatNumber(t.time, 5)
                << " s, worst contingency margin " << formatNumber(t.worst_contingency_margin, 3)
                << " (planned in " << formatNumber(seconds, 3) << " s)\n";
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
