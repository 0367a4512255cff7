#include "cli.hpp"

#include <algorithm>
#include <charconv>
#include <iostream>
#include <set>
#include <string_view>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/dynamics/body.hpp"
#include "cliffhop/planner/scenario_io.hpp"

namespace cliffhop::app {

void addCommonOptions(CLI::App& sub, CommonOptions& opts, bool with_scenario) {
  if (with_scenario) {
    sub.add_option("--scenario", opts.scenario_file,
                   "scenario file (YAML) naming any parameters to change from the defaults; "
                   "see `cliffhop params --yaml` for every key with its unit");
  }
  sub.add_flag("--json", opts.json, "print one JSON object on stdout instead of a table");
}

planner::Scenario resolveScenario(const CommonOptions& opts) {
  if (opts.scenario_file.empty()) return planner::defaultScenario();
  return planner::loadScenario(opts.scenario_file);
}

void addRobotOverrides(CLI::App& sub, RobotOverrides& o) {
  sub.add_option("--body", o.body,
                 "celestial body: " + dynamics::knownBodyNames() + " (default: the scenario's)");
  sub.add_option("--thrust-max", o.thrust_max, "largest thrust of the engine [N]");
  sub.add_option("--isp", o.isp, "specific impulse of the engine [s]");
  sub.add_option("--mass", o.mass, "robot mass at take-off, propellant included [kg]");
}

void checkOption(const char* option, double value, const Bounds& bounds, const char* unit) {
  if (!bounds.contains(value)) {
    throw InputError("must be " + bounds.describe() + " " + unit + ", got " + formatNumber(value),
                     option);
  }
}

void applyRobotOverrides(const RobotOverrides& o, planner::Scenario& s) {
  if (!o.body.empty()) {
    auto b = dynamics::findBody(o.body);
    if (!b) {
      throw InputError(
          "names no known body: '" + o.body + "' (known: " + dynamics::knownBodyNames() + ")",
          "--body");
    }
    s.body = *b;
  }
  if (o.thrust_max) {
    checkOption("--thrust-max", *o.thrust_max, Bounds::positive(), "N");
    s.robot.thruster.thrust_max = *o.thrust_max;
  }
  if (o.isp) {
    checkOption("--isp", *o.isp, Bounds::positive(), "s");
    s.robot.thruster.isp = *o.isp;
  }
  if (o.mass) {
    checkOption("--mass", *o.mass, Bounds::positive(), "kg");
    s.robot.mass = *o.mass;
  }
  try {
    s.robot.validate();
  } catch (const InputError& e) {
    throw InputError(e.detail() + " (after --mass/--thrust-max/--isp)", "robot." + e.key());
  }
}

void Table::print(std::ostream& out, std::size_t max_last) const {
  std::vector<std::size_t> width(header_.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
      width[c] = std::max(width[c], row[c].size());
    }
  };
  measure(header_);
  for (const auto& r : rows_) measure(r);
  if (max_last > 0 && !width.empty()) width.back() = std::min(width.back(), max_last);
  auto emit = [&](const std::vector<std::string>& row) {
    std::string line;
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
      std::string cell = row[c];
      const bool last = c + 1 == width.size();
      if (last && max_last > 0 && cell.size() > max_last)
        cell = cell.substr(0, max_last - 3) + "...";
      if (!last) cell.resize(std::max(cell.size(), width[c]), ' ');
      line += cell;
      if (!last) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
  };
  emit(header_);
  std::vector<std::string> rule;
  rule.reserve(width.size());
  for (std::size_t w : width) rule.emplace_back(w, '-');
  emit(rule);
  for (const auto& r : rows_) emit(r);
}

void printJson(const nlohmann::ordered_json& j) { std::cout << j.dump(2) << '\n'; }

std::vector<int> parseIntList(const std::string& text, const std::string& option,
                              const IntListLimits& limits) {
  const std::string expect = "must be a range a-b or a list a,b,c of whole numbers, got '";
  const auto number = [&](std::string_view item) {
    int v = 0;
    const char* end = item.data() + item.size();
    auto [ptr, ec] = std::from_chars(item.data(), end, v);
    if (item.empty() || ec != std::errc{} || ptr != end) {
      throw InputError(expect + text + "'", option);
    }
    return v;
  };
  std::vector<int> out;
  if (text.empty()) throw InputError(expect + "'", option);
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item(text.data() + start, comma - start);
    const std::size_t dash = item.find('-', 1);  // a leading '-' is a sign, left to the checks
    if (dash == std::string_view::npos) {
      out.push_back(number(item));
    } else {
      const int a = number(item.substr(0, dash));
      const int b = number(item.substr(dash + 1));
      if (a > b) {
        throw InputError("range '" + std::string(item) + "' runs backwards (write " +
                             std::to_string(b) + "-" + std::to_string(a) + ")",
                         option);
      }
      if (std::int64_t{b} - std::int64_t{a} > limits.max_span) {
        throw InputError("range '" + std::string(item) + "' is too long", option);
      }
      for (int v = a; v <= b; ++v) out.push_back(v);
    }
    if (out.size() > limits.max_values) throw InputError("names too many values", option);
    start = comma + 1;
  }
  if (limits.distinct) {
    std::set<int> seen;
    for (int v : out) {
      if (!seen.insert(v).second) {
        throw InputError("names " + std::to_string(v) + " twice, got '" + text + "'", option);
      }
    }
  }
  return out;
}

}  // namespace cliffhop::app
