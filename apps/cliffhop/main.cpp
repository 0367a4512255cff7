// The `cliffhop` command: plan and budget climbs of tethered hopping robots.

#include <exception>
#include <iostream>

#include "cli.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/version.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace cliffhop::app;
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
    return kExitBadInput;
  }

  try {
    for (auto& [sub, run] : commands) {
      if (sub->parsed()) return run();
    }
  } catch (const cliffhop::InputError& e) {
    std::cerr << "cliffhop: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cliffhop: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
