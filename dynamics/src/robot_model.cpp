#include "cliffhop/dynamics/robot_model.hpp"

#include <algorithm>
#include <cmath>

#include "cliffhop/core/constants.hpp"

namespace cliffhop::dynamics {

Eigen::Vector3d RobotModel::axisError(const Eigen::Quaterniond& q_WB,
                                      const Eigen::Vector3d& axis_W) {
  const double n = axis_W.norm();
  if (!(n > 0.0)) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d d_B = q_WB.conjugate() * (axis_W / n);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d cross = z.cross(d_B);
  const double s = cross.norm();
  const double c = z.dot(d_B);
  const double angle = std::atan2(s, c);
  if (s < 1e-12) {
    // Aligned (no error) or exactly opposite (any perpendicular axis will do: take body x).
    return c > 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(angle, 0.0, 0.0);
  }
  return (angle / s) * cross;
}

Eigen::Vector3d RobotModel::controlTorque(const RobotState& s, const RobotCommand& c) const {
  const AttitudeGains& k = params_.attitude;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  switch (c.mode) {
    case AttitudeMode::kHoldAttitude:
      tau = k.kp * axisError(s.q_WB, c.axis_W) - k.kd * s.w_B;
      break;
    case AttitudeMode::kTrackRate:
      tau = k.kd * (c.rate_B - s.w_B);
      break;
    case AttitudeMode::kTrackBoth:
      tau = k.kp * axisError(s.q_WB, c.axis_W) + k.kd * (c.rate_B - s.w_B);
      break;
  }
  const ReactionWheelParams& w = params_.wheels;
  for (int i = 0; i < 3; ++i) {
    tau(i) = std::clamp(tau(i), -w.torque_max, w.torque_max);
    // The wheel gains momentum -tau; at its limit it cannot take more the same way.
    const double h_next_sign = -tau(i);
    if (std::abs(s.h_B(i)) >= w.momentum_max && h_next_sign * s.h_B(i) > 0.0) tau(i) = 0.0;
  }
  return tau;
}

double RobotModel::thrust(const RobotState& s, const RobotCommand& c) const {
  if (s.mass <= params_.dryMass()) return 0.0;
  return std::clamp(c.thrust, 0.0, params_.thruster.thrust_max);
}

void RobotModel::derivative(const RobotState::Vector& x, const RobotCommand& c,
                            RobotState::Vector& dxdt) const {
  using O = RobotState::Offset;
  const RobotState s = RobotState::unpack(x);
  const double T = thrust(s, c);
  const Eigen::Vector3d f_W = s.q_WB * Eigen::Vector3d(0.0, 0.0, T);
  const Eigen::Vector3d tau = controlTorque(s, c);

  dxdt.segment<3>(O::kP) = s.v_W;
  dxdt.segment<3>(O::kV) = f_W / s.mass + gravity_.acceleration(s.p_W);

  // q' = 1/2 q (x) (0, w), on the raw (unnormalised) quaternion, with a term that pulls its
  // norm back to 1 so that integration error does not accumulate off the unit sphere.
  const Eigen::Quaterniond q(x(O::kQ), x(O::kQ + 1), x(O::kQ + 2), x(O::kQ + 3));
  const Eigen::Quaterniond wq(0.0, s.w_B.x(), s.w_B.y(), s.w_B.z());
  const Eigen::Quaterniond qdot = q * wq;
  const double drift = 1.0 - q.squaredNorm();
  constexpr double kNormGain = 1.0;  // [1/s]
  dxdt(O::kQ) = 0.5 * qdot.w() + kNormGain * drift * q.w();
  dxdt(O::kQ + 1) = 0.5 * qdot.x() + kNormGain * drift * q.x();
  dxdt(O::kQ + 2) = 0.5 * qdot.y() + kNormGain * drift * q.y();
  dxdt(O::kQ + 3) = 0.5 * qdot.z() + kNormGain * drift * q.z();

  // Sphere: I = J * identity. d/dt(J w + h) = -w x (J w + h), h' = -tau.
  const double J = params_.inertia;
  dxdt.segment<3>(O::kW) = (tau - s.w_B.cross(J * s.w_B + s.h_B)) / J;
  dxdt(O::kM) = -T / (params_.thruster.isp * kStandardGravity);
  dxdt.segment<3>(O::kH) = -tau;
}

}  // namespace cliffhop::dynamics
