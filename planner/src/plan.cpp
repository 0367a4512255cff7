#include "cliffhop/planner/plan.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "cliffhop/core/error.hpp"
#include "cliffhop/planner/scenario_io.hpp"

namespace cliffhop::planner {

const char* toString(NoRouteCause cause) noexcept {
  switch (cause) {
    case NoRouteCause::goal_above_sites:
      return "goal_above_sites";
    case NoRouteCause::place_without_sites:
      return "place_without_sites";
    case NoRouteCause::sites_end:
      return "sites_end";
    case NoRouteCause::bare_rock:
      return "bare_rock";
    case NoRouteCause::refused_moves:
      return "refused_moves";
  }
  return "refused_moves";
}
namespace {

constexpr int kSchema = 1;

nlohmann::ordered_json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Strict readers: the JSON path of a missing or mistyped field is named in the error.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  const nlohmann::json& field(const nlohmann::json& j, const char* key,
                              const std::string& path) const {
    if (!j.is_object()) fail(path, "must be an object");
    auto it = j.find(key);
    if (it == j.end()) fail(join(path, key), "is missing");
    return *it;
  }
  double number(const nlohmann::json& j, const char* key, const std::string& path) const {
    const auto& v = field(j, key, path);
    if (!v.is_number()) fail(join(path, key), "must be a number, got " + v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(join(path, key), "must be finite");
    return x;
  }
  long integer(const nlohmann::json& j, const char* key, const std::string& path) const {
    const auto& v = field(j, key, path);
    if (!v.is_number_integer()) fail(join(path, key), "must be a whole number, got " + v.dump());
    return v.get<long>();
  }
  std::string text(const nlohmann::json& j, const char* key, const std::string& path) const {
    const auto& v = field(j, key, path);
    if (!v.is_string()) fail(join(path, key), "must be a string, got " + v.dump());
    return v.get<std::string>();
  }
  Eigen::Vector3d vector(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) fail(path, "must be [x, y, z], got " + v.dump());
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      if (!v[static_cast<std::size_t>(i)].is_number())
        fail(path, "must hold numbers, got " + v.dump());
      out(i) = v[static_cast<std::size_t>(i)].get<double>();
      if (!std::isfinite(out(i))) fail(path, "must be finite");
    }
    return out;
  }
  const nlohmann::json& array(const nlohmann::json& j, const char* key,
                              const std::string& path) const {
    const auto& v = field(j, key, path);
    if (!v.is_array()) fail(join(path, key), "must be a list");
    return v;
  }
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(what, path, source_);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

}  // namespace

void Plan::computeTotals() {
  const int n = scenario.formation.robots;
  totals = PlanTotals{};
  totals.propellant_used.assign(static_cast<std::size_t>(n), 0.0);
  totals.worst_contingency_margin = hops.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  std::vector<double> z(static_cast<std::size_t>(n), 0.0);
  for (std::size_t r = 0; r < z.size() && r < start_W.size(); ++r) z[r] = start_W[r].z();
  const double z0 = z.empty() ? 0.0 : *std::min_element(z.begin(), z.end());
  for (const PlannedHop& h : hops) {
    const auto r = static_cast<std::size_t>(h.robot - 1);
    totals.propellant_used[r] += h.propellant;
    z[r] = h.to_W.z();
    totals.time = std::max(totals.time, h.start_time + h.duration);
    totals.worst_contingency_margin =
        std::min(totals.worst_contingency_margin, h.contingency_margin);
  }
  totals.height_climbed = (z.empty() ? 0.0 : *std::min_element(z.begin(), z.end())) - z0;
  for (double used : totals.propellant_used) {
    totals.propellant_left.push_back(scenario.robot.propellant - used);
  }
}

nlohmann::ordered_json toJson(const Plan& p) {
  nlohmann::ordered_json j;
  j["cliffhop_plan"] = kSchema;
  j["planner"] = p.planner;
  j["objective"] = p.objective;
  j["goal_height_m"] = p.goal_height;
  if (p.wall_spines) j["wall_spines"] = *p.wall_spines;
  j["terrain"] =
      p.terrain_file.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(p.terrain_file);
  auto start = nlohmann::ordered_json::array();
  for (std::size_t r = 0; r < p.start_W.size(); ++r) {
    start.push_back({{"robot", r + 1},
                     {"site", r < p.start_sites.size() ? p.start_sites[r] : -1},
                     {"position_m", vec(p.start_W[r])}});
  }
  j["start"] = start;
  auto hops = nlohmann::ordered_json::array();
  for (const PlannedHop& h : p.hops) {
    nlohmann::ordered_json o;
    o["robot"] = h.robot;
    o["from_site"] = h.from_site;
    o["to_site"] = h.to_site;
    o["from_m"] = vec(h.from_W);
    o["to_m"] = vec(h.to_W);
    o["start_time_s"] = h.start_time;
    o["duration_s"] = h.duration;
    o["propellant_kg"] = h.propellant;
    o["mass_before_kg"] = h.mass_before;
    o["contingency_margin"] = h.contingency_margin;
    o["solver"] = h.solver;
    if (h.flown_miss) o["flown_miss_m"] = *h.flown_miss;
    if (h.flown_pointing_error_deg) o["flown_pointing_error_deg"] = *h.flown_pointing_error_deg;
    auto th = nlohmann::ordered_json::array();
    for (const dynamics::ThrustNode& t : h.thrust)
      th.push_back({{"t_s", t.t}, {"thrust_n", vec(t.thrust_W)}});
    o["thrust_profile"] = th;
    hops.push_back(o);
  }
  j["hops"] = hops;
  j["totals"] = {{"hops", p.hops.size()},
                 {"height_climbed_m", p.totals.height_climbed},
                 {"time_s", p.totals.time},
                 {"propellant_used_kg", p.totals.propellant_used},
                 {"propellant_left_kg", p.totals.propellant_left},
                 {"worst_contingency_margin", p.totals.worst_contingency_margin}};
  j["scenario"] = planner::toJson(p.scenario);
  return j;
}

