#pragma once
// Test support shared by the hop tests: a hop on Mars from rest at the origin of a flat vertical
// wall (the robot touching it) to a target centre.

#include <Eigen/Core>

#include "cliffhop/hop/hop_request.hpp"

namespace cliffhop::hop::test {

inline HopRequest marsHop(const Eigen::Vector3d& target) {
  HopRequest r;
  r.start_W = Eigen::Vector3d(0, r.robot.radius(), 0);
  r.target_W = target;
  return r;
}

}  // namespace cliffhop::hop::test
