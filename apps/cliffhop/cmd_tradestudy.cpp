// `cliffhop tradestudy`: the paper's trade study of the formation size (Sec. IV, eqs. 10-14,
// Figs. 14-15) with its open choices stated and settable, where its optimum moves with them, and
// a second fitness from measured time, propellant and risk of loss (docs/trade-study.md).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "cliffhop/analysis/trade_study.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace cliffhop::app {
namespace {

/// The lists of --robots and --hop-at-once: short ranges, each value once.
constexpr IntListLimits kListLimits{.max_span = 100, .distinct = true};

std::string dashed(std::string_view key) {
  std::string s(key);
  for (char& c : s) {
    if (c == '_') c = '-';
  }
  return "--" + s;
}

/// Adds one command-line option per declared trade-study field (--instrument-range-m, ...),
/// its help the field's doc, unit, range and default; the values given are collected as text
/// and applied by the library, with the checks of a file.
class FieldOptions {
 public:
  FieldOptions(CLI::App& sub, std::map<std::string, std::string>& given,
               std::map<std::string, bool>& flags)
      : sub_(sub), given_(given), flags_(flags) {}

  void number(std::string_view key, double x, const Bounds& b, std::string_view unit,
              std::string_view doc) {
    const std::string u = unit == "-" || unit.empty() ? "" : " [" + std::string(unit) + "]";
    add(key, std::string(doc) + u + ", " + b.describe() + "; default " + formatNumber(x), "NUMBER");
  }
  void integer(std::string_view key, int x, const IntBounds& b, std::string_view doc) {
    add(key, std::string(doc) + ", " + b.describe() + "; default " + std::to_string(x), "INT");
  }
  void flag(std::string_view key, bool x, std::string_view doc) {
    sub_.add_flag(dashed(key), flags_[std::string(key)],
                  std::string(doc) + (x ? " (default on)" : " (default off)"));
  }
  template <class E>
  void choice(std::string_view key, const E& x, std::span<const Choice<E>> names,
              std::string_view doc) {
    std::string value;
    for (const auto& c : names) {
      if (c.value == x) value = std::string(c.name);
    }
    add(key, std::string(doc) + "; default " + value, "NAME");
  }

 private:
  void add(std::string_view key, const std::string& help, const char* type) {
    sub_.add_option(dashed(key), given_[std::string(key)], help)->type_name(type);
  }
  CLI::App& sub_;
  std::map<std::string, std::string>& given_;
  std::map<std::string, bool>& flags_;
};

std::string fmt(double x, int digits = 4) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return formatNumber(x, digits);
}

std::string percent(double lead) { return "+" + formatNumber(100.0 * lead, 3) + " %"; }

std::string bestText(int best, double lead) {
  if (best == 0) return "none";
  return std::to_string(best) + (lead > 0.0 ? " (" + percent(lead) + ")" : " (tie)");
}

std::string atOnce(int n) {
  return n == 1 ? "1 robot hopping at a time" : std::to_string(n) + " robots hopping at once";
}

std::string overlapFormula(analysis::OverlapModel m, int fixed) {
  switch (m) {
    case analysis::OverlapModel::kNone:
      return "M = 0";
    case analysis::OverlapModel::kChain:
      return "M = N - 1";
    case analysis::OverlapModel::kRing:
      return "M = N (1 for N = 2)";
    case analysis::OverlapModel::kLadder:
      return "M = N + floor(N/2) - 2";
    case analysis::OverlapModel::kAllPairs:
      return "M = N(N-1)/2";
    case analysis::OverlapModel::kFixed:
      return "M = " + std::to_string(fixed);
  }
  return "?";
}

nlohmann::ordered_json characteristicsJson(const analysis::Characteristics& c, bool raw) {
  nlohmann::ordered_json j;
  auto num = [](double x) -> nlohmann::ordered_json {
    if (std::isfinite(x)) return x;
    return nullptr;
  };
  j["spines"] = num(c.spines);
  j[raw ? "distance_m" : "distance"] = num(c.distance);
  j[raw ? "time_s" : "time"] = num(c.time);
  j[raw ? "area_m2" : "area"] = num(c.area);
  j["links"] = num(c.links);
  return j;
}

