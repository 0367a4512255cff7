// The speed target of planning a whole climb: plan the paper's climb of 4 robots on Mars (254 m)
// on the default generated cliff, optimise every hop exactly, and validate the plan by
// simulating the whole climb, on one core, in at most 60 s (plan: the stance search and every
// hop solved exactly, planClimb). Prints each phase's wall and CPU
// time and what it produced; --json for a script. Not a Google Benchmark: one run is 30-60 s.
//
//   climb_cliff [--goal M] [--seed N | --seeds A-B] [--wheel-torque NM] [--json]
//
// --seeds A-B: the same on the cliffs of seeds A to B, one row each, and how many were planned
// and validated (the planner's robustness; a few minutes).
//
// --wheel-torque: the robots' reaction-wheel torque [N m] (default the scenario's 0.02; the
// paper gives none). With 0.1 N m the 254 m climb's hops can be flown and its simulation
// passes (docs/planner.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cliffhop/cliffhop.hpp"
#include "cliffhop/core/format.hpp"

namespace {

using namespace cliffhop;

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
};

struct Phase {
  std::string name;
  double wall_s{0.0};
  double cpu_s{0.0};
  std::string result;
};

Phase phase(const std::string& name, const Clock& since, std::string result) {
  const Clock now;
  return {name, std::chrono::duration<double>(now.wall - since.wall).count(),
          static_cast<double>(now.cpu - since.cpu) / CLOCKS_PER_SEC, std::move(result)};
}

// One run of the job on the cliff of \p seed: its phases and what they produced.
struct Run {
  int seed{0};
  std::vector<Phase> phases;
  Phase total;
  bool planned{false};
  bool validated{false};
  double plan_wall{0.0};  // cliff, hop table and plan [s]
  double height_climbed{0.0};
  double simulated_height{0.0};
  std::size_t correction_hops{0};
  double correction_propellant{0.0};
  std::size_t replanned_hops{0};
};

Run run(const planner::Scenario& s, double goal, int seed) {
  Run out;
  out.seed = seed;
  std::vector<Phase>& phases = out.phases;
  const Clock total;

  Clock t;
  TerrainSpec cp;  // the default cliff: 20 m x 300 m
  cp.seed = seed;
  const Terrain cliff = Terrain::generate(cp, s.microspines);
  phases.push_back(phase("cliff", t, std::to_string(cliff.cliff()->sites().size()) + " sites"));

  t = Clock{};
  ClimbPlanner planner(s, cliff);
  const planner::HopCostModel& table = planner.hopCosts();
  phases.push_back(phase("hop table", t,
                         std::to_string(table.feasibleEntries()) + " of " +
                             std::to_string(table.entries()) + " entries"));

  t = Clock{};
  PlanRequest request;
  request.planner = PlannerKind::stance_search;
  request.goal_height_m = goal;
  const PlanResult plan = planner.plan(request);
  std::size_t shot = 0;
  for (const planner::PlannedHop& h : plan.plan.hops) shot += h.solver != "ipopt";
  phases.push_back(phase("plan", t,
                         plan.solved()
                             ? std::to_string(plan.plan.hops.size()) + " hops (" +
                                   std::to_string(shot) + " by the shooting, " +
                                   std::to_string(plan.repairs) + " replanned round; search " +
                                   formatNumber(plan.search_s.value_or(0.0), 3) + " s, " +
                                   std::to_string(plan.exact_solves) + " exact solves " +
                                   formatNumber(plan.exact_s.value_or(0.0), 3) + " s)"
                             : "not solved: " + plan.reason));

  t = Clock{};
  SimulationResult sim;
  if (plan.solved()) {
    SimulationOptions so;
    so.sample_interval = 0.0;
    sim = simulate(s, cliff, plan.plan, so);
  }
  phases.push_back(
      phase("simulation", t,
            (sim.succeeded ? std::string("succeeded")
                           : "failed at " + formatNumber(sim.height, 4) + " m: " + sim.message) +
                " (" + std::to_string(sim.replanned_hops) + " hops re-solved before take-off, " +
                std::to_string(sim.correction_hops) + " correction hops, " +
                formatNumber(sim.correction_propellant * 1000.0, 4) + " g)"));
  out.total = phase("total", total, "");
  out.planned = plan.solved();
  out.validated = sim.succeeded;
  // Plan + optimise: the cliff, the hop table and the plan; the target counts the simulation
  // (validation) too.
  out.plan_wall = phases[0].wall_s + phases[1].wall_s + phases[2].wall_s;
  out.height_climbed = plan.plan.totals.height_climbed;
  out.simulated_height = sim.height;
  out.correction_hops = sim.correction_hops;
  out.correction_propellant = sim.correction_propellant;
  out.replanned_hops = sim.replanned_hops;
  return out;
}

