// `cliffhop montecarlo`: the probability that a formation falls when robots fail to grip
// (paper Figs. 12-13), estimated by Monte Carlo, and the critical number of spines per robot.

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "cliffhop/analysis/montecarlo.hpp"
#include "cliffhop/analysis/tether_load_model.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/dynamics/body.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace cliffhop::app {

namespace {

/// The lists of --robots, --failing and --spines: ranges up to 100000 values long.
constexpr IntListLimits kListLimits{.max_span = 99999, .max_values = 100000};

std::string csvOf(const analysis::MonteCarloResult& r) {
  std::ostringstream out;
  out << "robots,failing,spines,trials,failures,p_fail,ci_low,ci_high\n";
  for (const auto& f : r.rows) {
    out << f.robots << ',' << f.failing << ',' << f.spines << ',' << f.trials << ',' << f.failures
        << ',' << formatNumber(f.p_fail) << ',' << formatNumber(f.ci_low) << ','
        << formatNumber(f.ci_high) << '\n';
  }
  return out.str();
}

nlohmann::ordered_json capacityJson(const analysis::CapacityDistribution& d) {
  nlohmann::ordered_json j;
  j["name"] = d.name();
  switch (d.kind) {
    case analysis::CapacityDistribution::Kind::kUniform:
      j["lo_n"] = d.lo;
      j["hi_n"] = d.hi;
      break;
    case analysis::CapacityDistribution::Kind::kNormal:
      j["mean_n"] = d.mean;
      j["sd_n"] = d.sd;
      j["lo_n"] = d.lo;
      j["hi_n"] = d.hi;
      break;
    case analysis::CapacityDistribution::Kind::kFixed:
      j["value_n"] = d.mean;
      break;
  }
  j["description"] = d.describe();
  return j;
}

/// The command line of `cliffhop montecarlo` (the sweep's own options are
/// analysis::MonteCarloOptions, made from these).
struct MonteCarloCommandOptions {
  CommonOptions common;
  std::string body;
  std::string robots{"2-6"};
  std::string failing{"1"};
  std::string spines{"1-40"};
  std::int64_t trials{100000};
  std::string model{"shared"};
  std::uint64_t seed{1};
  int threads{0};
  std::string capacity{"uniform"};
  std::string grip{"isotropic"};
  double capacity_sd{0.25};
  std::string csv;
};

/// The scenario, on the body --body names if given.
planner::Scenario scenarioFrom(const MonteCarloCommandOptions& o) {
  planner::Scenario scenario = resolveScenario(o.common);
  if (!o.body.empty()) {
    const auto body = dynamics::findBody(o.body);
    if (!body) {
      throw InputError("must be one of " + dynamics::knownBodyNames() + ", got '" + o.body + "'",
                       "--body");
    }
    scenario.body = *body;
  }
  return scenario;
}

/// The sweep: the lists of N, k and S, the trials, the seed, the threads and one spine's
/// capacity as --capacity names it, from the scenario's microspines.
analysis::MonteCarloOptions sweepFrom(const MonteCarloCommandOptions& o,
                                      const planner::Scenario& scenario) {
  analysis::MonteCarloOptions mc = analysis::monteCarloOptionsFor(scenario);
  mc.robots = parseIntList(o.robots, "--robots", kListLimits);
  mc.failing = parseIntList(o.failing, "--failing", kListLimits);
  mc.spines = parseIntList(o.spines, "--spines", kListLimits);
  mc.trials = o.trials;
  mc.seed = o.seed;
  mc.threads = o.threads;
  const auto& spines = scenario.microspines;
  if (o.capacity == "uniform") {
    mc.capacity = analysis::CapacityDistribution::uniform(spines.capacity.lo, spines.capacity.hi);
  } else if (o.capacity == "normal") {
    mc.capacity = analysis::CapacityDistribution::normal(spines.capacity_mean, o.capacity_sd,
                                                         spines.capacity.lo, spines.capacity.hi);
  } else if (o.capacity == "fixed") {
    mc.capacity = analysis::CapacityDistribution::fixed(spines.capacity_mean);
  } else {
    throw InputError("must be one of uniform, normal, fixed, got '" + o.capacity + "'",
                     "--capacity");
  }
  return mc;
}

/// The load model --model names; the tether models hold their grips in --grip's directions.
/// An error names the library's field (asOption() makes it the option's).
std::unique_ptr<analysis::LoadModel> loadModelFrom(const MonteCarloCommandOptions& o,
                                                   const planner::Scenario& scenario) {
  analysis::TetherLoadOptions tether_options;
  if (o.grip == "hooks") {
    tether_options.grip = analysis::GripDirections::kHooks;
  } else if (o.grip != "isotropic") {
    throw InputError("must be isotropic or hooks, got '" + o.grip + "'", "grip");
  }
  return o.model == "tethered" || o.model == "dynamic"
             ? analysis::makeTetherLoadModel(o.model, scenario, tether_options)
             : analysis::makeLoadModel(o.model, scenario);
}

/// The library's error named by the command-line option, not the library's field.
InputError asOption(const InputError& e) {
  std::string key = e.key();
  if (key.rfind("capacity.sd", 0) == 0) {
    key = "--capacity-sd";
  } else if (key.rfind("capacity", 0) == 0) {
    key = "--capacity (" + key + ")";
  } else if (key == "robot.mass_kg" || key == "body.surface_gravity_m_s2") {
    // from the scenario: keep its key
  } else if (!key.empty()) {
    key = "--" + key;
  }
  return InputError(e.detail(), key, e.file(), e.line());
}

/// A finished sweep and the model it ran on.
struct Sweep {
  std::unique_ptr<analysis::LoadModel> model;
  analysis::MonteCarloResult result;
};

Sweep runSweep(const MonteCarloCommandOptions& o, const planner::Scenario& scenario,
               const analysis::MonteCarloOptions& mc) {
  Sweep sweep;
  try {
    sweep.model = loadModelFrom(o, scenario);
    mc.validate();
    Progress progress("montecarlo");
    sweep.result = analysis::runMonteCarlo(mc, *sweep.model,
                                           [&](double f, const std::string&) { progress(f); });
  } catch (const InputError& e) {
    throw asOption(e);
  }
  return sweep;
}

void printSweepJson(const MonteCarloCommandOptions& o, const planner::Scenario& scenario,
                    const analysis::MonteCarloOptions& mc, const Sweep& sweep) {
  const analysis::MonteCarloResult& result = sweep.result;
  nlohmann::ordered_json j;
  j["model"] = result.model;
  j["seed"] = mc.seed;
  j["capacity_distribution"] = capacityJson(mc.capacity);
  if (!sweep.model->pooled()) j["grip"] = o.grip;
  j["body"] = scenario.body.name;
  j["surface_gravity_m_s2"] = scenario.body.surface_gravity;
  j["robot_mass_kg"] = scenario.robot.mass;
  j["trials"] = mc.trials;
  j["rows"] = nlohmann::ordered_json::array();
  for (const auto& f : result.rows) {
    j["rows"].push_back({{"robots", f.robots},
                         {"failing", f.failing},
                         {"spines", f.spines},
                         {"trials", f.trials},
                         {"failures", f.failures},
                         {"p_fail", f.p_fail},
                         {"ci_low", f.ci_low},
                         {"ci_high", f.ci_high}});
  }
  j["critical_spines"] = nlohmann::ordered_json::array();
  for (const auto& c : result.critical) {
    j["critical_spines"].push_back({{"robots", c.robots},
                                    {"failing", c.failing},
                                    {"spines", c.spines},
                                    {"bracketed", c.bracketed}});
  }
  printJson(j);
}

void printSweepTables(const MonteCarloCommandOptions& o, const planner::Scenario& scenario,
                      const analysis::MonteCarloOptions& mc, const Sweep& sweep) {
  const analysis::MonteCarloResult& result = sweep.result;
  std::cout << "P(formation falls), model " << result.model << ", " << scenario.body.name
            << " (g = " << formatNumber(scenario.body.surface_gravity) << " m/s^2), robots of "
            << formatNumber(scenario.robot.mass) << " kg, spine capacity " << mc.capacity.describe()
            << (sweep.model->pooled() ? std::string() : ", grip " + o.grip) << ", " << mc.trials
            << " trials a row, seed " << mc.seed << "\n\n";
  Table t({"robots", "failing", "spines", "p_fail", "95% low", "95% high"});
  for (const auto& f : result.rows) {
    t.add({std::to_string(f.robots), std::to_string(f.failing), std::to_string(f.spines),
           formatNumber(f.p_fail, 4), formatNumber(f.ci_low, 4), formatNumber(f.ci_high, 4)});
  }
  t.print(std::cout);
  std::cout << "\nCritical spines per robot (largest S with P(fail) >= 0.5)\n\n";
  Table c({"robots", "failing", "spines", "note"});
  for (const auto& k : result.critical) {
    c.add({std::to_string(k.robots), std::to_string(k.failing), std::to_string(k.spines),
           k.bracketed ? "" : "not bracketed by the tested spine counts"});
  }
  c.print(std::cout);
  if (!o.csv.empty()) std::cerr << "wrote " << o.csv << "\n";
}

int runMonteCarloCommand(const MonteCarloCommandOptions& o) {
  const planner::Scenario scenario = scenarioFrom(o);
  const analysis::MonteCarloOptions mc = sweepFrom(o, scenario);
  const Sweep sweep = runSweep(o, scenario, mc);
  if (!o.csv.empty()) writeTextFileAtomically(o.csv, csvOf(sweep.result));
  if (o.common.json) {
    printSweepJson(o, scenario, mc, sweep);
  } else {
    printSweepTables(o, scenario, mc, sweep);
  }
  return int{kExitOk};
}

}  // namespace

