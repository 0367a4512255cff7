// `cliffhop params [--scenario F] [--json | --yaml | --markdown] [--out F]`: the parameters a
// run will use, the defaults merged with the scenario file.

#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/planner/scenario_io.hpp"
#include "commands.hpp"

namespace cliffhop::app {
namespace {

// A table cell: '|' would end the cell early.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// Every parameter as a Markdown reference, one table per top-level section in file order
// (docs/parameters.md is this output for the built-in scenario).
std::string parameterMarkdown(const std::vector<planner::ParameterRow>& rows,
                              const std::string& source, const std::string& value_column) {
  std::ostringstream md;
  md << "# Scenario parameters\n\n"
     << "Every key a scenario file may give, with its unit, the values it accepts, its "
     << value_column
     << " and its meaning. Keys nest as in the file: `robot.thruster.isp_s` is `isp_s` in the "
        "`thruster` mapping of `robot`. Values are SI unless the key says otherwise. The "
     << value_column << " is that of " << source
     << ". \"allowed\" is the range each field declares; a few fields are also checked against "
        "each other when a scenario is loaded (`robot.propellant_kg` below `robot.mass_kg`, "
        "for one).\n\n"
     << "Generated from the fields' declarations by `cliffhop params --markdown`; do not edit. "
        "Regenerate with `build/release/apps/cliffhop params --markdown --out "
        "docs/parameters.md` (the test `docs.parameters` fails when this file is stale).\n";
  std::optional<std::string> section;
  for (const planner::ParameterRow& r : rows) {
    const std::size_t dot = r.key.find('.');
    const std::string top = dot == std::string::npos ? std::string() : r.key.substr(0, dot);
    if (top != section) {
      section = top;
      md << "\n## " << (top.empty() ? "The scenario" : "`" + top + "`") << "\n\n"
         << "| key | unit | allowed | " << value_column << " | meaning |\n|---|---|---|---|---|\n";
    }
    md << "| `" << r.key << "` | " << cell(r.unit) << " | " << cell(r.allowed) << " | `"
       << cell(r.value) << "` | " << cell(r.doc) << " |\n";
  }
  return md.str();
}

}  // namespace

Runner addParamsCommand(CLI::App& app) {
  struct Options {
    CommonOptions common;
    bool yaml{false};
    bool markdown{false};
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
  auto* markdown = sub->add_flag(
      "--markdown", opts->markdown,
      "print a Markdown reference of every key: unit, allowed values, value and meaning, one "
      "table per section (docs/parameters.md is this output for the built-in defaults); a "
      "document, not a scenario file");
  markdown->excludes(sub->get_option("--json"));
  markdown->excludes(yaml);
  sub->add_option("--out", opts->out,
                  "write the JSON (with --json), the Markdown (with --markdown) or the YAML "
                  "scenario to this file instead of stdout");

  return [opts]() {
    const planner::Scenario s = resolveScenario(opts->common);
    std::string text;
    if (opts->common.json) {
      text = planner::toJson(s).dump(2) + "\n";
    } else if (opts->markdown) {
      const bool builtin = opts->common.scenario_file.empty();
      text = parameterMarkdown(planner::parameterTable(s),
                               builtin ? "the built-in scenario (the paper's 4 robots on Mars)"
                                       : "the scenario file `" + opts->common.scenario_file + "`",
                               builtin ? "default" : "value");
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