nlohmann::ordered_json toJson(const Run& r, double goal) {
  nlohmann::ordered_json j;
  j["goal_m"] = goal;
  j["seed"] = r.seed;
  for (const Phase& p : r.phases) {
    j["phases"].push_back(
        {{"name", p.name}, {"wall_s", p.wall_s}, {"cpu_s", p.cpu_s}, {"result", p.result}});
  }
  j["total_wall_s"] = r.total.wall_s;
  j["total_cpu_s"] = r.total.cpu_s;
  j["plan_optimise_wall_s"] = r.plan_wall;
  j["planned"] = r.planned;
  j["validated"] = r.validated;
  j["height_climbed_m"] = r.height_climbed;
  j["simulated_height_m"] = r.simulated_height;
  j["correction_hops"] = r.correction_hops;
  j["correction_propellant_kg"] = r.correction_propellant;
  j["replanned_hops"] = r.replanned_hops;
  j["target_s"] = 60.0;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  double goal = 254.0;
  int seed = 1;
  int seed_last = 0;  // with --seeds: seed to seed_last
  bool many = false;
  bool json = false;
  double wheel_torque = 0.0;  // 0: the scenario's
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--goal" && i + 1 < argc) {
      goal = std::atof(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::atoi(argv[++i]);
    } else if (a == "--seeds" && i + 1 < argc) {
      char extra = 0;
      many = true;
      if (std::sscanf(argv[++i], "%d-%d%c", &seed, &seed_last, &extra) != 2 || seed_last < seed) {
        std::cerr << "climb_cliff: --seeds must be A-B with A <= B, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (a == "--wheel-torque" && i + 1 < argc) {
      wheel_torque = std::atof(argv[++i]);
      if (!(wheel_torque > 0.0)) {
        std::cerr << "climb_cliff: --wheel-torque must be > 0 N m, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (a == "--json") {
      json = true;
    } else {
      std::cerr << "climb_cliff: unknown option '" << a
                << "'\nusage: climb_cliff [--goal M] [--seed N | --seeds A-B] [--wheel-torque NM] "
                   "[--json]\n";
      return 2;
    }
  }
  if (!(goal > 0.0) || goal > 290.0) {
    std::cerr << "climb_cliff: --goal must be in (0, 290] m on the 300 m cliff, got " << goal
              << "\n";
    return 2;
  }
  planner::Scenario s = planner::defaultScenario();
  if (wheel_torque > 0.0) s.robot.wheels.torque_max = wheel_torque;
  if (many) {
    // The planner's robustness: one row per cliff.
    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    int planned = 0, validated = 0;
    if (!json) {
      std::printf("Plan, optimise and validate %.0f m of 4 robots on the cliffs of seeds %d-%d\n",
                  goal, seed, seed_last);
      std::printf("%4s %9s %9s %9s  %s\n", "seed", "plan [s]", "sim [s]", "total [s]", "result");
    }
    for (int k = seed; k <= seed_last; ++k) {
      const Run r = run(s, goal, k);
      planned += r.planned;
      validated += r.validated;
      // Progress on stderr: a cliff takes up to a minute or two, the table comes at the end
      // with --json.
      std::fprintf(stderr, "climb_cliff: seed %d of %d-%d: %s, %s (%.1f s)\n", k, seed, seed_last,
                   r.planned ? "planned" : "not planned",
                   r.validated ? "validated" : "not validated", r.total.wall_s);
      if (json) {
        runs.push_back(toJson(r, goal));
        continue;
      }
      const std::string& result = !r.planned ? r.phases[2].result : r.phases[3].result;
      std::printf("%4d %9.2f %9.2f %9.2f  %s\n", k, r.phases[2].wall_s, r.phases[3].wall_s,
                  r.total.wall_s, result.c_str());
      std::fflush(stdout);
    }
    const int n = seed_last - seed + 1;
    if (json) {
      nlohmann::ordered_json j;
      j["goal_m"] = goal;
      j["runs"] = runs;
      j["cliffs"] = n;
      j["planned"] = planned;
      j["validated"] = validated;
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("%d of %d cliffs planned, %d validated\n", planned, n, validated);
    }
    return 0;
  }
  const Run r = run(s, goal, seed);

  if (json) {
    std::cout << toJson(r, goal).dump(2) << "\n";
  } else {
    std::printf("Plan, optimise and validate %.0f m of 4 robots on the default cliff (seed %d)\n",
                goal, seed);
    std::printf("%-12s %9s %9s  %s\n", "phase", "wall [s]", "cpu [s]", "result");
    for (const Phase& p : r.phases) {
      std::printf("%-12s %9.2f %9.2f  %s\n", p.name.c_str(), p.wall_s, p.cpu_s, p.result.c_str());
    }
    std::printf(
        "%-12s %9.2f %9.2f  target 60 s on one core for plan + optimise + validate: plan + "
        "optimise %.1f s, %s; validation %s\n",
        "total", r.total.wall_s, r.total.cpu_s, r.plan_wall,
        r.planned && r.validated && r.total.wall_s <= 60.0 ? "met"
        : r.planned && r.plan_wall <= 60.0                 ? "within it"
                                                           : "not met",
        r.validated ? "succeeds" : "fails (docs/planner.md, \"Not yet\")");
  }
  return r.planned ? 0 : 3;
}
