#pragma once
/// \file robot_model.hpp
/// Equations of motion of one robot in flight: a rigid sphere in 6 DOF with a thruster along
/// body +z, the mass falling as dm/dt = -|T|/(Isp g0), and 3-axis reaction wheels with torque
/// and momentum limits, driven by the PD law of eq. 1.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cliffhop/dynamics/gravity.hpp"
#include "cliffhop/dynamics/robot_params.hpp"
#include "cliffhop/dynamics/robot_state.hpp"

namespace cliffhop::dynamics {

/// The two modes of the paper's attitude law (Sec. III-B), and both together.
enum class AttitudeMode {
  kHoldAttitude,  ///< tau = Kp e - Kd w: keep the commanded attitude (hops on level ground)
  kTrackRate,     ///< tau = Kd (w_des - w): follow a commanded body rate (hops up a wall)
  kTrackBoth,     ///< tau = Kp e + Kd (w_des - w): follow a moving thrust direction
};

/// What the robot is told to do at one instant.
struct RobotCommand {
  double thrust{0.0};  ///< commanded thrust magnitude, clamped to [0, T_max] [N]
  /// Desired direction of body +z (the thrust axis) in the wall frame; need not be unit.
  Eigen::Vector3d axis_W{0.0, 0.0, 1.0};
  Eigen::Vector3d rate_B{Eigen::Vector3d::Zero()};  ///< desired body rate [rad/s]
  AttitudeMode mode{AttitudeMode::kTrackBoth};
};

/// Right-hand side of one robot's flight dynamics.
class RobotModel {
 public:
  RobotModel(const RobotParams& params, const GravityField& gravity)
      : params_(params), gravity_(gravity) {}

  /// Attitude error as a rotation vector in the body frame [rad]: the smallest rotation taking
  /// body +z onto \p axis_W. Zero when aligned; its norm is the angle.
  [[nodiscard]] static Eigen::Vector3d axisError(const Eigen::Quaterniond& q_WB,
                                                 const Eigen::Vector3d& axis_W);

  /// Wheel torque on the body after the PD law (eq. 1) and the torque and momentum limits of
  /// the wheels [N m]. A wheel at its momentum limit cannot push further the same way.
  [[nodiscard]] Eigen::Vector3d controlTorque(const RobotState& s, const RobotCommand& c) const;

  /// Thrust actually produced [N]: the command clamped to [0, T_max], zero once the propellant
  /// is spent (mass at the dry mass).
  [[nodiscard]] double thrust(const RobotState& s, const RobotCommand& c) const;

  /// dx/dt for the packed state \p x under command \p c.
  void derivative(const RobotState::Vector& x, const RobotCommand& c,
                  RobotState::Vector& dxdt) const;

  [[nodiscard]] const RobotParams& params() const { return params_; }
  [[nodiscard]] const GravityField& gravity() const { return gravity_; }

 private:
  RobotParams params_;
  GravityField gravity_;
};

}  // namespace cliffhop::dynamics
