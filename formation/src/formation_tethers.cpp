#include "cliffhop/formation/formation_tethers.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace cliffhop::formation {

namespace {
constexpr double kHubForceTol = 1e-10;  // [N]
constexpr int kHubIterations = 60;
}  // namespace

FormationTethers::FormationTethers(const TetherNetwork& network) : net_(network) {
  const auto edges = net_.edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (edges[e][0] == 0 || edges[e][1] == 0) {
      hub_edges_.push_back(static_cast<int>(e));
      hub_robot_.push_back((edges[e][0] == 0 ? edges[e][1] : edges[e][0]) - 1);
    }
  }
  const auto nr = static_cast<std::size_t>(net_.robots());
  state_.on_robot.assign(nr, Eigen::Vector3d::Zero());
  state_.length.assign(edges.size(), 0.0);
  state_.tension.assign(edges.size(), 0.0);
  nodes_.assign(nr + 1, Eigen::Vector3d::Zero());
  vel_.assign(nr + 1, Eigen::Vector3d::Zero());
  if (!hub_edges_.empty()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int r : hub_robot_) c += net_.stance()[static_cast<std::size_t>(r)];
    hub_guess_ = c / static_cast<double>(hub_robot_.size());
  }
  const std::vector<Eigen::Vector3d> zero(nr, Eigen::Vector3d::Zero());
  evaluate(net_.stance(), zero);
}

void FormationTethers::solveHub(std::span<const Eigen::Vector3d> p) {
  const double k = net_.params().stiffness;
  const double l0 = net_.params().rest_length;
  auto energy = [&](const Eigen::Vector3d& h) {
    double e = 0.0;
    for (int r : hub_robot_) {
      const double s = (h - p[static_cast<std::size_t>(r)]).norm() - l0;
      if (s > 0.0) e += 0.5 * k * s * s;
    }
    return e;
  };
  Eigen::Vector3d h = hub_guess_;
  Eigen::Vector3d g;
  for (int it = 0; it < kHubIterations; ++it) {
    g.setZero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int r : hub_robot_) {
      const Eigen::Vector3d d = h - p[static_cast<std::size_t>(r)];
      const double len = d.norm();
      if (!(len > l0)) continue;
      const Eigen::Vector3d u = d / len;
      g += k * (len - l0) * u;
      H += k * ((1.0 - l0 / len) * Eigen::Matrix3d::Identity() + (l0 / len) * u * u.transpose());
    }
    if (g.norm() <= kHubForceTol) break;
    H += 1e-12 * k * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d step = H.ldlt().solve(g);
    const double e0 = energy(h);
    double a = 1.0;
    Eigen::Vector3d trial = h - step;
    while (energy(trial) > e0 && a > 1e-6) {
      a *= 0.5;
      trial = h - a * step;
    }
    h = trial;
  }
  hub_guess_ = h;
  state_.hub = h;
  state_.hub_residual = g.norm();
}

const FormationTetherState& FormationTethers::evaluate(std::span<const Eigen::Vector3d> p,
                                                       std::span<const Eigen::Vector3d> v) {
  const auto nr = static_cast<std::size_t>(net_.robots());
  for (std::size_t r = 0; r < nr; ++r) {
    nodes_[r + 1] = p[r];
    vel_[r + 1] = v[r];
  }
  state_.hub_velocity.setZero();
  if (!hub_edges_.empty()) {
    solveHub(p);
    nodes_[0] = state_.hub;
    // The equilibrium's velocity: H v_hub = sum K_i v_i.
    const double k = net_.params().stiffness;
    const double l0 = net_.params().rest_length;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int r : hub_robot_) {
      const Eigen::Vector3d d = state_.hub - p[static_cast<std::size_t>(r)];
      const double len = d.norm();
      if (!(len > l0)) continue;
      const Eigen::Vector3d u = d / len;
      const Eigen::Matrix3d K =
          k * ((1.0 - l0 / len) * Eigen::Matrix3d::Identity() + (l0 / len) * u * u.transpose());
      H += K;
      rhs += K * v[static_cast<std::size_t>(r)];
    }
    if (H.norm() > 0.0) {
      H += 1e-12 * k * Eigen::Matrix3d::Identity();
      state_.hub_velocity = H.ldlt().solve(rhs);
    }
    vel_[0] = state_.hub_velocity;
  }
  for (auto& f : state_.on_robot) f.setZero();
  const auto edges = net_.edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto a = static_cast<std::size_t>(edges[e][0]);
    const auto b = static_cast<std::size_t>(edges[e][1]);
    const Eigen::Vector3d d = nodes_[b] - nodes_[a];
    const double len = d.norm();
    state_.length[e] = len;
    const double rate = len > 0.0 ? d.dot(vel_[b] - vel_[a]) / len : 0.0;
    const double t = net_.tension(len, rate);
    state_.tension[e] = t;
    if (t == 0.0) continue;
    const Eigen::Vector3d pull = (t / len) * d;  // on a, towards b
    if (a > 0) state_.on_robot[a - 1] += pull;
    if (b > 0) state_.on_robot[b - 1] -= pull;
  }
  return state_;
}

}  // namespace cliffhop::formation