nlohmann::ordered_json sensitivityJson(const std::vector<analysis::SensitivityRow>& rows,
                                       const std::vector<int>& hop) {
  auto arr = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    nlohmann::ordered_json j;
    j["choice"] = r.choice;
    j["value"] = r.value;
    j["is_default"] = r.is_default;
    if (!r.note.empty()) j["note"] = r.note;
    j["best"] = nlohmann::ordered_json::object();
    j["lead"] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < hop.size(); ++k) {
      j["best"][std::to_string(hop[k])] = r.best[k];
      j["lead"][std::to_string(hop[k])] = r.lead[k];
    }
    arr.push_back(std::move(j));
  }
  return arr;
}

void printSensitivity(const std::vector<analysis::SensitivityRow>& rows,
                      const std::vector<int>& hop) {
  std::vector<std::string> header = {"choice", "value"};
  for (int n : hop) header.push_back("best N, " + std::to_string(n) + " at once");
  bool notes = false;
  for (const auto& r : rows) notes = notes || !r.note.empty();
  if (notes) header.emplace_back("note");
  Table t(header);
  for (const auto& r : rows) {
    std::vector<std::string> row = {r.choice,
                                    r.value + (r.is_default && r.value != "-" ? " *" : "")};
    for (std::size_t k = 0; k < hop.size(); ++k) row.push_back(bestText(r.best[k], r.lead[k]));
    if (notes) row.push_back(r.note);
    t.add(std::move(row));
  }
  t.print(std::cout);
  std::cout << "(* the options' own value; in brackets the best's lead over the runner-up)\n";
}

/// Why the measured optimum is where it is, in one or two sentences.
std::string whyMeasured(const analysis::MeasuredStudy& st, const analysis::TradeStudyOptions& o) {
  double lo = 2.0, hi = -1.0;
  int n_lo = 0, n_hi = 0;
  bool flat = true;
  for (const auto& r : st.rows) {
    if (!r.feasible) continue;
    if (r.n_success < 1.0) flat = false;
    if (r.p_loss > hi) {
      hi = r.p_loss;
      n_hi = r.robots;
    }
    if (r.p_loss < lo) {
      lo = r.p_loss;
      n_lo = r.robots;
    }
  }
  if (st.best == 0) return "no formation size is feasible.";
  std::string s;
  if (flat) {
    s = "P(loss) does not discriminate (" + fmt(hi, 3) + " at most, with " +
        std::to_string(o.engaged_spines) +
        " engaged spines), so only time and propellant count; neither falls as N grows, and the "
        "smallest feasible formation wins.";
  } else {
    s = "P(loss) over " + formatNumber(o.mission_height, 4) + " m ranges from " + fmt(hi, 3) +
        " (N = " + std::to_string(n_hi) + ") to " + fmt(lo, 3) + " (N = " + std::to_string(n_lo) +
        "); time and propellant do not fall as N grows; the product peaks at N = " +
        std::to_string(st.best) + ".";
  }
  if (o.coverage_in_measured) s += " Coverage (eq. 13) is a factor too.";
  return s;
}

/// The command line of `cliffhop tradestudy`. The study's own options arrive as text in
/// `given` and `flags`, one entry per declared field, and are applied by the library.
struct TradeStudyCommandOptions {
  CommonOptions common;
  std::string robots{"2-8"};
  std::string hop_at_once{"1,2"};
  std::uint64_t seed{1};
  int threads{0};
  std::string study_file;
  bool no_measured{false};
  bool no_sensitivity{false};
  std::map<std::string, std::string> given;
  std::map<std::string, bool> flags;
};

/// The formation sizes N compared and the counts n of robots hopping at once.
struct StudySizes {
  std::vector<int> robots;
  std::vector<int> hop;
};

