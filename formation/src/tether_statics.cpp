#include "cliffhop/formation/tether_statics.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::formation {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// component / capacity, 0 for a component <= 0, +inf for a positive one on no capacity.
double demand(double component, double capacity) {
  if (!(component > 0.0)) return 0.0;
  return capacity > 0.0 ? component / capacity : kInf;
}

void checkMassAndGravity(double robot_mass, double gravity) {
  if (!(std::isfinite(robot_mass) && robot_mass > 0.0)) {
    throw InputError("must be > 0 kg, got " + formatNumber(robot_mass), "robot.mass_kg");
  }
  if (!(std::isfinite(gravity) && gravity > 0.0)) {
    throw InputError("must be > 0 m/s^2, got " + formatNumber(gravity),
                     "body.surface_gravity_m_s2");
  }
}

/// The free nodes of a solve and where their unknowns sit.
struct FreeNodes {
  std::vector<int> node_of;   // unknown block -> node
  std::vector<int> block_of;  // node -> unknown block, -1 when fixed
};

FreeNodes freeNodes(const TetherNetwork& net, RobotMask anchored) {
  FreeNodes f;
  f.block_of.assign(static_cast<std::size_t>(net.nodes()), -1);
  auto add = [&](int node) {
    f.block_of[static_cast<std::size_t>(node)] = static_cast<int>(f.node_of.size());
    f.node_of.push_back(node);
  };
  if (net.hasHub()) add(0);
  for (int r = 0; r < net.robots(); ++r) {
    if (!contains(anchored, r)) add(r + 1);
  }
  return f;
}

/// Energy, net forces on the free nodes (minus the gradient) and, when \p hessian is given, the
/// Hessian of the energy in the free unknowns.
struct Evaluation {
  double energy{0.0};
  Eigen::VectorXd force;  // net force on each free node, stacked
  double residual{0.0};   // largest |force| of a node
};

Evaluation evaluate(const TetherNetwork& net, const FreeNodes& free,
                    const std::vector<Eigen::Vector3d>& nodes, double weight,
                    Eigen::MatrixXd* hessian) {
  const TetherParams& p = net.params();
  const auto n = static_cast<Eigen::Index>(3 * free.node_of.size());
  Evaluation ev;
  ev.force = Eigen::VectorXd::Zero(n);
  if (hessian) hessian->setZero(n, n);
  for (std::size_t b = 0; b < free.node_of.size(); ++b) {
    const int node = free.node_of[b];
    if (node == 0) continue;  // the hub is massless
    ev.energy += weight * nodes[static_cast<std::size_t>(node)].z();
    ev.force[static_cast<Eigen::Index>(3 * b + 2)] -= weight;
  }
  const auto edges = net.edges();
  for (const auto& e : edges) {
    const Eigen::Vector3d d =
        nodes[static_cast<std::size_t>(e[1])] - nodes[static_cast<std::size_t>(e[0])];
    const double len = d.norm();
    if (!(len > p.rest_length)) continue;  // slack: no force, no stiffness
    const double stretch = len - p.rest_length;
    ev.energy += 0.5 * p.stiffness * stretch * stretch;
    const Eigen::Vector3d u = d / len;
    const Eigen::Vector3d pull = p.stiffness * stretch * u;  // on node e[0], towards e[1]
    const int ba = free.block_of[static_cast<std::size_t>(e[0])];
    const int bb = free.block_of[static_cast<std::size_t>(e[1])];
    if (ba >= 0) ev.force.segment<3>(3 * ba) += pull;
    if (bb >= 0) ev.force.segment<3>(3 * bb) -= pull;
    if (hessian) {
      // d^2/dd^2 of k (|d| - L0)^2 / 2 = k [I - (L0 / L) (I - u u^T)]
      const Eigen::Matrix3d uu = u * u.transpose();
      const Eigen::Matrix3d K =
          p.stiffness * (Eigen::Matrix3d::Identity() -
                         (p.rest_length / len) * (Eigen::Matrix3d::Identity() - uu));
      if (ba >= 0) hessian->block<3, 3>(3 * ba, 3 * ba) += K;
      if (bb >= 0) hessian->block<3, 3>(3 * bb, 3 * bb) += K;
      if (ba >= 0 && bb >= 0) {
        hessian->block<3, 3>(3 * ba, 3 * bb) -= K;
        hessian->block<3, 3>(3 * bb, 3 * ba) -= K;
      }
    }
  }
  for (std::size_t b = 0; b < free.node_of.size(); ++b) {
    ev.residual =
        std::max(ev.residual, ev.force.segment<3>(static_cast<Eigen::Index>(3 * b)).norm());
  }
  return ev;
}

