// `cliffhop reproduce`: every result of the paper recomputed by the library's models, written
// as one self-contained report page (Vega-Lite charts) with a CSV of every figure beside it.

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "commands.hpp"
#include "reproduce.hpp"
#include "web_page.hpp"

namespace cliffhop::app {
namespace {

namespace fs = std::filesystem;

/// The output directory: created when missing (its parent must exist), and writable.
void prepareOutDir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InputError("is not a directory", "--out", dir.string());
  }
  if (!fs::exists(dir, ec)) {
    const fs::path parent = fs::absolute(dir).parent_path();
    if (!fs::is_directory(parent, ec)) {
      throw InputError("cannot be created: directory '" + parent.string() + "' does not exist",
                       "--out", dir.string());
    }
    fs::create_directory(dir, ec);
    if (ec) throw InputError("cannot be created: " + ec.message(), "--out", dir.string());
  }
  if (access(dir.c_str(), W_OK) != 0) {
    throw InputError("is not writable", "--out", dir.string());
  }
}

/// Every figure's CSV and the comparison table's, written into \p dir; their names.
nlohmann::ordered_json writeCsvFiles(const fs::path& dir, const Reproduction& r) {
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const Figure& f : r.figures) {
    for (const Dataset& d : f.data) {
      writeTextFileAtomically(dir / d.file, datasetCsv(d));
      files.push_back(d.file);
    }
  }
  {
    Dataset t;
    t.file = "table.csv";
    t.columns = {"figure", "quantity", "paper", "ours", "difference", "why"};
    for (const Comparison& c : r.table) {
      t.rows.push_back({c.figure, c.quantity, c.paper, c.ours, c.difference, c.why});
    }
    writeTextFileAtomically(dir / t.file, datasetCsv(t));
    files.push_back(t.file);
  }
  return files;
}

/// The `--json` summary: where the report is, each figure's CSVs and findings, the table.
void printReproduceJson(const Reproduction& r, const fs::path& dir,
                        const nlohmann::ordered_json& files, const nlohmann::ordered_json& table,
                        bool quick, std::uint64_t seed, double seconds) {
  nlohmann::ordered_json j;
  j["out_dir"] = dir.string();
  j["index_html"] = (dir / "index.html").string();
  j["quick"] = quick;
  j["seed"] = seed;
  j["figures"] = nlohmann::ordered_json::array();
  for (const Figure& f : r.figures) {
    nlohmann::ordered_json jf;
    jf["id"] = f.id;
    jf["label"] = f.label;
    jf["title"] = f.title;
    jf["csv"] = nlohmann::ordered_json::array();
    for (const Dataset& d : f.data) jf["csv"].push_back(d.file);
    jf["findings"] = f.findings;
    j["figures"].push_back(std::move(jf));
  }
  j["files"] = files;
  j["table"] = table;
  j["wall_time_s"] = seconds;
  printJson(j);
}

/// The text summary: the report's page and the table of the paper's values against ours.
void printReproduceTable(const Reproduction& r, const fs::path& dir, double seconds) {
  std::cout << "Reproduction of Kalita & Thangavelautham (" << r.figures.size() << " figures, "
            << r.table.size() << " compared values) in " << formatNumber(seconds, 3)
            << " s: " << (dir / "index.html").string() << "\n\n";
  Table t({"figure", "quantity", "paper", "ours", "difference"});
  for (const Comparison& c : r.table) t.add({c.figure, c.quantity, c.paper, c.ours, c.difference});
  t.print(std::cout, 48);
}

}  // namespace

Runner addReproduceCommand(CLI::App& app) {
  struct Options {
    CommonOptions common;
    std::string out{"reproduce"};
    bool quick{false};
    std::uint64_t seed{1};
    int threads{0};
    std::int64_t trials{0};
  };
  auto o = std::make_shared<Options>();
  std::string steps;
  for (const auto& s : reproductionSteps(false)) steps += "\n  " + s;
  CLI::App* sub = app.add_subcommand(
      "reproduce",
      "Recompute every result of the paper with cliffhop's models and write a report: "
      "DIR/index.html (one self-contained page, Vega-Lite charts, no network) with a section per "
      "figure (what the paper shows, how we compute it, the charts, a link to the figure's CSV) "
      "and one table of the paper's value, ours, the difference and why they differ; and "
      "DIR/<figure>.csv, the raw numbers of every figure (SI units in the column names), and "
      "DIR/table.csv. Progress on stderr. The steps:" +
          steps + "\nSee docs/reproduction.md.");
  addCommonOptions(*sub, o->common);
  sub->add_option("--out", o->out,
                  "directory of the report (created if missing; files in it are replaced)")
      ->capture_default_str();
  sub->add_flag("--quick", o->quick,
                "smaller Monte Carlo (2000 trials a row, no dynamic load model), a smaller grip "
                "rating and no 254 m plan: for tests, a few seconds");
  sub->add_option("--seed", o->seed, "seed of the Monte Carlo, the rock and the grip rating")
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "Monte Carlo threads, 0 for all cores")
      ->capture_default_str();
  sub->add_option("--trials", o->trials,
                  "Monte Carlo trials per (robots, failing, spines) row (default 100000, 2000 "
                  "with --quick)");

  return [o]() {
    const planner::Scenario scenario = resolveScenario(o->common);
    if (o->threads < 0) {
      throw InputError("must be >= 0, got " + std::to_string(o->threads), "--threads");
    }
    if (o->trials < 0 || o->trials > 100000000) {
      throw InputError(
          "must be in [1, 100000000] (or 0 for the default), got " + std::to_string(o->trials),
          "--trials");
    }
    if (o->out.empty()) throw InputError("must name a directory, got ''", "--out");
    const fs::path dir(o->out);
    prepareOutDir(dir);

    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&]() {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    ReproduceOptions ro;
    ro.quick = o->quick;
    ro.seed = o->seed;
    ro.threads = o->threads;
    ro.trials = o->trials;
    const int steps_total = static_cast<int>(reproductionSteps(o->quick).size()) + 1;
    int step = 0;
    ro.progress = [&](double, const std::string& what) {
      ++step;
      std::cerr << "[" << step << "/" << steps_total << "] " << what << " ("
                << formatNumber(elapsed(), 3) << " s)" << std::endl;
    };
    const Reproduction r = reproduce(scenario, ro);

    std::cerr << "[" << steps_total << "/" << steps_total << "] writing "
              << (dir / "index.html").string() << " and the CSVs (" << formatNumber(elapsed(), 3)
              << " s)" << std::endl;
    const nlohmann::ordered_json files = writeCsvFiles(dir, r);
    nlohmann::ordered_json data = reportJson(r);
    const double seconds = elapsed();
    data["meta"]["wall_time_s"] = seconds;
    writeWebPage(dir / "index.html", "--out", "report.html", "report.js",
                 "cliffhop reproduce: Kalita & Thangavelautham, Multirobot Cliff Climbing", data);

    if (o->common.json) {
      printReproduceJson(r, dir, files, data["table"], o->quick, o->seed, seconds);
    } else {
      printReproduceTable(r, dir, seconds);
    }
    return int{kExitOk};
  };
}

}  // namespace cliffhop::app