StudySizes sizesFrom(const TradeStudyCommandOptions& o) {
  StudySizes s;
  s.robots = parseIntList(o.robots, "--robots", kListLimits);
  for (int r : s.robots) {
    if (r < 2 || r > 8) {
      throw InputError("must be in 2-8, got " + std::to_string(r), "--robots");
    }
  }
  if (s.robots.size() < 2) {
    throw InputError("must name at least two formation sizes to compare, got '" + o.robots + "'",
                     "--robots");
  }
  s.hop = parseIntList(o.hop_at_once, "--hop-at-once", kListLimits);
  for (int n : s.hop) {
    if (n < 1 || n > 7) {
      throw InputError("must be in 1-7 (someone must stay anchored), got " + std::to_string(n),
                       "--hop-at-once");
    }
  }
  if (o.threads < 0) {
    throw InputError("must be >= 0, got " + std::to_string(o.threads), "--threads");
  }
  return s;
}

/// The study's options: the defaults, then the --study file, then the flags given; a bad value
/// from the command line is named by its flag.
analysis::TradeStudyOptions studyOptionsFrom(const TradeStudyCommandOptions& o,
                                             const CLI::App& sub) {
  analysis::TradeStudyOptions opts;
  if (!o.study_file.empty()) opts = analysis::loadTradeStudyOptions(o.study_file, opts);
  std::vector<std::pair<std::string, std::string>> settings;
  for (const auto& [key, value] : o.given) {
    if (sub.count(dashed(key)) > 0) settings.emplace_back(key, value);
  }
  for (const auto& [key, on] : o.flags) {
    if (on) settings.emplace_back(key, "true");
  }
  try {
    analysis::applyTradeStudySettings(opts, settings, "command line");
  } catch (const InputError& e) {
    throw InputError(e.detail(), e.key().empty() ? std::string() : dashed(e.key()));
  }
  opts.seed = o.seed;
  opts.threads = o.threads;
  return opts;
}

/// What the study computes; the sensitivities and the paper check are left empty under
/// --no-sensitivity, the measured parts under --no-measured.
struct StudyResults {
  std::vector<analysis::FormulaStudy> formula;  ///< per hop-at-once
  std::vector<analysis::SensitivityRow> formula_sensitivity;
  std::optional<analysis::PaperCheck> paper;
  std::vector<std::vector<analysis::ClimbMeasurement>> climbs;  ///< per hop-at-once, per N
  std::vector<analysis::MeasuredStudy> measured;                ///< per hop-at-once
  std::vector<analysis::SensitivityRow> measured_sensitivity;
};

void runFormula(const planner::Scenario& scenario, const analysis::TradeStudyOptions& opts,
                const StudySizes& sizes, bool sensitivity, Progress& progress, StudyResults& out) {
  for (int n : sizes.hop) {
    progress.step("formula, " + std::to_string(n) + " at once");
    out.formula.push_back(analysis::runFormulaStudy(scenario, opts, sizes.robots, n));
  }
  if (sensitivity) {
    progress.step("how the formula optimum moves");
    out.formula_sensitivity = analysis::formulaSensitivity(scenario, opts, sizes.robots, sizes.hop);
    progress.step("the paper check");
    out.paper = analysis::paperCheck(scenario, opts);
  }
}

void runMeasured(const planner::Scenario& scenario, const analysis::TradeStudyOptions& opts,
                 const StudySizes& sizes, bool sensitivity, Progress& progress, StudyResults& out) {
  const std::vector<int>& robots = sizes.robots;
  const std::vector<int>& hop = sizes.hop;
  const int total = static_cast<int>(robots.size() * hop.size());
  int base = 0;
  for (int n : hop) {
    const auto per_n = static_cast<double>(robots.size());
    out.climbs.push_back(
        analysis::measureClimbs(scenario, opts, robots, n, [&](double f, const std::string&) {
          const int done = static_cast<int>(std::lround(f * per_n));
          progress.step(
              std::string(opts.climb == analysis::ClimbSource::kPlan ? "planning" : "budgeting") +
              " " + std::to_string(base + done) + " of " + std::to_string(total) + " climbs");
        }));
    base += static_cast<int>(robots.size());
  }
  progress.step("Monte Carlo of P(fall)");
  const int max_failing = *std::max_element(hop.begin(), hop.end());
  const int spines[] = {opts.engaged_spines};
  const analysis::FallTable falls =
      analysis::fallTable(scenario, opts, opts.load_model, robots, spines, max_failing);
  for (std::size_t k = 0; k < hop.size(); ++k) {
    out.measured.push_back(analysis::scoreMeasured(opts, out.climbs[k], hop[k], falls));
  }
  if (sensitivity) {
    progress.step("how the measured optimum moves");
    out.measured_sensitivity =
        analysis::measuredSensitivity(scenario, opts, robots, hop, out.climbs);
  }
}

