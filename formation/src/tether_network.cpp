#include "cliffhop/formation/tether_network.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <utility>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::formation {

std::string StretchedTether::describe() const {
  return "put robots " + std::to_string(a) + " and " + std::to_string(b) + " " +
         formatNumber(length, 4) + " m apart, stretching their tether beyond max_length_m (" +
         formatNumber(max_length) + " m)";
}

TetherNetwork::TetherNetwork(Unchecked, const TetherParams& tethers,
                             std::vector<Eigen::Vector3d> robot_positions)
    : params_(tethers), stance_(std::move(robot_positions)) {
  params_.validate();
  const int n = robots();
  if (n < 1 || n > 8) {
    throw InputError("must list 1 to 8 robot positions, got " + std::to_string(n), "positions_m");
  }
  for (int r = 0; r < n; ++r) {
    if (!stance_[static_cast<std::size_t>(r)].allFinite()) {
      throw InputError("position of robot " + std::to_string(r + 1) + " must be finite",
                       "positions_m");
    }
  }
  edges_ = resolveTetherEdges(params_, n);
  has_hub_ = std::any_of(edges_.begin(), edges_.end(),
                         [](const auto& e) { return e[0] == 0 || e[1] == 0; });
}

TetherNetwork::TetherNetwork(const TetherParams& tethers,
                             std::vector<Eigen::Vector3d> robot_positions)
    : TetherNetwork(Unchecked{}, tethers, std::move(robot_positions)) {
  if (const auto t = stretchedTether()) throw InputError(t->describe(), "positions_m");
}

StanceNetwork TetherNetwork::atStance(const TetherParams& tethers,
                                      std::vector<Eigen::Vector3d> robot_positions) {
  StanceNetwork out;
  TetherNetwork net(Unchecked{}, tethers, std::move(robot_positions));
  out.stretched = net.stretchedTether();
  if (!out.stretched) out.network.emplace(std::move(net));
  return out;
}

std::optional<StretchedTether> TetherNetwork::stretchedTether() const {
  for (const auto& e : edges_) {
    if (e[0] == 0 || e[1] == 0) continue;
    const double d =
        (stance_[static_cast<std::size_t>(e[0] - 1)] - stance_[static_cast<std::size_t>(e[1] - 1)])
            .norm();
    if (d > params_.max_length) return StretchedTether{e[0], e[1], d, params_.max_length};
  }
  return std::nullopt;
}

std::vector<Eigen::Vector3d> TetherNetwork::stanceNodes() const {
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(nodes()), Eigen::Vector3d::Zero());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t r = 0; r < stance_.size(); ++r) {
    out[r + 1] = stance_[r];
    centroid += stance_[r];
  }
  out[0] = centroid / static_cast<double>(stance_.size());
  return out;
}

TetherForce TetherNetwork::tether(std::size_t e, std::span<const Eigen::Vector3d> nodes,
                                  std::span<const Eigen::Vector3d> velocities) const {
  assert(e < edges_.size());
  const auto a = static_cast<std::size_t>(edges_[e][0]);
  const auto b = static_cast<std::size_t>(edges_[e][1]);
  const Eigen::Vector3d d = nodes[b] - nodes[a];
  TetherForce f;
  f.length = d.norm();
  f.taut = f.length > params_.rest_length;
  if (!f.taut) return f;
  double rate = 0.0;
  if (!velocities.empty()) rate = d.dot(velocities[b] - velocities[a]) / f.length;
  f.tension = tension(f.length, rate);
  return f;
}

std::vector<Eigen::Vector3d> TetherNetwork::nodeForces(
    std::span<const Eigen::Vector3d> nodes, std::span<const Eigen::Vector3d> velocities) const {
  std::vector<Eigen::Vector3d> out(nodes.size(), Eigen::Vector3d::Zero());
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const TetherForce f = tether(e, nodes, velocities);
    if (f.tension == 0.0) continue;
    const auto a = static_cast<std::size_t>(edges_[e][0]);
    const auto b = static_cast<std::size_t>(edges_[e][1]);
    const Eigen::Vector3d pull = (f.tension / f.length) * (nodes[b] - nodes[a]);
    out[a] += pull;
    out[b] -= pull;
  }
  return out;
}

std::vector<std::size_t> TetherNetwork::overStretched(
    std::span<const Eigen::Vector3d> nodes) const {
  std::vector<std::size_t> out;
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const auto a = static_cast<std::size_t>(edges_[e][0]);
    const auto b = static_cast<std::size_t>(edges_[e][1]);
    if ((nodes[b] - nodes[a]).norm() > params_.max_length) out.push_back(e);
  }
  return out;
}

}  // namespace cliffhop::formation
