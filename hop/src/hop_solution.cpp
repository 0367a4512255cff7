#include "cliffhop/hop/hop_solution.hpp"

#include <algorithm>

namespace cliffhop::hop {

const char* toString(HopStatus s) {
  switch (s) {
    case HopStatus::kOptimal:
      return "optimal";
    case HopStatus::kInfeasible:
      return "infeasible";
    case HopStatus::kEscape:
      return "escape";
    case HopStatus::kNotConverged:
      return "not_converged";
  }
  return "unknown";
}

std::vector<dynamics::ThrustNode> HopSolution::thrustProfile() const {
  std::vector<dynamics::ThrustNode> profile;
  profile.reserve(nodes.size());
  for (const HopNode& n : nodes) profile.push_back({n.t, n.thrust_W});
  return profile;
}

Eigen::Vector3d HopSolution::thrustAt(double t) const {
  if (nodes.empty() || t < nodes.front().t || t > nodes.back().t) return Eigen::Vector3d::Zero();
  // The last node at or before t starts the segment (so a repeated time switches there).
  auto it = std::upper_bound(nodes.begin(), nodes.end(), t,
                             [](double tt, const HopNode& n) { return tt < n.t; });
  if (it == nodes.end()) return nodes.back().thrust_W;
  const HopNode& b = *it;
  const HopNode& a = *(it - 1);
  const double span = b.t - a.t;
  if (span <= 0.0) return b.thrust_W;
  const double s = (t - a.t) / span;
  return (1.0 - s) * a.thrust_W + s * b.thrust_W;
}

}  // namespace cliffhop::hop
