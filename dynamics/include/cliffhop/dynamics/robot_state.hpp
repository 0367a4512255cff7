#pragma once
/// \file robot_state.hpp
/// The 6-DOF state of one hopping robot, and its packing into the 17-vector the integrator
/// advances: position, velocity, attitude quaternion, body rate, mass, wheel momentum.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cliffhop::dynamics {

/// State of one robot in flight.
struct RobotState {
  static constexpr int kSize = 17;  ///< length of the packed vector
  using Vector = Eigen::Matrix<double, kSize, 1>;

  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< centre position in the wall frame [m]
  Eigen::Vector3d v_W{Eigen::Vector3d::Zero()};  ///< velocity in the wall frame [m/s]
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body-to-wall rotation
  Eigen::Vector3d w_B{Eigen::Vector3d::Zero()};  ///< body angular velocity, body frame [rad/s]
  double mass{0.0};                              ///< current mass [kg]
  Eigen::Vector3d h_B{Eigen::Vector3d::Zero()};  ///< reaction-wheel momentum, body frame [N m s]

  /// Offsets of the blocks in the packed vector.
  enum Offset : int { kP = 0, kV = 3, kQ = 6, kW = 10, kM = 13, kH = 14 };

  /// Pack as [p, v, q (w, x, y, z), w, m, h].
  [[nodiscard]] Vector pack() const {
    Vector x;
    x.segment<3>(kP) = p_W;
    x.segment<3>(kV) = v_W;
    x(kQ) = q_WB.w();
    x(kQ + 1) = q_WB.x();
    x(kQ + 2) = q_WB.y();
    x(kQ + 3) = q_WB.z();
    x.segment<3>(kW) = w_B;
    x(kM) = mass;
    x.segment<3>(kH) = h_B;
    return x;
  }

  /// Unpack; the quaternion is normalised.
  [[nodiscard]] static RobotState unpack(const Vector& x) {
    RobotState s;
    s.p_W = x.segment<3>(kP);
    s.v_W = x.segment<3>(kV);
    s.q_WB = Eigen::Quaterniond(x(kQ), x(kQ + 1), x(kQ + 2), x(kQ + 3)).normalized();
    s.w_B = x.segment<3>(kW);
    s.mass = x(kM);
    s.h_B = x.segment<3>(kH);
    return s;
  }
};

}  // namespace cliffhop::dynamics
