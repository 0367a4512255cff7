#pragma once
/// \file scenario_io.hpp
/// Reading and writing scenarios. Files are YAML (JSON, being YAML, reads too). Every value is
/// checked as it is read: its type, its physical range (NaN and infinities never pass), and
/// every key against the known ones, so a typo such as `mass_kgg` is an error, not a silent
/// default. Errors are InputError naming the file, the line and the dotted key.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::planner {

/// Read and resolve the scenario in \p path; unnamed parameters keep their defaults.
[[nodiscard]] Scenario loadScenario(const std::filesystem::path& path);

/// Read and resolve a scenario from YAML text; \p source names it in error messages.
[[nodiscard]] Scenario parseScenario(std::string_view yaml, const std::string& source = "<text>");

/// The resolved scenario as JSON, every parameter present; reading it back gives it again.
[[nodiscard]] nlohmann::ordered_json toJson(const Scenario& scenario);

/// The resolved scenario as a commented YAML scenario file.
[[nodiscard]] std::string toYaml(const Scenario& scenario);

/// One line of the parameter table.
struct ParameterRow {
  std::string key;    ///< dotted key, e.g. "robot.mass_kg"
  std::string value;  ///< value as it would be written in a file
  std::string unit;   ///< unit of the value ("-" for none)
  std::string doc;    ///< what the parameter is
  /// The values a file may give: "> 0", "in [0, 1]", "one of: a, b", "true or false", or "-"
  /// where the field declares no range (text, point and index lists).
  std::string allowed;
};

/// Every parameter of \p scenario in file order.
[[nodiscard]] std::vector<ParameterRow> parameterTable(const Scenario& scenario);

}  // namespace cliffhop::planner