/// The start: the hub at the robots' centroid, each hanging robot below the nodes it hangs
/// from (breadth first from the anchors), by a rest length plus its own weight's stretch.
void initialGuess(const TetherNetwork& net, const FreeNodes& free, RobotMask anchored,
                  double weight, std::vector<Eigen::Vector3d>& nodes) {
  nodes = net.stanceNodes();
  std::vector<bool> placed(nodes.size(), false);
  placed[0] = net.hasHub();
  for (int r = 0; r < net.robots(); ++r)
    placed[static_cast<std::size_t>(r + 1)] = contains(anchored, r);
  const double drop = net.params().rest_length + weight / net.params().stiffness;
  const auto edges = net.edges();
  for (bool progress = true; progress;) {
    progress = false;
    std::vector<std::size_t> now;
    for (int node : free.node_of) {
      const auto i = static_cast<std::size_t>(node);
      if (placed[i]) continue;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double lowest = kInf;
      int count = 0;
      for (const auto& e : edges) {
        const int other = e[0] == node ? e[1] : (e[1] == node ? e[0] : -1);
        if (other < 0 || !placed[static_cast<std::size_t>(other)]) continue;
        sum += nodes[static_cast<std::size_t>(other)];
        lowest = std::min(lowest, nodes[static_cast<std::size_t>(other)].z());
        ++count;
      }
      if (count == 0) continue;
      const Eigen::Vector3d mean = sum / count;
      nodes[i] = Eigen::Vector3d(mean.x(), mean.y(), std::min(nodes[i].z(), lowest - drop));
      now.push_back(i);
    }
    for (std::size_t i : now) placed[i] = true;
    progress = !now.empty();
  }
}

}  // namespace

double GripCapacity::utilisation(const Eigen::Vector3d& f) const {
  const double norm = f.norm();
  if (norm == 0.0) return 0.0;
  if (!std::isfinite(norm)) return kInf;
  const double out = f.y();
  if (std::isinf(cone)) {
    return demand(std::hypot(f.x(), f.z()), shear) + demand(out, pull_off);
  }
  // Hooks dragged down the wall: terrain::capacityAlong in force form.
  const double down = -f.z();
  const double lateral = std::abs(f.x());
  const double eps = 1e-12 * norm;
  if (std::abs(down) <= eps && lateral <= eps) return demand(out, pull_off);
  if (down <= 0.0 || lateral > cone * down) return kInf;
  return demand(down, shear) + demand(out, pull_off);
}

const char* toString(StaticsStatus s) noexcept {
  switch (s) {
    case StaticsStatus::kConverged:
      return "converged";
    case StaticsStatus::kOverStretched:
      return "over_stretched";
    case StaticsStatus::kNotConverged:
      return "not_converged";
    case StaticsStatus::kNoAnchors:
      return "no_anchors";
  }
  return "?";
}

const char* toString(CascadeStatus s) noexcept {
  switch (s) {
    case CascadeStatus::kStable:
      return "stable";
    case CascadeStatus::kFalls:
      return "falls";
    case CascadeStatus::kOverStretched:
      return "over_stretched";
    case CascadeStatus::kNotConverged:
      return "not_converged";
  }
  return "?";
}

