#pragma once
// Shared pieces of the cliffhop subcommands: exit codes, the --scenario and --json options,
// tables for people and JSON for scripts.

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cliffhop/core/fields.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::app {

/// Exit codes of the command (documented in docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,          ///< done
  kExitInternal = 1,    ///< a bug: an unexpected exception
  kExitBadInput = 2,    ///< bad options, a bad scenario or data file
  kExitInfeasible = 3,  ///< the request is valid but cannot be met (no route, no hop)
};

/// Options every parameterised subcommand shares.
struct CommonOptions {
  std::string scenario_file;  ///< --scenario, empty for the built-in default
  bool json{false};           ///< --json: one JSON object on stdout
};

/// Add --scenario and --json to \p sub.
void addCommonOptions(CLI::App& sub, CommonOptions& opts, bool with_scenario = true);

/// The scenario named by --scenario, or the built-in default. Throws InputError.
[[nodiscard]] planner::Scenario resolveScenario(const CommonOptions& opts);

/// Options that override the scenario's body and robot for one run.
struct RobotOverrides {
  std::string body;                  ///< --body NAME
  std::optional<double> thrust_max;  ///< --thrust-max [N]
  std::optional<double> isp;         ///< --isp [s]
  std::optional<double> mass;        ///< --mass [kg]
};

/// Add --body, --thrust-max, --isp and --mass to \p sub.
void addRobotOverrides(CLI::App& sub, RobotOverrides& o);

/// Apply \p o to \p s and check the result; throws InputError naming the option.
void applyRobotOverrides(const RobotOverrides& o, planner::Scenario& s);

/// A number given on the command line: finite and within \p bounds, else InputError naming
/// the option (e.g. "--rise").
void checkOption(const char* option, double value, const Bounds& bounds, const char* unit);

/// What a list of whole numbers on the command line may name.
struct IntListLimits {
  std::int64_t max_span{100000};  ///< largest b - a of a range a-b
  std::size_t max_values{std::numeric_limits<std::size_t>::max()};  ///< most values in all
  bool distinct{false};                                             ///< refuse a value named twice
};

/// "2-6", "1,3,5" or a mix ("1-3,8") as the list of whole numbers it names, in order (a leading
/// '-' of an item is a sign). Throws InputError naming \p option and quoting \p text for a
/// malformed item, a range that runs backwards or is too long, too many values, or (when
/// \p limits asks for distinct values) a value named twice.
[[nodiscard]] std::vector<int> parseIntList(const std::string& text, const std::string& option,
                                            const IntListLimits& limits = {});

/// A table for people: left-aligned text columns, right-aligned numbers.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  /// Print with columns padded to their widest cell; \p max_last truncates the last column.
  void print(std::ostream& out, std::size_t max_last = 0) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// Print \p j on stdout as the one JSON object of a --json run.
void printJson(const nlohmann::ordered_json& j);

}  // namespace cliffhop::app