// ---- JSON -----------------------------------------------------------------------------------

nlohmann::ordered_json formulaStudyJson(const analysis::FormulaStudy& st) {
  nlohmann::ordered_json js;
  js["hop_at_once"] = st.hop_at_once;
  js["rows"] = nlohmann::ordered_json::array();
  for (const auto& r : st.rows) {
    nlohmann::ordered_json jr;
    jr["robots"] = r.robots;
    jr["feasible"] = r.feasible;
    if (!r.feasible) jr["reason"] = r.reason;
    jr["overlaps"] = r.overlaps;
    jr["raw"] = characteristicsJson(r.raw, true);
    jr["normalised"] = characteristicsJson(r.normalised, false);
    jr["fitness"] = r.fitness;
    js["rows"].push_back(std::move(jr));
  }
  js["best_robots"] = st.best;
  js["ties"] = st.ties;
  js["lead"] = st.lead;
  return js;
}

nlohmann::ordered_json paperCheckJson(const analysis::PaperCheck& paper) {
  return {{"combinations", paper.combinations},
          {"matching", paper.matching},
          {"best_one_at_a_time", paper.best_one},
          {"best_two_at_once", paper.best_two},
          {"reproduces_paper", paper.best_one == 4 && paper.best_two == 6}};
}

nlohmann::ordered_json measuredRowJson(const analysis::MeasuredRow& r,
                                       const analysis::ClimbMeasurement& c,
                                       const analysis::TradeStudyOptions& opts) {
  nlohmann::ordered_json jr;
  jr["robots"] = r.robots;
  jr["feasible"] = r.feasible;
  if (!r.feasible) {
    jr["reason"] = r.reason;
  } else {
    jr["round_time_s"] = c.round_time;
    jr["round_propellant_kg"] = c.round_propellant;
    jr["time_s"] = r.time;
    jr["propellant_kg"] = r.propellant;
    jr["hop_events"] = r.hop_events;
    jr["p_fall"] = r.p_fall;
    jr["p_event"] = r.p_event;
    jr["p_loss"] = r.p_loss;
    jr["coverage_m2"] = r.coverage;
    jr["normalised"] = {{"time", r.n_time},
                        {"propellant", r.n_propellant},
                        {"success", r.n_success},
                        {"coverage", r.n_coverage}};
    if (opts.climb == analysis::ClimbSource::kPlan) {
      jr["worst_contingency_margin"] = c.worst_contingency;
      jr["wall_time_s"] = c.solve_seconds;
    }
  }
  jr["fitness"] = r.fitness;
  return jr;
}

nlohmann::ordered_json measuredStudyJson(const analysis::MeasuredStudy& st,
                                         const std::vector<analysis::ClimbMeasurement>& climbs,
                                         const analysis::TradeStudyOptions& opts) {
  nlohmann::ordered_json js;
  js["hop_at_once"] = st.hop_at_once;
  js["rows"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < st.rows.size(); ++i) {
    js["rows"].push_back(measuredRowJson(st.rows[i], climbs[i], opts));
  }
  js["best_robots"] = st.best;
  js["ties"] = st.ties;
  js["lead"] = st.lead;
  js["why"] = whyMeasured(st, opts);
  return js;
}