Plan planFromJson(const nlohmann::json& j, const std::string& source) {
  const Reader rd(source);
  if (!j.is_object()) rd.fail("", "a plan must be a JSON object");
  if (rd.integer(j, "cliffhop_plan", "") != kSchema) {
    rd.fail("cliffhop_plan",
            "must be " + std::to_string(kSchema) + " (this cliffhop's plan format)");
  }
  Plan p;
  try {
    p.scenario = parseScenario(rd.field(j, "scenario", "").dump(), source + " (scenario)");
  } catch (const InputError& e) {
    throw InputError(e.detail(), "scenario." + e.key(), source);
  }
  p.planner = rd.text(j, "planner", "");
  p.objective = rd.text(j, "objective", "");
  p.goal_height = rd.number(j, "goal_height_m", "");
  if (j.contains("wall_spines") && !j["wall_spines"].is_null()) {
    p.wall_spines = rd.number(j, "wall_spines", "");
    if (!(*p.wall_spines > 0.0)) rd.fail("wall_spines", "must be > 0 spines");
  }
  const auto& terrain = rd.field(j, "terrain", "");
  if (!terrain.is_null()) {
    if (!terrain.is_string()) rd.fail("terrain", "must be a file name or null");
    p.terrain_file = terrain.get<std::string>();
  }
  const int n = p.scenario.formation.robots;
  const auto& start = rd.array(j, "start", "");
  if (static_cast<int>(start.size()) != n) {
    rd.fail("start", "lists " + std::to_string(start.size()) + " robots, the scenario has " +
                         std::to_string(n));
  }
  for (std::size_t r = 0; r < start.size(); ++r) {
    const std::string path = "start[" + std::to_string(r) + "]";
    p.start_sites.push_back(rd.integer(start[r], "site", path));
    p.start_W.push_back(rd.vector(rd.field(start[r], "position_m", path), path + ".position_m"));
  }
  const auto& hops = rd.array(j, "hops", "");
  for (std::size_t k = 0; k < hops.size(); ++k) {
    const std::string path = "hops[" + std::to_string(k) + "]";
    const auto& o = hops[k];
    PlannedHop h;
    h.robot = static_cast<int>(rd.integer(o, "robot", path));
    if (h.robot < 1 || h.robot > n) {
      rd.fail(path + ".robot",
              "must be 1.." + std::to_string(n) + ", got " + std::to_string(h.robot));
    }
    h.from_site = rd.integer(o, "from_site", path);
    h.to_site = rd.integer(o, "to_site", path);
    h.from_W = rd.vector(rd.field(o, "from_m", path), path + ".from_m");
    h.to_W = rd.vector(rd.field(o, "to_m", path), path + ".to_m");
    h.start_time = rd.number(o, "start_time_s", path);
    h.duration = rd.number(o, "duration_s", path);
    if (!(h.duration > 0.0)) rd.fail(path + ".duration_s", "must be > 0 s");
    h.propellant = rd.number(o, "propellant_kg", path);
    if (h.propellant < 0.0) rd.fail(path + ".propellant_kg", "must be >= 0 kg");
    h.mass_before = rd.number(o, "mass_before_kg", path);
    h.contingency_margin = rd.number(o, "contingency_margin", path);
    if (o.contains("solver")) {
      const auto& sv = o.at("solver");
      if (!sv.is_string() || (sv != "ipopt" && sv != "nlopt-slsqp")) {
        rd.fail(path + ".solver", "must be \"ipopt\" or \"nlopt-slsqp\", got " + sv.dump());
      }
      h.solver = sv.get<std::string>();
    }
    if (o.contains("flown_miss_m")) {
      h.flown_miss = rd.number(o, "flown_miss_m", path);
      if (!(*h.flown_miss >= 0.0)) rd.fail(path + ".flown_miss_m", "must be >= 0 m");
    }
    if (o.contains("flown_pointing_error_deg")) {
      h.flown_pointing_error_deg = rd.number(o, "flown_pointing_error_deg", path);
      if (!(*h.flown_pointing_error_deg >= 0.0)) {
        rd.fail(path + ".flown_pointing_error_deg", "must be >= 0 deg");
      }
    }
    const auto& th = rd.array(o, "thrust_profile", path);
    double last_t = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < th.size(); ++i) {
      const std::string tp = path + ".thrust_profile[" + std::to_string(i) + "]";
      dynamics::ThrustNode t;
      t.t = rd.number(th[i], "t_s", tp);
      if (t.t < last_t) rd.fail(tp + ".t_s", "must not go back in time");
      last_t = t.t;
      t.thrust_W = rd.vector(rd.field(th[i], "thrust_n", tp), tp + ".thrust_n");
      h.thrust.push_back(t);
    }
    p.hops.push_back(std::move(h));
  }
  p.computeTotals();
  return p;
}

Plan loadPlan(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError("no such plan file", "", name);
  std::ifstream in(path);
  if (!in) throw InputError("cannot be opened for reading", "", name);
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(std::string("is not valid JSON: ") + e.what(), "", name);
  }
  return planFromJson(j, name);
}

}  // namespace cliffhop::planner
