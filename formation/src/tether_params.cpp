#include "cliffhop/formation/tether_params.hpp"

#include <algorithm>
#include <numeric>
#include <set>
#include <string>

#include "cliffhop/core/enclosing_ball.hpp"

namespace cliffhop::formation {
namespace {

std::string edgeText(const std::array<int, 2>& e) {
  return "[" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + "]";
}

}  // namespace

double slackSpan(const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<std::array<int, 2>>& edges) {
  double longest = 0.0;
  std::vector<Eigen::Vector3d> hub;
  for (const std::array<int, 2>& e : edges) {
    const int lo = std::min(e[0], e[1]), hi = std::max(e[0], e[1]);
    const Eigen::Vector3d& b = positions[static_cast<std::size_t>(hi - 1)];
    if (lo == 0) {
      hub.push_back(b);
    } else {
      longest = std::max(longest, (positions[static_cast<std::size_t>(lo - 1)] - b).norm());
    }
  }
  if (!hub.empty()) longest = std::max(longest, enclosingBall(hub).radius);
  return longest;
}

std::vector<std::array<int, 2>> resolveTetherEdges(const TetherParams& tethers, int robots) {
  if (robots < 1) throw InputError("must be at least 1, got " + std::to_string(robots), "robots");
  std::vector<std::array<int, 2>> edges;
  switch (tethers.topology) {
    case TetherTopology::kStar:
      for (int r = 1; r <= robots; ++r) edges.push_back({0, r});
      break;
    case TetherTopology::kChain:
      for (int r = 1; r < robots; ++r) edges.push_back({r, r + 1});
      break;
    case TetherTopology::kRing:
      for (int r = 1; r < robots; ++r) edges.push_back({r, r + 1});
      if (robots > 2) edges.push_back({robots, 1});
      break;
    case TetherTopology::kEdges:
      edges = tethers.edges;
      break;
  }

  // Check the explicit list (the generated ones pass by construction).
  std::set<std::pair<int, int>> seen;
  for (const auto& e : edges) {
    for (int node : e) {
      if (node < 0 || node > robots) {
        throw InputError("edge " + edgeText(e) + " names node " + std::to_string(node) +
                             ", but nodes are 0 (the hub) to " + std::to_string(robots) +
                             " (the robots)",
                         "edges");
      }
    }
    if (e[0] == e[1]) throw InputError("edge " + edgeText(e) + " joins a node to itself", "edges");
    const auto key = std::minmax(e[0], e[1]);
    if (!seen.insert(key).second) {
      throw InputError("edge " + edgeText(e) + " is listed twice", "edges");
    }
  }

  // Every robot must be connected to every other, through the hub or not (union-find).
  std::vector<int> parent(static_cast<std::size_t>(robots) + 1);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    }
    return x;
  };
  for (const auto& e : edges) parent[static_cast<std::size_t>(find(e[0]))] = find(e[1]);
  for (int r = 2; r <= robots; ++r) {
    if (find(r) != find(1)) {
      throw InputError("leave robot " + std::to_string(r) + " unconnected to robot 1", "edges");
    }
  }
  return edges;
}

bool usesHub(const TetherParams& tethers, int robots) {
  const auto edges = resolveTetherEdges(tethers, robots);
  return std::any_of(edges.begin(), edges.end(),
                     [](const auto& e) { return e[0] == 0 || e[1] == 0; });
}

}  // namespace cliffhop::formation
