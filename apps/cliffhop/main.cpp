// The `cliffhop` command: plan and budget climbs of tethered hopping robots.

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/version.hpp"
#include "commands.hpp"

namespace {

// With --json, an error is also one JSON object on stdout, so that a program reading the output
// gets an answer it can parse: {"error": {"exit_code", "message", "file", "line", "key"}}.
void printJsonError(int exit_code, const std::string& message, const std::string& file = {},
                    int line = 0, const std::string& key = {}) {
  nlohmann::ordered_json e;
  e["exit_code"] = exit_code;
  e["message"] = message;
  e["file"] = file.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(file);
  e["line"] = line > 0 ? nlohmann::ordered_json(line) : nlohmann::ordered_json(nullptr);
  e["key"] = key.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(key);
  nlohmann::ordered_json j;
  j["error"] = e;
  std::cout << j.dump(2) << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cliffhop::app;
  // Asked for JSON: read off the arguments, since a parse error leaves the options unset.
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::strcmp(argv[i], "--json") == 0;
  CLI::App app(
      "cliffhop: plan and budget climbs by teams of tethered, rocket-hopping spherical robots on "
      "cliffs of the Moon, Mars and small bodies.\n"
      "Units are SI unless an option says otherwise. Exit codes: 0 done, 2 bad input, "
      "3 infeasible request, 1 internal error.",
      "cliffhop");
  app.set_version_flag("--version", std::string("cliffhop ") + cliffhop::kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  std::vector<std::pair<CLI::App*, Runner>> commands;
  auto add = [&](Runner r) { commands.emplace_back(app.get_subcommands({}).back(), std::move(r)); };
  add(addParamsCommand(app));
  add(addMonteCarloCommand(app));
  add(addHopCommand(app));
  add(addReachCommand(app));
  add(addBudgetCommand(app));
  add(addPlanCommand(app));
  add(addSimulateCommand(app));
  add(addTerrainCommand(app));
  add(addTradeStudyCommand(app));
  add(addReproduceCommand(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cliffhop: " << e.what() << "\n(run with --help for the options)\n";
    if (json) printJsonError(kExitBadInput, e.what());
    return kExitBadInput;
  }

  try {
    for (auto& [sub, run] : commands) {
      if (sub->parsed()) return run();
    }
  } catch (const cliffhop::InputError& e) {
    std::cerr << "cliffhop: error: " << e.what() << "\n";
    if (json) printJsonError(kExitBadInput, e.what(), e.file(), e.line(), e.key());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cliffhop: internal error: " << e.what() << "\n";
    if (json) printJsonError(kExitInternal, std::string("internal error: ") + e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
