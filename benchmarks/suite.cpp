// How general the planner is: a grid of climbs (bodies, formations and tether networks,
// generated cliffs, walls imported from point clouds, an overhang), each planned by the public
// entry point (ClimbPlanner::plan, the default planner) and, when planned, proven by
// simulating the whole climb (simulate). Prints one table, a row per case: what it climbs,
// how it ended and what it cost; progress goes to stderr. Every case is seeded, so the
// outcomes are the same from run to run (the times are not).
//
//   suite [--quick] [--json FILE] [--markdown] [--filter SUBSTRING] [--help]
//
// Exit 0 when every case ran (whatever its outcome), 1 when a case threw (a bad case, not a
// planner's outcome), 2 for a bad argument.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cliffhop/cliffhop.hpp"
#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/core/random.hpp"
#include "cliffhop/terrain/scanned_terrain.hpp"

#ifndef CLIFFHOP_TEST_DATA_DIR
#define CLIFFHOP_TEST_DATA_DIR "tests/data"
#endif

namespace {

using namespace cliffhop;
using formation::TetherTopology;

constexpr const char* kUsage =
    "usage: suite [--quick] [--json FILE] [--markdown] [--filter SUBSTRING] [--help]\n"
    "\n"
    "Plans (ClimbPlanner, the default planner) and simulates a grid of climbs and prints one\n"
    "table: per case its name, body, robots, tethers, terrain, goal, hops, propellant, plan\n"
    "and simulation wall times and the outcome: planned+validated; no route (how high the\n"
    "formation got and why); invalid start; failed in simulation; unsolved hops.\n"
    "\n"
    "  --quick             8 small cases with short goals (under a minute in Release)\n"
    "  --json FILE         also write every case's fields to FILE\n"
    "  --markdown          print the table as a Markdown table\n"
    "  --filter SUBSTRING  only the cases whose name contains SUBSTRING\n"
    "  --help              this text\n"
    "\n"
    "Progress on stderr. Exit 0 when the suite ran, 1 when a case threw, 2 for a bad argument.\n";

// ---------------------------------------------------------------------------------------------
// The cases

/// A wall imported from a point cloud: a rough surface y(x, z) sampled every 5 cm (jittered),
/// with an optional rectangle of bare rock.
struct ScanSpec {
  double width_m{20.0};
  double height_m{40.0};
  /// The relief's short waves (2.3 m and shorter, a few cm high); without them only the
  /// 9 m x 11 m swell is left.
  bool ripples{true};
  double resolution_m{0.1};  ///< voxel size of the import (`terrain import --resolution`) [m]
  /// The bare patch [x0, x1] x [z0, z1] in frame W [m]; none when empty.
  std::optional<std::array<double, 4>> bare;
};

enum class TerrainKind { flat_wall, generated, scan, octree_file };

struct Case {
  std::string name;
  std::string body{"mars"};
  int robots{4};
  TetherTopology topology{TetherTopology::kStar};
  std::vector<std::array<int, 2>> edges;  ///< for TetherTopology::kEdges
  TerrainKind terrain{TerrainKind::flat_wall};
  TerrainSpec cliff{};  ///< for generated
  ScanSpec scan{};      ///< for scan
  std::string file;     ///< for octree_file
  double goal_m{20.0};
};

std::string topologyName(TetherTopology t) {
  return choiceName(formation::kTetherTopologyNames, t);
}

std::string terrainLabel(const Case& c) {
  const auto size = [](double w, double h) { return formatNumber(w) + "x" + formatNumber(h); };
  switch (c.terrain) {
    case TerrainKind::flat_wall:
      return "flat wall";
    case TerrainKind::generated: {
      std::string s = "cliff " + size(c.cliff.width_m, c.cliff.height_m) + " m seed " +
                      std::to_string(c.cliff.seed);
      if (c.cliff.slope_deg != 90.0) s += " slope " + formatNumber(c.cliff.slope_deg) + " deg";
      return s;
    }
    case TerrainKind::scan: {
      std::string s = "scan " + size(c.scan.width_m, c.scan.height_m) + " m";
      if (!c.scan.ripples) s += " swell only";
      if (c.scan.resolution_m != terrain::ImportParams{}.resolution) {
        s += " " + formatNumber(c.scan.resolution_m * 100.0) + " cm voxels";
      }
      if (c.scan.bare) {
        const auto& b = *c.scan.bare;
        s += ", bare " + size(b[1] - b[0], b[3] - b[2]) + " m at x " + formatNumber(b[0]) + ".." +
             formatNumber(b[1]) + " z " + formatNumber(b[2]) + ".." + formatNumber(b[3]);
      }
      return s;
    }
    case TerrainKind::octree_file:
      return std::filesystem::path(c.file).filename().string();
  }
  return "?";
}

/// A ladder of tethers, not one of the named topologies: the robots in rungs (1-2, 3-4, ...),
/// the first robot of each rung tied to the next rung's first, and the hub to the second robot
/// of every rung (examples/ceres-4-edges.yaml for four robots). Nodes: 0 the hub, 1..N.
std::vector<std::array<int, 2>> ladderEdges(int robots) {
  std::vector<std::array<int, 2>> e;
  for (int a = 1; a <= robots; a += 2) {
    if (a + 1 <= robots) {
      e.push_back({a, a + 1});
      e.push_back({0, a + 1});
    }
    if (a + 2 <= robots) e.push_back({a, a + 2});
  }
  return e;
}

Case flatWall(std::string name, double goal) {
  Case c;
  c.name = std::move(name);
  c.goal_m = goal;
  return c;
}

Case generated(std::string name, double width, double height, int seed, double goal) {
  Case c = flatWall(std::move(name), goal);
  c.terrain = TerrainKind::generated;
  c.cliff.width_m = width;
  c.cliff.height_m = height;
  c.cliff.seed = seed;
  return c;
}

Case formationCase(int robots, TetherTopology t, double goal) {
  Case c = flatWall("formation/" + topologyName(t) + "-" + std::to_string(robots) + "/flat", goal);
  c.robots = robots;
  c.topology = t;
  if (t == TetherTopology::kEdges) c.edges = ladderEdges(robots);
  return c;
}

Case scanCase(std::string name, double width, double height,
              std::optional<std::array<double, 4>> bare, double goal) {
  Case c = flatWall(std::move(name), goal);
  c.terrain = TerrainKind::scan;
  c.scan.width_m = width;
  c.scan.height_m = height;
  c.scan.bare = bare;
  return c;
}

std::vector<Case> fullSuite() {
  std::vector<Case> cases;
  const char* bodies[] = {"mars", "moon", "ceres", "phobos"};
  for (const char* b : bodies) {
    Case wall = flatWall("body/" + std::string(b) + "/flat", 20.0);
    wall.body = b;
    cases.push_back(wall);
    Case cliff = generated("body/" + std::string(b) + "/cliff", 20.0, 30.0, 1, 20.0);
    cliff.body = b;
    cases.push_back(cliff);
  }
  // Every formation on the flat wall; four robots in a star is body/mars/flat.
  for (int n : {2, 3, 4, 6, 8}) {
    for (TetherTopology t : {TetherTopology::kStar, TetherTopology::kChain, TetherTopology::kRing,
                             TetherTopology::kEdges}) {
      if (t == TetherTopology::kRing && n < 3) continue;
      if (t == TetherTopology::kStar && n == 4) continue;
      cases.push_back(formationCase(n, t, 20.0));
    }
  }
  for (int seed = 1; seed <= 10; ++seed) {
    cases.push_back(generated("cliff/seed-" + std::to_string(seed), 20.0, 60.0, seed, 50.0));
  }
  // Walls imported from point clouds, 20 m x 40 m, to 30 m: a bare patch 13 m x 4 m on the
  // left (the way up is round it, on the right), the same on the right, a band of bare rock
  // across the whole wall and beyond its jittered edges (no way through), and no patch.
  cases.push_back(scanCase("scan/bare-left", 20.0, 40.0, std::array{0.0, 13.0, 10.0, 14.0}, 30.0));
  cases.push_back(scanCase("scan/bare-right", 20.0, 40.0, std::array{7.0, 20.0, 10.0, 14.0}, 30.0));
  cases.push_back(scanCase("scan/bare-band", 20.0, 40.0, std::array{-1.0, 21.0, 10.0, 14.0}, 30.0));
  cases.push_back(scanCase("scan/rough", 20.0, 40.0, std::nullopt, 30.0));
  // The patch on the left again on the relief's long swell alone, at the default voxels and at
  // half of them: what the way round the patch needs of the scan.
  Case swell =
      scanCase("scan/bare-left-swell", 20.0, 40.0, std::array{0.0, 13.0, 10.0, 14.0}, 30.0);
  swell.scan.ripples = false;
  cases.push_back(swell);
  swell.name = "scan/bare-left-swell-5cm";
  swell.scan.resolution_m = 0.05;
  cases.push_back(swell);
  // OctoMap's scan of a building's corridor (tests/data), 3.1 m from floor to ceiling: its
  // sites derived from the voxels as for any octree without a site file.
  Case corridor;
  corridor.name = "scan/fr079-corridor";
  corridor.terrain = TerrainKind::octree_file;
  corridor.file = std::string(CLIFFHOP_TEST_DATA_DIR) + "/octomap-fr079-corridor.bt";
  corridor.goal_m = 2.0;
  cases.push_back(corridor);
  Case overhang = generated("overhang/100deg", 20.0, 30.0, 1, 20.0);
  overhang.cliff.slope_deg = 100.0;
  cases.push_back(overhang);
  return cases;
}

/// Eight small cases with short goals: one of each kind of the full suite.
std::vector<Case> quickSuite() {
  std::vector<Case> cases;
  cases.push_back(flatWall("body/mars/flat", 5.0));
  Case moon = generated("body/moon/cliff", 20.0, 15.0, 1, 5.0);
  moon.body = "moon";
  cases.push_back(moon);
  cases.push_back(formationCase(3, TetherTopology::kChain, 5.0));
  cases.push_back(formationCase(4, TetherTopology::kRing, 5.0));
  cases.push_back(formationCase(4, TetherTopology::kEdges, 5.0));
  cases.push_back(generated("cliff/seed-1", 20.0, 60.0, 1, 10.0));
  cases.push_back(scanCase("scan/bare-left", 20.0, 16.0, std::array{0.0, 13.0, 3.0, 7.0}, 10.0));
  Case overhang = generated("overhang/100deg", 20.0, 15.0, 1, 5.0);
  overhang.cliff.slope_deg = 100.0;
  cases.push_back(overhang);
  return cases;
}

// ---------------------------------------------------------------------------------------------
// Building a case

/// The default scenario with the case's body, robots and tethers; no positions, so that the
/// planner lays the formation out for its tethers and finds its own start stance.
planner::Scenario scenarioFor(const Case& c) {
  planner::Scenario s;
  const std::optional<dynamics::Body> body = dynamics::findBody(c.body);
  if (!body) throw InputError("is not a known body: " + c.body, "body");
  s.body = *body;
  s.formation.robots = c.robots;
  s.formation.positions.clear();
  s.tethers.topology = c.topology;
  s.tethers.edges = c.edges;
  s.resolve();
  return s;
}

/// The rough surface of the scanned walls [m]: a swell of 0.2 m over 9 m x 11 m and, with
/// \p ripples, waves of 5 cm over 2.3 m and 2 cm over 1 m; no face steeper than about 20
/// degrees off the wall's plane. About 0.1 m RMS, a quarter of a generated cliff's relief.
double scanSurface(double x, double z, bool ripples) {
  constexpr double k = 2.0 * std::numbers::pi;
  const double swell = 0.2 * std::sin(k * x / 9.0 + 0.4) * std::sin(k * z / 11.0);
  if (!ripples) return swell;
  return swell + 0.05 * std::sin(k * (x + 0.6 * z) / 2.3) + 0.02 * std::sin(k * x / 0.9 + 1.3) +
         0.02 * std::cos(k * z / 1.1);
}

/// The points of \p spec's wall, every 5 cm along x and z with up to 1 cm of seeded jitter in
/// every direction. A scan is rated as one rock (the importer does not resolve
/// micro-roughness: ImportParams::micro holds for every point), so bare rock cannot be told by
/// its texture: the bare patch is where the cloud has no points, which leaves it without grip
/// sites while the height field spans it, filled from its edges as the importer fills holes.
std::vector<Eigen::Vector3d> scanPoints(const ScanSpec& spec) {
  Xoshiro256StarStar g(7);
  const auto jitter = [&g] { return 0.02 * (uniform01Fine(g()) - 0.5); };
  std::vector<Eigen::Vector3d> points;
  const double step = 0.05;
  const int nx = static_cast<int>(std::lround(spec.width_m / step));
  const int nz = static_cast<int>(std::lround(spec.height_m / step));
  points.reserve(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(nz + 1));
  for (int k = 0; k <= nz; ++k) {
    for (int i = 0; i <= nx; ++i) {
      const double x = i * step + jitter();
      const double z = k * step + jitter();
      if (spec.bare) {
        const auto& b = *spec.bare;
        if (x >= b[0] && x <= b[1] && z >= b[2] && z <= b[3]) continue;
      }
      points.emplace_back(x, scanSurface(x, z, spec.ripples) + jitter(), z);
    }
  }
  return points;
}

/// A scratch directory for the imported walls, removed when the suite ends.
class Scratch {
 public:
  Scratch()
      : dir_(std::filesystem::temp_directory_path() /
             ("cliffhop-suite-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  Scratch(Scratch&&) = delete;
  Scratch& operator=(Scratch&&) = delete;
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

/// The case's terrain. A point cloud becomes a terrain as `cliffhop terrain import` makes it
/// (terrainFromPoints, the default ImportParams but for the voxel size, saved as an octree and
/// its sites), and the entry point loads that file, since it builds terrains only by
/// generating or loading.
Terrain terrainFor(const Case& c, const planner::Scenario& s, const Scratch& scratch, int index) {
  switch (c.terrain) {
    case TerrainKind::flat_wall:
      return Terrain::flatWall();
    case TerrainKind::generated:
      return Terrain::generate(c.cliff, s.microspines);
    case TerrainKind::scan: {
      const std::vector<Eigen::Vector3d> points = scanPoints(c.scan);
      terrain::ImportParams import;
      import.resolution = c.scan.resolution_m;
      const terrain::Terrain imported = terrain::terrainFromPoints(points, import, s.microspines);
      const std::filesystem::path file = scratch.dir() / ("scan-" + std::to_string(index) + ".bt");
      imported.save(file);
      return Terrain::load(file, s.microspines);
    }
    case TerrainKind::octree_file:
      return Terrain::load(c.file, s.microspines);
  }
  throw InputError("has no terrain", "terrain");
}

// ---------------------------------------------------------------------------------------------
// Running a case

struct Result {
  std::string outcome;  ///< planned+validated, no route, invalid start, ... ; error when it threw
  std::string detail;   ///< the reason, when not planned+validated
  std::string status;   ///< PlanStatus's name
  std::optional<planner::NoRoute> no_route;
  std::size_t hops{0};      ///< of the plan, when solved
  double propellant_kg{0};  ///< of the plan, all robots, when solved
  double height_m{0};       ///< the plan's height climbed
  int repairs{0};           ///< hops planned round
  std::size_t sites{0};     ///< grip sites of the terrain (0 for the flat wall)
  std::size_t usable_sites{0};
  double terrain_s{0};
  double plan_s{0};
  std::optional<double> simulation_s;
  std::optional<SimulationResult> sim;
  bool solved{false};
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

std::string statusName(PlanStatus s) {
  for (const auto& c : planner::kPlanStatusNames) {
    if (c.value == s) return std::string(c.name);
  }
  return "?";
}

Result run(const Case& c, const Scratch& scratch, int index) {
  Result r;
  auto t = Clock::now();
  const planner::Scenario scenario = scenarioFor(c);
  const Terrain terrain = terrainFor(c, scenario, scratch, index);
  r.terrain_s = since(t);
  if (!terrain.isFlatWall()) {
    for (const auto& site : terrain.cliff()->sites()) {
      ++r.sites;
      r.usable_sites += site.usable ? 1U : 0U;
    }
  }

  t = Clock::now();
  ClimbPlanner planner(scenario, terrain);
  PlanRequest request = planner.scenario().plan;
  request.goal_height_m = c.goal_m;
  const PlanResult plan = planner.plan(request);
  r.plan_s = since(t);
  r.status = statusName(plan.status);
  r.repairs = plan.repairs;
  r.no_route = plan.no_route;
  r.solved = plan.solved();
  switch (plan.status) {
    case PlanStatus::solved:
      break;
    case PlanStatus::no_route:
      r.outcome = "no route";
      r.detail = plan.no_route ? "highest " + formatNumber(plan.no_route->highest_m, 4) + " m, " +
                                     oneLine(plan.no_route->reason)
                               : oneLine(plan.reason);
      return r;
    case PlanStatus::invalid_start:
      r.outcome = "invalid start";
      r.detail = oneLine(plan.reason);
      return r;
    case PlanStatus::unsolved_hops:
      r.outcome = "unsolved hops";
      r.detail = oneLine(plan.reason);
      return r;
    case PlanStatus::time_limit:
      r.outcome = "time limit";
      r.detail = oneLine(plan.reason);
      return r;
  }
  r.hops = plan.plan.hops.size();
  for (const double p : plan.plan.totals.propellant_used) r.propellant_kg += p;
  r.height_m = plan.plan.totals.height_climbed;

  t = Clock::now();
  SimulationOptions options;
  options.sample_interval = 0.0;
  r.sim = simulate(planner.scenario(), terrain, plan.plan, options);
  r.simulation_s = since(t);
  if (r.sim->succeeded) {
    r.outcome = "planned+validated";
  } else {
    r.outcome = "failed in simulation";
    r.detail = oneLine(r.sim->message);
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Output

const std::vector<std::string> kColumns = {"case",     "body",     "robots", "tethers",
                                           "terrain",  "goal [m]", "hops",   "propellant [kg]",
                                           "plan [s]", "sim [s]",  "outcome"};

std::vector<std::string> row(const Case& c, const Result& r) {
  const auto seconds = [](double s) { return formatNumber(s, s < 10.0 ? 2 : 3); };
  return {c.name,
          c.body,
          std::to_string(c.robots),
          topologyName(c.topology),
          terrainLabel(c),
          formatNumber(c.goal_m),
          r.solved ? std::to_string(r.hops) : "-",
          r.solved ? formatNumber(r.propellant_kg, 4) : "-",
          seconds(r.plan_s),
          r.simulation_s ? seconds(*r.simulation_s) : "-",
          r.detail.empty() ? r.outcome : r.outcome + ": " + r.detail};
}

void printText(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(kColumns.size());
  for (std::size_t i = 0; i < kColumns.size(); ++i) width[i] = kColumns[i].size();
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
  }
  const auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      s += cells[i];
      if (i + 1 < cells.size()) s += std::string(width[i] - cells[i].size() + 2, ' ');
    }
    std::cout << s << '\n';
  };
  line(kColumns);
  for (const auto& r : rows) line(r);
}

std::string markdownCell(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

void printMarkdown(const std::vector<std::vector<std::string>>& rows) {
  const auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const std::string& cell : cells) s += " " + markdownCell(cell) + " |";
    std::cout << s << '\n';
  };
  line(kColumns);
  std::string rule = "|";
  for (std::size_t i = 0; i < kColumns.size(); ++i) rule += "---|";
  std::cout << rule << '\n';
  for (const auto& r : rows) line(r);
}

nlohmann::ordered_json caseJson(const Case& c, const Result& r) {
  nlohmann::ordered_json j;
  j["name"] = c.name;
  j["body"] = c.body;
  j["robots"] = c.robots;
  j["topology"] = topologyName(c.topology);
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const auto& [a, b] : c.edges) edges.push_back(nlohmann::ordered_json::array({a, b}));
  j["edges"] = edges;
  j["terrain"] = terrainLabel(c);
  j["goal_m"] = c.goal_m;
  j["outcome"] = r.outcome;
  j["detail"] = r.detail;
  j["status"] = r.status;
  if (r.no_route) {
    // Element by element, as cmd_plan writes it: GCC's -Wnull-dereference fires in
    // nlohmann's conversion of a std::array.
    nlohmann::ordered_json band;
    if (r.no_route->blocked_z_m) {
      band.push_back((*r.no_route->blocked_z_m)[0]);
      band.push_back((*r.no_route->blocked_z_m)[1]);
    }
    j["no_route"] = {{"highest_m", r.no_route->highest_m},
                     {"reason", r.no_route->reason},
                     {"blocked_z_m", band}};
  } else {
    j["no_route"] = nullptr;
  }
  j["hops"] = r.solved ? nlohmann::ordered_json(r.hops) : nlohmann::ordered_json();
  j["propellant_kg"] =
      r.solved ? nlohmann::ordered_json(r.propellant_kg) : nlohmann::ordered_json();
  j["height_climbed_m"] = r.solved ? nlohmann::ordered_json(r.height_m) : nlohmann::ordered_json();
  j["repairs"] = r.repairs;
  j["grip_sites"] = r.sites;
  j["usable_grip_sites"] = r.usable_sites;
  j["terrain_s"] = r.terrain_s;
  j["plan_s"] = r.plan_s;
  j["simulation_s"] =
      r.simulation_s ? nlohmann::ordered_json(*r.simulation_s) : nlohmann::ordered_json();
  if (r.sim) {
    const SimulationResult& s = *r.sim;
    j["simulation"] = {{"succeeded", s.succeeded},
                       {"message", s.message},
                       {"height_m", s.height},
                       {"hops_simulated", s.hops_simulated},
                       {"replanned_hops", s.replanned_hops},
                       {"correction_hops", s.correction_hops},
                       {"correction_propellant_kg", s.correction_propellant},
                       {"landing_error_worst_m", s.landing_error_worst},
                       {"peak_anchor_load_n", s.peak_anchor_load}};
  } else {
    j["simulation"] = nullptr;
  }
  return j;
}

int badArgument(const std::string& arg, const std::string& why) {
  std::cerr << "suite: " << arg << ": " << why << " (suite --help lists the arguments)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  bool markdown = false;
  std::string json_file;
  std::optional<std::string> filter;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--quick") {
      quick = true;
    } else if (a == "--markdown") {
      markdown = true;
    } else if (a == "--json") {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') return badArgument(a, "needs a file name");
      json_file = argv[++i];
      const std::filesystem::path dir = std::filesystem::path(json_file).parent_path();
      std::error_code ec;
      if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
        return badArgument("--json " + json_file, "its directory does not exist");
      }
    } else if (a == "--filter") {
      if (i + 1 >= argc) return badArgument(a, "needs a substring");
      filter = argv[++i];
    } else {
      return badArgument(a, "unknown argument");
    }
  }

  std::vector<Case> cases = quick ? quickSuite() : fullSuite();
  if (filter) {
    std::erase_if(cases, [&](const Case& c) { return c.name.find(*filter) == std::string::npos; });
    if (cases.empty()) return badArgument("--filter " + *filter, "matches no case");
  }

  const auto start = Clock::now();
  const Scratch scratch;
  std::vector<std::vector<std::string>> rows;
  nlohmann::ordered_json jcases = nlohmann::ordered_json::array();
  std::map<std::string, int> tally;
  int errors = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    std::cerr << "[" << k + 1 << "/" << cases.size() << "] " << c.name << " ..." << std::endl;
    const auto t = Clock::now();
    Result r;
    try {
      r = run(c, scratch, static_cast<int>(k));
    } catch (const std::exception& e) {
      r.outcome = "error";
      r.detail = oneLine(e.what());
      ++errors;
    }
    ++tally[r.outcome];
    std::cerr << "[" << k + 1 << "/" << cases.size() << "] " << c.name << ": " << r.outcome
              << (r.detail.empty() ? "" : ": " + r.detail) << " (" << formatNumber(since(t), 3)
              << " s)" << std::endl;
    rows.push_back(row(c, r));
    jcases.push_back(caseJson(c, r));
  }
  const double wall = since(start);

  if (markdown) {
    printMarkdown(rows);
  } else {
    printText(rows);
  }
  std::string summary;
  for (const auto& [outcome, n] : tally) {
    summary += (summary.empty() ? "" : ", ") + std::to_string(n) + " " + outcome;
  }
  const unsigned cores = std::thread::hardware_concurrency();
  std::cerr << cases.size() << " cases: " << summary << "; " << formatNumber(wall, 4)
            << " s wall on " << cores << " cores\n";

  if (!json_file.empty()) {
    nlohmann::ordered_json j;
    j["suite"] = quick ? "quick" : "full";
    j["filter"] = filter ? nlohmann::ordered_json(*filter) : nlohmann::ordered_json();
    j["cores"] = cores;
    j["wall_s"] = wall;
    j["columns"] = kColumns;
    j["cases"] = jcases;
    writeTextFileAtomically(json_file, j.dump(2) + "\n");
  }
  return errors > 0 ? 1 : 0;
}
