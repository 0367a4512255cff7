#pragma once
// `cliffhop reproduce`: every result of the paper recomputed by the library's models — the
// hops (Figs. 3-4), the spine physics (eqs. 2-4, Fig. 8), the climb with and without a slip
// (Figs. 9-11), the Monte Carlo of formation failure (Figs. 12-13), the trade study
// (Figs. 14-15) and the headline budget — as figures (tables of numbers, one CSV each) and one
// comparison table: the paper's value, ours, the difference and why they differ.
//
// Nothing here is a model: every number comes from dynamics/, terrain/ and planner/, called as
// the other subcommands call them (docs/reproduction.md lists which call makes which figure).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cliffhop/core/progress.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::app {

/// One table of numbers of a figure: written as DIR/<file> (CSV, header row, SI units in the
/// column names) and embedded in the page for its charts.
struct Dataset {
  std::string name;                  ///< key of the dataset in the page's data
  std::string file;                  ///< CSV file name, e.g. "fig12.csv"
  std::vector<std::string> columns;  ///< column names with units ("t_s", "z_m")
  /// Rows of cells, each a number, a string, a bool or null (a value that does not exist).
  std::vector<nlohmann::ordered_json> rows;
};

/// One figure (or equation) of the paper as we reproduce it.
struct Figure {
  std::string id;        ///< "fig03", "eq02", ...: the page's section and the chart builder
  std::string label;     ///< "Fig. 3", "Eq. 2"
  std::string title;     ///< one line
  std::string paper;     ///< what the paper shows (its caption, summarised)
  std::string method;    ///< how we compute it (which library calls)
  std::string findings;  ///< what our numbers say, in a sentence or two (from the numbers)
  std::vector<Dataset> data;
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();  ///< figure-specific values
};

/// One row of the comparison table.
struct Comparison {
  std::string figure;      ///< "Fig. 12", "Sec. V", ...
  std::string quantity;    ///< what is compared
  std::string paper;       ///< the paper's value, as it states it
  std::string ours;        ///< ours, from the model
  std::string difference;  ///< ours - paper (and in %), or in words
  std::string why;         ///< why they differ (or why they agree)
};

/// Everything the report holds.
struct Reproduction {
  std::vector<Figure> figures;
  std::vector<Comparison> table;
  nlohmann::ordered_json meta = nlohmann::ordered_json::object();
};

/// Called before each step: step (1-based), steps in all, what it does ("Fig. 12: Monte Carlo").

/// How much to compute.
struct ReproduceOptions {
  bool quick{false};       ///< smaller Monte Carlo and grip ratings, no 254 m plan (tests)
  std::uint64_t seed{1};   ///< seed of the Monte Carlo, the rock's phases, the grip rating
  int threads{0};          ///< Monte Carlo threads, 0 for all
  std::int64_t trials{0};  ///< Monte Carlo trials per row; 0: 100000 (2000 with quick)
  ProgressFn progress{};   ///< told as each step starts, with its name
};

/// Names of the steps \ref reproduce runs, in order (for --help and the progress lines).
[[nodiscard]] std::vector<std::string> reproductionSteps(bool quick);

/// Run every step for \p scenario (the paper's: the built-in default). Throws InputError for
/// a scenario the paper's figures cannot be made for (one that is not 4 robots).
[[nodiscard]] Reproduction reproduce(const planner::Scenario& scenario,
                                     const ReproduceOptions& options);

/// \p d as CSV: the header row, then one line per row (numbers in shortest round-trip form,
/// null as an empty cell, strings quoted when they hold a comma, a quote or a newline).
[[nodiscard]] std::string datasetCsv(const Dataset& d);

/// The page's data: every figure (datasets column by column), the table and \p r.meta.
[[nodiscard]] nlohmann::ordered_json reportJson(const Reproduction& r);

}  // namespace cliffhop::app