void printStudyJson(const planner::Scenario& scenario, const StudySizes& sizes,
                    const analysis::TradeStudyOptions& opts, const StudyResults& res,
                    const TradeStudyCommandOptions& o) {
  nlohmann::ordered_json j;
  j["scenario"] = scenario.name;
  j["body"] = scenario.body.name;
  j["surface_gravity_m_s2"] = scenario.body.surface_gravity;
  j["robot_mass_kg"] = scenario.robot.mass;
  j["propellant_per_robot_kg"] = scenario.robot.propellant;
  j["spine_capacity_n"] = scenario.microspines.capacity_mean;
  j["robots"] = sizes.robots;
  j["hop_at_once"] = sizes.hop;
  j["seed"] = opts.seed;
  j["options"] = analysis::toJson(opts);
  j["formula"] = nlohmann::ordered_json::array();
  for (const auto& st : res.formula) j["formula"].push_back(formulaStudyJson(st));
  if (!o.no_sensitivity) {
    j["formula_sensitivity"] = sensitivityJson(res.formula_sensitivity, sizes.hop);
    j["paper_check"] = paperCheckJson(*res.paper);
  }
  if (!o.no_measured) {
    j["measured"] = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < res.measured.size(); ++k) {
      j["measured"].push_back(measuredStudyJson(res.measured[k], res.climbs[k], opts));
    }
    if (!o.no_sensitivity) {
      j["measured_sensitivity"] = sensitivityJson(res.measured_sensitivity, sizes.hop);
    }
  }
  printJson(j);
}

// ---- tables ---------------------------------------------------------------------------------

void printChoices(const planner::Scenario& scenario, const analysis::TradeStudyOptions& opts) {
  std::cout << "Trade study of the formation size (paper Sec. IV, eqs. 10-14, Figs. 14-15): "
            << scenario.name << ", " << scenario.body.name
            << " (g = " << formatNumber(scenario.body.surface_gravity) << " m/s^2), robots of "
            << formatNumber(scenario.robot.mass) << " kg with "
            << formatNumber(scenario.robot.propellant) << " kg of propellant, spines of "
            << formatNumber(scenario.microspines.capacity_mean) << " N\n";
  std::cout << "Choices: normalisation "
            << choiceName(analysis::kNormalisationNames, opts.normalisation) << ", spines "
            << choiceName(analysis::kSpineCountSourceNames, opts.spines) << ", range_over "
            << choiceName(analysis::kNormalisationRangeNames, opts.range_over) << ", overlaps "
            << choiceName(analysis::kOverlapModelNames, opts.overlaps) << " ("
            << overlapFormula(opts.overlaps, opts.overlap_count)
            << "), r = " << formatNumber(opts.instrument_range)
            << " m, D = " << formatNumber(opts.separation)
            << " m, d = " << formatNumber(opts.hop_rise) << " m, accounting "
            << choiceName(analysis::kAccountingNames, opts.accounting) << "\n";
}

void printFormulaStudy(const analysis::FormulaStudy& st) {
  std::cout << "\n== Formula fitness, " << atOnce(st.hop_at_once)
            << (st.hop_at_once == 1   ? " (Fig. 14)"
                : st.hop_at_once == 2 ? " (Fig. 15)"
                                      : "")
            << "\n";
  Table t({"N", "spines", "dist [m]", "time [s]", "area [m^2]", "links", "S'", "D'", "T'", "A'",
           "L'", "fitness", "note"});
  for (const auto& r : st.rows) {
    t.add({std::to_string(r.robots), fmt(r.raw.spines), fmt(r.raw.distance), fmt(r.raw.time),
           fmt(r.raw.area), fmt(r.raw.links, 3), fmt(r.normalised.spines, 3),
           fmt(r.normalised.distance, 3), fmt(r.normalised.time, 3), fmt(r.normalised.area, 3),
           fmt(r.normalised.links, 3), fmt(r.fitness, 3), r.feasible ? "" : r.reason});
  }
  t.print(std::cout);
  std::cout << "best: N = " << bestText(st.best, st.lead);
  if (st.ties.size() > 1) {
    std::cout << ", tied:";
    for (int n : st.ties) std::cout << " " << n;
  }
  std::cout << "\n";
}

