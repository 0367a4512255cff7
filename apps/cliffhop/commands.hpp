#pragma once
// Registration of the subcommands. Each adds itself to the app and returns the function that
// runs it once the command line is parsed; the function returns the exit code.

#include <functional>

#include <CLI/CLI.hpp>

namespace cliffhop::app {

using Runner = std::function<int()>;

/// `cliffhop params`: the resolved parameters of a run.
Runner addParamsCommand(CLI::App& app);

/// `cliffhop montecarlo`: probability of formation failure and critical spine counts.
Runner addMonteCarloCommand(CLI::App& app);

/// `cliffhop hop`: one optimised hop, cross-checked and replayed in 6-DOF.
Runner addHopCommand(CLI::App& app);

/// `cliffhop reach`: how high one hop on a given propellant climbs (Fig. 4).
Runner addReachCommand(CLI::App& app);

/// `cliffhop budget`: how far and how long a fixed gait climbs on its propellant.
Runner addBudgetCommand(CLI::App& app);

/// `cliffhop terrain generate | import | info`: cliffs in OctoMap with rated grip sites.
Runner addTerrainCommand(CLI::App& app);

/// `cliffhop plan`: plan a climb, every hop optimised and every stance checked.
Runner addPlanCommand(CLI::App& app);

/// `cliffhop simulate`: the whole climb of a plan in 6-DOF, with grips that fail on demand.
Runner addSimulateCommand(CLI::App& app);

/// `cliffhop tradestudy`: the formation-size trade study (eqs. 10-14, Figs. 14-15) and a
/// measured fitness.
Runner addTradeStudyCommand(CLI::App& app);

/// `cliffhop reproduce`: every result of the paper recomputed, as a report page and CSVs.
Runner addReproduceCommand(CLI::App& app);

}  // namespace cliffhop::app
