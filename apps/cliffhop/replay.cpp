// The data of a replay page (replay.hpp).

#include "replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cliffhop/formation/formation_tethers.hpp"
#include "cliffhop/formation/tether_network.hpp"
#include "cliffhop/terrain/terrain.hpp"

namespace cliffhop::app {
namespace {

using Json = nlohmann::ordered_json;

// value(i) * per_unit rounded to integers, stored as differences of consecutive ones.
template <class F>
Json deltas(std::size_t n, const F& value, double per_unit) {
  Json a = Json::array();
  long long prev = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const long long q = std::llround(value(i) * per_unit);
    a.push_back(q - prev);
    prev = q;
  }
  return a;
}

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

Json point(const Eigen::Vector3d& p) {
  return Json::array({round3(p.x()), round3(p.y()), round3(p.z())});
}

// One flight of a robot: a planned hop or a recovery hop back to its site.
struct Flight {
  int robot{1};
  int hop{0};  // the robot's count of planned hops, 0 for a recovery
  double t0{0.0};
  double t1{0.0};
  const planner::PlannedHop* planned{nullptr};
};

// The flights on the simulation's clock: hops start at their planned times delayed by the
// time the recoveries took (as simulation::simulateClimb flies them: a group of hops that start
// together, then the hanging robots hop back, then the next group). After an anchor lets go
// the delay is not known, and no later flight is listed.
std::vector<Flight> flights(const planner::Plan& plan, const simulation::SimulationResult& sim) {
  std::vector<Flight> out;
  const auto n = plan.start_W.size();
  std::vector<int> count(n, 0);
  double delay = 0.0;
  const double let_go =
      sim.let_go_times.empty() ? std::numeric_limits<double>::infinity() : sim.let_go_times.front();
  std::size_t k = 0;
  while (k < plan.hops.size()) {
    const double start = plan.hops[k].start_time;
    if (start + delay >= std::min(sim.time, let_go)) break;
    double group_end = start;
    const std::size_t first = out.size();
    for (; k < plan.hops.size() && plan.hops[k].start_time == start; ++k) {
      const planner::PlannedHop& h = plan.hops[k];
      const auto r = static_cast<std::size_t>(h.robot - 1);
      if (r >= n) continue;
      const double duration = h.thrust.empty() ? h.duration : h.thrust.back().t;
      Flight f;
      f.robot = h.robot;
      f.hop = ++count[r];
      f.t0 = start + delay;
      f.t1 = std::min(f.t0 + duration, sim.time);
      f.planned = &h;
      out.push_back(f);
      group_end = std::max(group_end, start + duration);
    }
    double recovered = -std::numeric_limits<double>::infinity();
    bool slipped = false;
    for (const simulation::FailedGripEvent& ev : sim.failed_grips) {
      const bool ours =
          std::any_of(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                      [&](const Flight& f) { return f.robot == ev.robot && f.hop == ev.hop; });
      if (!ours) continue;
      slipped = true;
      if (!ev.recovered) return out;  // the climb ended hanging
      Flight f;
      f.robot = ev.robot;
      f.t0 = ev.recovery_start;
      f.t1 = ev.recovered_time;
      out.push_back(f);
      recovered = std::max(recovered, ev.recovered_time);
    }
    if (slipped) delay = recovered - group_end;
  }
  return out;
}

Json flightsJson(const std::vector<Flight>& fl) {
  Json a = Json::array();
  for (const Flight& f : fl) {
    Json j;
    j["robot"] = f.robot;
    j["kind"] = f.planned != nullptr ? "hop" : "recovery";
    j["hop"] = f.hop;
    j["t0"] = round3(f.t0);
    j["t1"] = round3(f.t1);
    if (f.planned != nullptr) {
      // The planned thrust [s, N, N, N]; nodes inside a stretch of constant thrust (the coast)
      // are left out, which linear interpolation does not notice.
      const auto& th = f.planned->thrust;
      Json nodes = Json::array();
      for (std::size_t i = 0; i < th.size(); ++i) {
        const bool inner = i > 0 && i + 1 < th.size() && th[i].thrust_W == th[i - 1].thrust_W &&
                           th[i].thrust_W == th[i + 1].thrust_W;
        if (inner) continue;
        nodes.push_back(Json::array({round3(th[i].t), round3(th[i].thrust_W.x()),
                                     round3(th[i].thrust_W.y()), round3(th[i].thrust_W.z())}));
      }
      j["thrust"] = nodes;
    }
    a.push_back(j);
  }
  return a;
}

Json eventsJson(const simulation::SimulationResult& sim) {
  Json a = Json::array();
  auto add = [&](double t, const char* kind, int robot, const std::string& text) {
    a.push_back({{"t", round3(t)}, {"kind", kind}, {"robot", robot}, {"text", text}});
  };
  for (const simulation::FailedGripEvent& ev : sim.failed_grips) {
    const std::string r = "robot " + std::to_string(ev.robot);
    add(ev.time, "slip", ev.robot, r + " fails to grip on its hop " + std::to_string(ev.hop));
    if (ev.recovered) {
      add(ev.recovery_start, "recovery", ev.robot, r + " hops back to its site");
      add(ev.recovered_time, "gripped", ev.robot, r + " grips again");
    }
  }
  for (std::size_t k = 0; k < sim.let_go.size(); ++k) {
    add(sim.let_go_times[k], "let_go", sim.let_go[k],
        "robot " + std::to_string(sim.let_go[k]) + "'s anchor lets go");
  }
  if (!sim.succeeded) add(sim.time, "end", 0, sim.message);
  std::stable_sort(a.begin(), a.end(), [](const Json& x, const Json& y) {
    return x["t"].get<double>() < y["t"].get<double>();
  });
  return a;
}

// The part of the cliff the climb covers: [x_min, x_max] x [z_min, z_max].
struct Box {
  double x_min{std::numeric_limits<double>::infinity()};
  double x_max{-std::numeric_limits<double>::infinity()};
  double z_min{std::numeric_limits<double>::infinity()};
  double z_max{-std::numeric_limits<double>::infinity()};
  void add(const Eigen::Vector3d& p) {
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
  }
};

Json terrainJson(const terrain::Terrain* terrain, const std::string& file, const Box& box,
                 double margin, std::size_t max_vertices) {
  Json j;
  const double x0 = box.x_min - margin, x1 = box.x_max + margin;
  const double z0 = box.z_min - margin, z1 = box.z_max + margin;
  if (terrain == nullptr || terrain->heightField().empty()) {
    j["kind"] = "wall";
    j["x_min"] = round3(x0);
    j["x_max"] = round3(x1);
    j["z_min"] = round3(z0);
    j["z_max"] = round3(z1);
    return j;
  }
  const terrain::HeightField& hf = terrain->heightField();
  const double s = hf.spacing();
  auto clampIndex = [](double v, int n) { return std::clamp(static_cast<int>(v), 0, n - 1); };
  const int i0 = clampIndex(std::floor((x0 - hf.x0()) / s), hf.nx());
  const int i1 = clampIndex(std::ceil((x1 - hf.x0()) / s), hf.nx());
  const int k0 = clampIndex(std::floor((z0 - hf.z0()) / s), hf.nz());
  const int k1 = clampIndex(std::ceil((z1 - hf.z0()) / s), hf.nz());
  const auto cells = static_cast<double>(i1 - i0 + 1) * static_cast<double>(k1 - k0 + 1);
  const int stride = std::max(
      1, static_cast<int>(std::ceil(std::sqrt(cells / static_cast<double>(max_vertices)))));
  std::vector<double> h;
  int nx = 0, nz = 0;
  for (int k = k0; k <= k1; k += stride, ++nz) {
    nx = 0;
    for (int i = i0; i <= i1; i += stride, ++nx) h.push_back(hf.at(i, k));
  }
  j["kind"] = "height_field";
  j["file"] = file;
  j["x0"] = round3(hf.x0() + i0 * s);
  j["z0"] = round3(hf.z0() + k0 * s);
  j["spacing"] = s * stride;
  j["nx"] = nx;
  j["nz"] = nz;
  j["h_mm"] = deltas(
      h.size(), [&](std::size_t i) { return h[i]; }, 1000.0);
  return j;
}

}  // namespace

