// `cliffhop params [--scenario F] [--json | --yaml] [--out F]`: the parameters a run will use,
// the defaults merged with the scenario file.

#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/planner/scenario_io.hpp"
#include "commands.hpp"

namespace cliffhop::app {

Runner addParamsCommand(CLI::App& app) {
  struct Options {
    CommonOptions common;
    bool yaml{false};
    std::string out;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "params",
      "Print the parameters a run uses: the built-in defaults (the paper's 4-robot Mars climb) "
      "merged with --scenario. The JSON or YAML output is itself a scenario file.");
  addCommonOptions(*sub, opts->common);
  auto* yaml = sub->add_flag("--yaml", opts->yaml,
                             "print a commented YAML scenario file (every key, unit and doc)");
  yaml->excludes(sub->get_option("--json"));
  sub->add_option("--out", opts->out,
                  "write the JSON (with --json) or YAML scenario to this file instead of stdout");

  return [opts]() {
    const planner::Scenario s = resolveScenario(opts->common);
    std::string text;
    if (opts->common.json) {
      text = planner::toJson(s).dump(2) + "\n";
    } else if (opts->yaml || !opts->out.empty()) {
      text = planner::toYaml(s);
    } else {
      std::cout << "Parameters of scenario '" << s.name << "'"
                << (opts->common.scenario_file.empty() ? " (built-in default)"
                                                       : " from " + opts->common.scenario_file)
                << "\n\n";
      Table t({"key", "value", "unit", "meaning"});
      for (const auto& r : planner::parameterTable(s)) t.add({r.key, r.value, r.unit, r.doc});
      t.print(std::cout, 90);
      return int{kExitOk};
    }
    if (opts->out.empty()) {
      std::cout << text;
    } else {
      writeTextFileAtomically(opts->out, text);
      std::cerr << "wrote " << opts->out << "\n";
    }
    return int{kExitOk};
  };
}

}  // namespace cliffhop::app