Runner addMonteCarloCommand(CLI::App& app) {
  auto opts = std::make_shared<MonteCarloCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "montecarlo",
      "Probability that the formation falls when robots fail to grip (paper Figs. 12-13), by "
      "Monte Carlo over the spine capacities, and the critical number of spines per robot: the "
      "largest count whose P(fail) is at least 0.5. Same seed, same counts, for any --threads.");
  addCommonOptions(*sub, opts->common);
  sub->add_option("--body", opts->body,
                  "celestial body, overriding the scenario's: " + dynamics::knownBodyNames());
  sub->add_option("--robots", opts->robots, "robots in the formation N, 2-8: a range 2-6 or list")
      ->capture_default_str();
  sub->add_option("--failing", opts->failing,
                  "robots failing to grip k (pairs with k >= N are skipped): a range or list")
      ->capture_default_str();
  sub->add_option("--spines", opts->spines,
                  "engaged spines per anchored robot S: a range 1-40 or a list 1,3,5")
      ->capture_default_str();
  sub->add_option("--trials", opts->trials, "trials per (N, k, S)")->capture_default_str();
  sub->add_option("--model", opts->model,
                  "load model: shared (the paper: anchors share N m g), tethered (each anchor's "
                  "load from the tether statics, with the cascade) or dynamic (the peak loads of "
                  "the tethers' catch)")
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "seed of the whole run")->capture_default_str();
  sub->add_option("--threads", opts->threads, "worker threads, 0 for all cores")
      ->capture_default_str();
  sub->add_option("--capacity", opts->capacity,
                  "one spine's capacity: uniform over microspines.capacity_n, normal (mean "
                  "capacity_mean_n, sd --capacity-sd, truncated to capacity_n) or fixed "
                  "(capacity_mean_n)")
      ->capture_default_str();
  sub->add_option("--capacity-sd", opts->capacity_sd,
                  "standard deviation of --capacity normal before truncation [N]")
      ->capture_default_str();
  sub->add_option("--grip", opts->grip,
                  "tethered and dynamic: the directions a grip holds its shear in: isotropic "
                  "(spines all round the sphere, any direction along the wall) or hooks (down the "
                  "wall within the friction cone of microspines.friction's lower end); pull-off "
                  "is microspines.pull_off_fraction of the shear")
      ->capture_default_str();
  sub->add_option("--csv", opts->csv, "also write every row to this CSV file (atomically)");
  return [opts]() { return runMonteCarloCommand(*opts); };
}

}  // namespace cliffhop::app