nlohmann::ordered_json replayData(const planner::Plan& plan,
                                  const simulation::SimulationResult& sim,
                                  const terrain::Terrain* terrain, const std::string& source,
                                  const ReplayOptions& options) {
  const planner::Scenario& sc = plan.scenario;
  const std::size_t n = plan.start_W.size();
  // The instants kept: every stride-th sample and the last.
  std::vector<const simulation::SimulationSample*> kept;
  const std::size_t total = sim.samples.size();
  const std::size_t stride =
      total > options.max_samples ? (total + options.max_samples - 1) / options.max_samples : 1;
  for (std::size_t i = 0; i < total; i += stride) kept.push_back(&sim.samples[i]);
  if (total > 0 && kept.back() != &sim.samples.back()) kept.push_back(&sim.samples.back());
  const std::size_t m = kept.size();

  Json j;
  j["cliffhop_replay"] = 1;
  j["source"] = source;
  j["scenario"] = sc.name;
  j["body"] = sc.body.name;
  j["gravity_m_s2"] = sc.body.surface_gravity;
  j["robots"] = n;
  j["robot_radius_m"] = sc.robot.radius();

  Json tethers;
  const formation::TetherNetwork net(sc.tethers, plan.start_W);
  Json edges = Json::array();
  for (const auto& e : net.edges()) edges.push_back(Json::array({e[0], e[1]}));
  tethers["edges"] = edges;
  tethers["rest_length_m"] = sc.tethers.rest_length;
  tethers["max_length_m"] = sc.tethers.max_length;
  tethers["stiffness_n_m"] = sc.tethers.stiffness;
  j["tethers"] = tethers;

  Json summary;
  summary["succeeded"] = sim.succeeded;
  if (!sim.succeeded) summary["reason"] = sim.message;
  summary["height_m"] = round3(sim.height);
  summary["planned_height_m"] = round3(sim.planned_height);
  summary["time_s"] = round3(sim.time);
  summary["planned_time_s"] = round3(sim.planned_time);
  summary["hops"] = sim.hops_simulated;
  summary["planned_hops"] = plan.hops.size();
  summary["recovery_hops"] = sim.recovery_hops;
  summary["planner"] = plan.planner;
  j["summary"] = summary;

  Json start = Json::array();
  for (const auto& p : plan.start_W) start.push_back(point(p));
  j["start_m"] = start;

  j["samples"] = m;
  j["sample_stride"] = stride;
  j["t_ms"] = deltas(
      m, [&](std::size_t i) { return kept[i]->t; }, 1000.0);
  Json tracks = Json::array();
  Box box;
  for (const auto& p : plan.start_W) box.add(p);
  for (std::size_t r = 0; r < n; ++r) {
    Json t;
    for (int c = 0; c < 3; ++c) {
      static constexpr const char* kAxes[] = {"x_mm", "y_mm", "z_mm"};
      t[kAxes[c]] = deltas(
          m,
          [&](std::size_t i) {
            return r < kept[i]->robots.size() ? kept[i]->robots[r](c) : plan.start_W[r](c);
          },
          1000.0);
    }
    tracks.push_back(t);
  }
  for (const auto* s : kept) {
    for (const auto& p : s->robots) box.add(p);
  }
  j["robot_tracks"] = tracks;

  // The hub where its springs balance for each instant's robot positions (the simulation's
  // quasi-static hub, formation_tethers.hpp, at rest: velocities only move the dampers).
  if (net.hasHub()) {
    formation::FormationTethers ft(net);
    std::vector<Eigen::Vector3d> hub(m), zero(n, Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < m; ++i) {
      hub[i] =
          kept[i]->robots.size() == n ? ft.evaluate(kept[i]->robots, zero).hub : ft.state().hub;
    }
    Json h;
    for (int c = 0; c < 3; ++c) {
      static constexpr const char* kAxes[] = {"x_mm", "y_mm", "z_mm"};
      h[kAxes[c]] = deltas(
          m, [&](std::size_t i) { return hub[i](c); }, 1000.0);
    }
    j["hub_track"] = h;
  } else {
    j["hub_track"] = nullptr;
  }

  j["flights"] = flightsJson(flights(plan, sim));
  j["events"] = eventsJson(sim);
  j["terrain"] =
      terrainJson(terrain, plan.terrain_file, box, options.margin, options.max_terrain_vertices);
  return j;
}

}  // namespace cliffhop::app