void printPaperCheck(const analysis::PaperCheck& paper, const analysis::TradeStudyOptions& opts) {
  std::cout << "\n== The paper's optima (N = 4 one at a time, N = 6 two at once), N = 2-8\n"
            << "With these options: N = " << paper.best_one << " and N = " << paper.best_two
            << (paper.best_one == 4 && paper.best_two == 6 ? " (the paper's)"
                                                           : " (not the paper's)")
            << ".\n"
            << paper.matching.size() << " of " << paper.combinations
            << " combinations of normalisation x spines x range_over x overlaps give both "
            << "(at r = " << formatNumber(opts.instrument_range)
            << " m, D = " << formatNumber(opts.separation) << " m):\n";
  for (const auto& m : paper.matching) std::cout << "  " << m << "\n";
}

/// The cells of one row of a measured table of \p columns columns.
std::vector<std::string> measuredRow(const analysis::MeasuredRow& r, int hop_at_once,
                                     const analysis::TradeStudyOptions& opts, std::size_t columns) {
  std::vector<std::string> row = {std::to_string(r.robots)};
  if (!r.feasible) {
    for (std::size_t c = 1; c + 2 < columns; ++c) row.emplace_back("-");
    row.emplace_back("0");
    row.push_back(r.reason);
    return row;
  }
  row.insert(row.end(), {fmt(r.time), fmt(r.propellant), std::to_string(r.hop_events)});
  for (int f = 0; f < hop_at_once; ++f) {
    const auto i = static_cast<std::size_t>(f);
    row.push_back(i < r.p_fall.size() && std::isfinite(r.p_fall[i]) ? fmt(r.p_fall[i], 3) : "-");
  }
  row.insert(row.end(),
             {fmt(r.p_loss, 3), fmt(r.n_time, 3), fmt(r.n_propellant, 3), fmt(r.n_success, 3)});
  if (opts.coverage_in_measured) row.push_back(fmt(r.n_coverage, 3));
  row.push_back(fmt(r.fitness, 3));
  row.emplace_back("");
  return row;
}

void printMeasuredStudy(const analysis::MeasuredStudy& st,
                        const analysis::TradeStudyOptions& opts) {
  std::cout << "\n== Measured fitness, " << atOnce(st.hop_at_once) << ": time and "
            << "propellant from the "
            << (opts.climb == analysis::ClimbSource::kPlan
                    ? "fixed-gait planner (" + std::to_string(opts.plan_rounds) +
                          " rounds on a flat wall)"
                    : std::string("budget"))
            << ", scaled to " << formatNumber(opts.mission_height, 4)
            << " m; P(loss) from the Monte Carlo ("
            << choiceName(analysis::kTradeLoadModelNames, opts.load_model) << ", "
            << opts.engaged_spines << " spines, grip miss " << formatNumber(opts.grip_miss)
            << ")\n";
  std::vector<std::string> header = {"N", "time [s]", "propellant [kg]", "hop events"};
  for (int f = 1; f <= st.hop_at_once; ++f) {
    header.push_back("P(fall|" + std::to_string(f) + " miss)");
  }
  for (const char* h : {"P(loss)", "T'", "P'", "success'"}) header.emplace_back(h);
  if (opts.coverage_in_measured) header.emplace_back("A'");
  header.emplace_back("fitness");
  header.emplace_back("note");
  Table t(header);
  for (const auto& r : st.rows) t.add(measuredRow(r, st.hop_at_once, opts, header.size()));
  t.print(std::cout, 90);
  std::cout << "best: N = " << bestText(st.best, st.lead) << ". " << whyMeasured(st, opts) << "\n";
}