StaticsSolution solveStatics(const TetherNetwork& net, RobotMask anchored, double robot_mass,
                             double gravity, const StaticsOptions& options) {
  checkMassAndGravity(robot_mass, gravity);
  const int robots = net.robots();
  anchored &= allRobots(robots);
  StaticsSolution sol;
  sol.anchored = anchored;
  const double weight = robot_mass * gravity;
  const FreeNodes free = freeNodes(net, anchored);
  initialGuess(net, free, anchored, weight, sol.nodes);
  if (anchored == 0) {
    sol.status = StaticsStatus::kNoAnchors;
  } else if (free.node_of.empty()) {
    sol.status = StaticsStatus::kConverged;
  } else {
    // Levenberg–Marquardt on the force residual with the energy's Hessian as Jacobian:
    // (H + mu I) dx = F; accept when the energy or the residual goes down.
    const auto n = static_cast<Eigen::Index>(3 * free.node_of.size());
    Eigen::MatrixXd H(n, n);
    Evaluation ev = evaluate(net, free, sol.nodes, weight, &H);
    double mu = 1e-9 * net.params().stiffness;
    std::vector<Eigen::Vector3d> trial = sol.nodes;
    Eigen::MatrixXd H_trial(n, n);
    sol.status = StaticsStatus::kNotConverged;
    for (int it = 0; it < options.max_iterations; ++it) {
      if (ev.residual <= options.force_tol) {
        sol.status = StaticsStatus::kConverged;
        break;
      }
      ++sol.iterations;
      Eigen::MatrixXd A = H;
      A.diagonal().array() += mu;
      const Eigen::VectorXd dx = A.ldlt().solve(ev.force);
      for (std::size_t b = 0; b < free.node_of.size(); ++b) {
        trial[static_cast<std::size_t>(free.node_of[b])] =
            sol.nodes[static_cast<std::size_t>(free.node_of[b])] +
            dx.segment<3>(static_cast<Eigen::Index>(3 * b));
      }
      Evaluation ev_trial = evaluate(net, free, trial, weight, &H_trial);
      const bool better =
          dx.allFinite() && (ev_trial.energy < ev.energy || ev_trial.residual < ev.residual);
      if (better) {
        sol.nodes.swap(trial);
        trial = sol.nodes;
        ev = std::move(ev_trial);
        H.swap(H_trial);
        mu = std::max(mu / 10.0, 1e-15 * net.params().stiffness);
      } else {
        mu = mu * 8.0 + 1e-9 * net.params().stiffness;
      }
    }
    if (ev.residual <= options.force_tol) sol.status = StaticsStatus::kConverged;
    sol.residual = ev.residual;
  }

  // Tensions and the anchors' loads.
  const auto edges = net.edges();
  sol.tensions.resize(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) sol.tensions[e] = net.tether(e, sol.nodes).tension;
  const std::vector<Eigen::Vector3d> pulls = net.nodeForces(sol.nodes);
  sol.wall_forces.assign(static_cast<std::size_t>(robots), Eigen::Vector3d::Zero());
  sol.contact_forces.assign(static_cast<std::size_t>(robots), Eigen::Vector3d::Zero());
  for (int r = 0; r < robots; ++r) {
    if (!contains(anchored, r)) continue;
    const auto i = static_cast<std::size_t>(r);
    sol.wall_forces[i] = pulls[i + 1] + Eigen::Vector3d(0.0, 0.0, -weight);
    sol.contact_forces[i] = -sol.wall_forces[i];
  }
  sol.over_stretched = net.overStretched(sol.nodes);
  if (sol.status == StaticsStatus::kConverged && !sol.over_stretched.empty()) {
    sol.status = StaticsStatus::kOverStretched;
  }
  return sol;
}

CascadeResult solveCascade(const TetherNetwork& net, RobotMask failing,
                           std::span<const GripCapacity> grips, double robot_mass, double gravity,
                           const StaticsOptions& options) {
  const int robots = net.robots();
  if (static_cast<int>(grips.size()) != robots) {
    throw InputError("must give one grip per robot (" + std::to_string(robots) + "), got " +
                         std::to_string(grips.size()),
                     "grips");
  }
  CascadeResult out;
  RobotMask anchored = allRobots(robots) & ~failing;
  for (;;) {
    out.final_state = solveStatics(net, anchored, robot_mass, gravity, options);
    out.utilisation.assign(static_cast<std::size_t>(robots), 0.0);
    const StaticsStatus s = out.final_state.status;
    if (s == StaticsStatus::kNoAnchors) {
      out.status = CascadeStatus::kFalls;
      return out;
    }
    if (s == StaticsStatus::kNotConverged) {
      out.status = CascadeStatus::kNotConverged;
      return out;
    }
    if (s == StaticsStatus::kOverStretched) {
      out.status = CascadeStatus::kOverStretched;
      return out;
    }
    RobotMask newly = 0;
    for (int r = 0; r < robots; ++r) {
      if (!contains(anchored, r)) continue;
      const auto i = static_cast<std::size_t>(r);
      out.utilisation[i] = grips[i].utilisation(out.final_state.wall_forces[i]);
      if (!(out.utilisation[i] <= 1.0)) newly |= robotBit(r);
    }
    if (newly == 0) {
      out.status = CascadeStatus::kStable;
      return out;
    }
    out.released.push_back(newly);
    for (int r = 0; r < robots; ++r) {
      if (contains(newly, r)) out.release_order.push_back(r + 1);
    }
    anchored &= ~newly;
  }
}

}  // namespace cliffhop::formation
