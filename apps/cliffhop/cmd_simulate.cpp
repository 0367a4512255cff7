// `cliffhop simulate`: the whole climb of a plan in the inline integrator — every robot, the
// tethers, the thrust profiles, gripping and releasing — with grips made to fail on demand.

#include <unistd.h>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/cliffhop.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/plan.hpp"
#include "cliffhop/simulation/climb_simulation.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "replay.hpp"
#include "web_page.hpp"

namespace cliffhop::app {
namespace {

// An output file must be creatable before the simulation runs: its directory exists and is
// writable, and it is not itself a directory. InputError naming \p option and \p path otherwise.
void checkWritable(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  const auto dir = fs::absolute(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError("cannot be written: directory '" + dir.string() + "' does not exist", option,
                     path);
  }
  if (fs::is_directory(path, ec)) {
    throw InputError("cannot be written: it is a directory", option, path);
  }
  if (access(dir.c_str(), W_OK) != 0) {
    throw InputError("cannot be written: directory '" + dir.string() + "' is not writable", option,
                     path);
  }
}

// The terrain a plan was made on, whose sites the anchors grip (and whose rock the hops back
// clear and the replay draws); the flat wall when the plan names none. A relative path is tried
// as it is, then beside the plan file.
Terrain planTerrain(const planner::Plan& plan, const std::string& plan_file) {
  namespace fs = std::filesystem;
  if (plan.terrain_file.empty()) return Terrain();
  fs::path path = plan.terrain_file;
  std::error_code ec;
  if (path.is_relative() && !fs::exists(path, ec)) {
    const fs::path beside = fs::path(plan_file).parent_path() / path;
    if (fs::exists(beside, ec)) path = beside;
  }
  if (!fs::exists(path, ec)) {
    throw InputError("names the terrain '" + plan.terrain_file +
                         "', which does not exist (relative to the working directory or "
                         "beside the plan): the simulation needs its grip sites and rock",
                     "terrain", plan_file);
  }
  return Terrain::load(path, plan.scenario.microspines);
}

struct SimulateOptions {
  std::string plan_file;
  std::vector<std::string> fail_grip;
  std::string csv;
  std::string html;
  bool json{false};
  bool open_loop{false};
  bool no_corrections{false};
  bool no_replan{false};
};

/// How the plan is flown: the flags' choices and the grips made to fail, checked against it.
simulation::SimulationOptions simulationOptionsFrom(const SimulateOptions& o,
                                                    const planner::Plan& plan) {
  simulation::SimulationOptions so;
  so.guided = !o.open_loop;
  so.correct_misses = !o.no_corrections;
  so.replan_misses = !o.no_replan;
  for (const std::string& spec : o.fail_grip) {
    so.fail_grips.push_back(simulation::parseFailGrip(spec, "--fail-grip"));
  }
  simulation::validateFailGrips(plan, so.fail_grips, "--fail-grip");
  return so;
}

void writeOutputFiles(const SimulateOptions& o, const planner::Plan& plan,
                      const SimulationResult& sim, const Terrain& terrain) {
  if (!o.csv.empty()) writeTextFileAtomically(o.csv, simulation::samplesCsv(sim));
  if (!o.html.empty()) {
    writeWebPage(o.html, "--html", "replay.html", "replay.js",
                 "cliffhop replay: " + std::filesystem::path(o.plan_file).filename().string(),
                 replayData(plan, sim, terrain.cliff().get(), o.plan_file));
  }
}

nlohmann::ordered_json failedGripsJson(const SimulationResult& sim) {
  auto fails = nlohmann::ordered_json::array();
  for (const auto& f : sim.failed_grips) {
    fails.push_back({{"robot", f.robot},
                     {"hop", f.hop},
                     {"time_s", f.time},
                     {"drop_m", f.drop},
                     {"lowest_z_m", f.lowest_z},
                     {"recovered", f.recovered},
                     {"recovery_start_s", f.recovery_start},
                     {"recovered_time_s", f.recovered_time},
                     {"recovery_propellant_kg", f.recovery_propellant}});
  }
  return fails;
}

nlohmann::ordered_json letGoJson(const SimulationResult& sim) {
  auto let_go = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < sim.let_go.size(); ++k) {
    let_go.push_back({{"robot", sim.let_go[k]}, {"time_s", sim.let_go_times[k]}});
  }
  return let_go;
}

void printSimulationJson(const SimulateOptions& o, const SimulationResult& sim, bool guided,
                         double seconds) {
  nlohmann::ordered_json j;
  j["succeeded"] = sim.succeeded;
  if (!sim.succeeded) j["reason"] = sim.message;
  j["height_m"] = sim.height;
  j["planned_height_m"] = sim.planned_height;
  j["time_s"] = sim.time;
  j["planned_time_s"] = sim.planned_time;
  j["propellant_used_kg"] = sim.propellant_used;
  j["propellant_planned_kg"] = sim.propellant_planned;
  j["extra_propellant_kg"] = sim.extra_propellant;
  j["extra_time_s"] = sim.extra_time;
  j["guided"] = guided;
  j["landing_error_m"] = sim.landing_error_worst;
  j["landing_error_mean_m"] = sim.landing_error_mean;
  j["landing_errors_m"] = sim.landing_errors;
  j["max_site_offset_m"] = sim.max_site_offset;
  j["grip_capacity_n"] = sim.grip_capacity;
  j["peak_anchor_load_n"] = sim.peak_anchor_load;
  j["peak_anchor_load_per_robot_n"] = sim.peak_anchor_load_per_robot;
  j["min_anchor_margin"] = sim.min_anchor_margin;
  j["max_tether_extension_m"] = sim.max_tether_extension;
  j["max_tether_length_m"] = sim.max_tether_length;
  j["max_tether_tension_n"] = sim.max_tether_tension;
  j["failed_grips"] = failedGripsJson(sim);
  j["let_go"] = letGoJson(sim);
  j["hops_simulated"] = sim.hops_simulated;
  j["recovery_hops"] = sim.recovery_hops;
  j["correction_hops"] = sim.correction_hops;
  j["correction_propellant_kg"] = sim.correction_propellant;
  j["corrections_failed"] = sim.corrections_failed;
  j["replanned_hops"] = sim.replanned_hops;
  j["replans_failed"] = sim.replans_failed;
  j["integrator_steps"] = sim.steps;
  j["wall_time_s"] = seconds;
  if (!o.csv.empty()) j["csv_file"] = o.csv;
  if (!o.html.empty()) j["html_file"] = o.html;
  printJson(j);
}

/// The failed grips and the anchors that let go, a line each.
void printIncidents(const SimulationResult& sim) {
  for (const auto& f : sim.failed_grips) {
    std::cout << "  robot " << f.robot << " slipped on its hop " << f.hop << " at "
              << formatNumber(f.time, 5) << " s, hung " << formatNumber(f.drop, 4)
              << " m below its site, "
              << (f.recovered ? "gripped again at " + formatNumber(f.recovered_time, 5) + " s on " +
                                    formatNumber(f.recovery_propellant * 1000.0, 4) + " g"
                              : std::string("never gripped again"))
              << "\n";
  }
  for (std::size_t k = 0; k < sim.let_go.size(); ++k) {
    std::cout << "  robot " << sim.let_go[k] << "'s anchor let go at "
              << formatNumber(sim.let_go_times[k], 5) << " s\n";
  }
  if (!sim.failed_grips.empty()) {
    std::cout << "  extra: " << formatNumber(sim.extra_propellant * 1000.0, 4) << " g, "
              << formatNumber(sim.extra_time, 4) << " s\n";
  }
}

void printSimulationSummary(const SimulateOptions& o, const planner::Plan& plan,
                            const SimulationResult& sim, bool guided, double seconds) {
  std::cout << "Simulation of " << o.plan_file << ": " << plan.hops.size() << " hops of "
            << plan.scenario.formation.robots << " robots on " << plan.scenario.body.name << "\n";
  std::cout << "  " << (sim.succeeded ? "succeeded" : "FAILED: " + sim.message) << "\n";
  std::cout << "  height " << formatNumber(sim.height, 5) << " m (planned "
            << formatNumber(sim.planned_height, 5) << "), time " << formatNumber(sim.time, 5)
            << " s (planned " << formatNumber(sim.planned_time, 5) << "), " << sim.hops_simulated
            << " hops (" << sim.replanned_hops << " re-solved before take-off) + "
            << sim.recovery_hops << " recoveries + " << sim.correction_hops << " corrections ("
            << formatNumber(sim.correction_propellant * 1000.0, 4) << " g)\n";
  std::cout << "  landing error (" << (guided ? "guided to each site" : "open-loop") << ") worst "
            << formatNumber(sim.landing_error_worst * 1000.0, 4) << " mm, mean "
            << formatNumber(sim.landing_error_mean * 1000.0, 4) << " mm\n";
  std::cout << "  peak anchor load " << formatNumber(sim.peak_anchor_load, 4) << " N of "
            << formatNumber(sim.grip_capacity, 4) << " N, min margin "
            << formatNumber(sim.min_anchor_margin, 4) << "; tethers: max extension "
            << formatNumber(sim.max_tether_extension, 4) << " m, max tension "
            << formatNumber(sim.max_tether_tension, 4) << " N\n";
  printIncidents(sim);
  Table tab({"robot", "propellant used [g]", "planned [g]"});
  for (std::size_t k = 0; k < sim.propellant_used.size(); ++k) {
    tab.add({std::to_string(k + 1), formatNumber(sim.propellant_used[k] * 1000.0, 6),
             k < sim.propellant_planned.size() ? formatNumber(sim.propellant_planned[k] * 1000.0, 6)
                                               : std::string("-")});
  }
  tab.print(std::cout);
  std::cout << "  (" << sim.steps << " integrator steps, " << formatNumber(seconds, 3) << " s)\n";
  std::cout.flush();
  if (!o.csv.empty()) std::cerr << "wrote " << o.csv << "\n";
  if (!o.html.empty()) std::cerr << "wrote " << o.html << "\n";
}

int runSimulate(const SimulateOptions& o) {
  const planner::Plan plan = planner::loadPlan(o.plan_file);
  simulation::SimulationOptions so = simulationOptionsFrom(o, plan);
  if (!o.csv.empty()) checkWritable("--csv", o.csv);
  if (!o.html.empty()) checkWritable("--html", o.html);
  // A plan made on a terrain: its anchors hold what their sites hold (and the replay draws
  // the cliff).
  const Terrain terrain = planTerrain(plan, o.plan_file);

  StatusLine status("simulate");
  so.progress = status.callback();
  const SimulationResult sim = simulate(plan.scenario, terrain, plan, so);
  status.finish();
  const double seconds = status.seconds();
  writeOutputFiles(o, plan, sim, terrain);

  if (o.json) {
    printSimulationJson(o, sim, so.guided, seconds);
  } else {
    printSimulationSummary(o, plan, sim, so.guided, seconds);
  }
  return sim.succeeded ? int{kExitOk} : int{kExitInfeasible};
}

}  // namespace

