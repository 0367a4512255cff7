#pragma once
/// \file thrust_node.hpp
/// One node of a thrust profile: the thrust vector at a time since take-off; a profile is
/// linear between its nodes.

#include <Eigen/Core>

namespace cliffhop::dynamics {

/// One node of a thrust profile.
struct ThrustNode {
  double t{0.0};                                      ///< time since take-off [s]
  Eigen::Vector3d thrust_W{Eigen::Vector3d::Zero()};  ///< thrust vector [N]
};

}  // namespace cliffhop::dynamics