void printStudyTables(const planner::Scenario& scenario, const StudySizes& sizes,
                      const analysis::TradeStudyOptions& opts, const StudyResults& res,
                      const TradeStudyCommandOptions& o) {
  printChoices(scenario, opts);
  for (const auto& st : res.formula) printFormulaStudy(st);
  std::cout << "(X' is X normalised to [0, 1], 1 the fittest; fitness = S' D' T' A' L')\n";
  if (!o.no_sensitivity) {
    std::cout << "\n== How the formula optimum moves (each line changes one choice)\n";
    printSensitivity(res.formula_sensitivity, sizes.hop);
    printPaperCheck(*res.paper, opts);
  }
  if (!o.no_measured) {
    for (const auto& st : res.measured) printMeasuredStudy(st, opts);
    if (!o.no_sensitivity) {
      std::cout << "\n== How the measured optimum moves (each line changes one choice; the "
                   "climbs are reused)\n";
      printSensitivity(res.measured_sensitivity, sizes.hop);
    }
  }
}

int runTradeStudy(const TradeStudyCommandOptions& o, const CLI::App& sub) {
  const planner::Scenario scenario = resolveScenario(o.common);
  const StudySizes sizes = sizesFrom(o);
  const analysis::TradeStudyOptions opts = studyOptionsFrom(o, sub);

  // Lives until the report is printed: on a terminal it ends its line only then.
  Progress progress("tradestudy");
  StudyResults res;
  runFormula(scenario, opts, sizes, !o.no_sensitivity, progress, res);
  if (!o.no_measured) runMeasured(scenario, opts, sizes, !o.no_sensitivity, progress, res);

  if (o.common.json) {
    printStudyJson(scenario, sizes, opts, res, o);
  } else {
    printStudyTables(scenario, sizes, opts, res, o);
  }
  return int{kExitOk};
}

}  // namespace

Runner addTradeStudyCommand(CLI::App& app) {
  auto o = std::make_shared<TradeStudyCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "tradestudy",
      "The paper's trade study of the formation size N (Sec. IV, eqs. 10-14, Figs. 14-15). For "
      "each N: spines each anchor needs (eq. 10, N m g / (c (N - n))), distance on 1 kg of "
      "propellant (eq. 11) and its time (eq. 12, ceil(N/n) groups take turns), area coverage "
      "(eq. 13, N pi r^2 - M lens(r, D)) and communication links (eq. 14, N(N-1)/2); each "
      "normalised to [0, 1] (1 the fittest) and multiplied. The paper does not say how it "
      "normalises, what M, r and D are, nor whether spines are whole: each is an option below, "
      "and a table shows where the optimum moves as each changes, and which combinations give "
      "the paper's N = 4 (one hop at a time) and N = 6 (two). Then a measured fitness: time "
      "and the formation's propellant from the fixed-gait planner (or the budget), scaled to "
      "--mission-height-m, and the probability of losing the formation on that climb from the "
      "Monte Carlo (P(fall | k of the hoppers miss) at --engaged-spines, each hopper missing "
      "with --grip-miss). Options can also come from a YAML file (--study) with the same keys "
      "(underscores for dashes); command-line values win.");
  addCommonOptions(*sub, o->common);
  sub->add_option("--robots", o->robots,
                  "formation sizes N compared, each 2-8: a range 2-8 or a list 2,4,6")
      ->capture_default_str();
  sub->add_option("--hop-at-once", o->hop_at_once,
                  "robots hopping at once n, 1-7: one study each (Fig. 14: 1, Fig. 15: 2); a "
                  "system with N <= n has no anchor and is infeasible")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "seed of the Monte Carlo")->capture_default_str();
  sub->add_option("--threads", o->threads, "Monte Carlo threads, 0 for all cores")
      ->capture_default_str();
  sub->add_option("--study", o->study_file,
                  "YAML file of trade-study options (keys as below, with underscores: "
                  "instrument_range_m: 2)");
  sub->add_flag("--no-measured", o->no_measured,
                "skip the measured fitness (no planning, no Monte Carlo of P(loss))");
  sub->add_flag("--no-sensitivity", o->no_sensitivity,
                "skip the tables of how the optima move and the paper check");
  {
    const analysis::TradeStudyOptions defaults;
    FieldOptions adder(*sub, o->given, o->flags);
    analysis::TradeStudyOptions::describe(defaults, adder);
  }
  return [o, sub]() { return runTradeStudy(*o, *sub); };
}

}  // namespace cliffhop::app