Runner addSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Simulate the climb of a plan (from cliffhop plan --out) in 6-DOF: every robot, the "
      "tethers, the thrust profiles, gripping and releasing. Reports whether it succeeded, the "
      "height, propellant, landing errors, anchor loads and tether extensions. Exit code 3 "
      "when the formation falls.");
  sub->add_option("PLAN", o->plan_file, "plan file (JSON) written by cliffhop plan --out")
      ->required();
  sub->add_option("--fail-grip", o->fail_grip,
                  "robot=R,hop=H: robot R slips on its H-th hop (1-based), hangs from the "
                  "tethers and hops back (repeatable)");
  sub->add_option("--csv", o->csv,
                  "write every robot's position and the formation's centre over time (CSV)");
  sub->add_option("--html", o->html,
                  "write a replay of the climb: one self-contained web page (three.js) with the "
                  "cliff, the robots, the tethers and the hop arcs over time; play, pause, scrub, "
                  "follow a robot");
  sub->add_flag("--open-loop", o->open_loop,
                "fly each hop's thrust profile as planned from wherever the robot gripped, "
                "without the landing guidance that corrects it by feedback (misses then add up)");
  sub->add_flag("--no-corrections", o->no_corrections,
                "leave a robot that grips more than " +
                    formatNumber(simulation::SimulationOptions{}.site_tolerance, 3) +
                    " m off its planned site where it is (only each robot's last grip is held to "
                    "that), instead of hopping it back first");
  sub->add_flag("--no-replan", o->no_replan,
                "fly every hop on its planned profile, instead of re-solving before take-off, "
                "from where the robot grips, a hop whose planned profile would land more than " +
                    formatNumber(simulation::SimulationOptions{}.site_tolerance, 3) +
                    " m off its site or make an anchor let go (the robot's own planner knowing the "
                    "formation's state)");
  sub->add_flag("--json", o->json, "print one JSON object instead of the summary");
  return [o]() { return runSimulate(*o); };
}

}  // namespace cliffhop::app
