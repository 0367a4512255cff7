#include "cliffhop/dynamics/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cliffhop/core/constants.hpp"

namespace cliffhop::dynamics {
namespace {

RobotModel marsModel() { return RobotModel(RobotParams{}, GravityField::uniform(3.71)); }

RobotState restingState() {
  RobotState s;
  s.mass = 3.0;
  return s;
}

TEST(RobotModel, ThrustAlongBodyZAndMassFlow) {
  const RobotModel m = marsModel();
  RobotState s = restingState();
  // Tilt the body 30 degrees about x: thrust must follow body +z.
  s.q_WB = Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitX());
  RobotCommand c;
  c.thrust = 12.0;
  c.axis_W = s.q_WB * Eigen::Vector3d::UnitZ();  // already aligned: no torque
  RobotState::Vector dx;
  m.derivative(s.pack(), c, dx);
  const Eigen::Vector3d a = dx.segment<3>(RobotState::kV);
  const Eigen::Vector3d expect =
      12.0 / 3.0 * (s.q_WB * Eigen::Vector3d::UnitZ()) + Eigen::Vector3d(0, 0, -3.71);
  EXPECT_NEAR((a - expect).norm(), 0.0, 1e-12);
  EXPECT_NEAR(dx(RobotState::kM), -12.0 / (340.2 * kStandardGravity), 1e-15);
  EXPECT_NEAR(dx.segment<3>(RobotState::kW).norm(), 0.0, 1e-12);
}

TEST(RobotModel, ThrustIsClampedAndStopsWhenDry) {
  const RobotModel m = marsModel();
  RobotState s = restingState();
  RobotCommand c;
  c.thrust = 100.0;
  EXPECT_DOUBLE_EQ(m.thrust(s, c), m.params().thruster.thrust_max);
  c.thrust = -5.0;
  EXPECT_DOUBLE_EQ(m.thrust(s, c), 0.0);
  c.thrust = 10.0;
  s.mass = m.params().dryMass();
  EXPECT_DOUBLE_EQ(m.thrust(s, c), 0.0);
}

TEST(RobotModel, AxisErrorIsTheRotationTakingZOntoTheAxis) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d e = RobotModel::axisError(q, Eigen::Vector3d(1, 0, 1));
  EXPECT_NEAR(e.norm(), kPi / 4, 1e-12);
  // Rotating z by e gives the axis direction.
  const Eigen::Vector3d z = Eigen::AngleAxisd(e.norm(), e.normalized()) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((z - Eigen::Vector3d(1, 0, 1).normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(RobotModel::axisError(q, Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(RobotModel::axisError(q, -Eigen::Vector3d::UnitZ()).norm(), kPi, 1e-12);
}

TEST(RobotModel, PdLawAndWheelLimits) {
  RobotParams p;
  p.wheels.torque_max = 10.0;  // no torque saturation for the first check
  const RobotModel m(p, GravityField::uniform(3.71));
  RobotState s = restingState();
  s.w_B = Eigen::Vector3d(0.1, 0, 0);
  RobotCommand c;
  c.axis_W = Eigen::Vector3d(0, 1, 1);  // 45 degrees about -x from body z
  c.mode = AttitudeMode::kHoldAttitude;
  const Eigen::Vector3d e = RobotModel::axisError(s.q_WB, c.axis_W);
  EXPECT_NEAR((m.controlTorque(s, c) - (p.attitude.kp * e - p.attitude.kd * s.w_B)).norm(), 0,
              1e-12);

  c.mode = AttitudeMode::kTrackRate;
  c.rate_B = Eigen::Vector3d(0, 0.5, 0);
  EXPECT_NEAR((m.controlTorque(s, c) - p.attitude.kd * (c.rate_B - s.w_B)).norm(), 0, 1e-12);

  // Torque saturation per axis.
  const RobotModel limited(RobotParams{}, GravityField::uniform(3.71));
  c.mode = AttitudeMode::kHoldAttitude;
  c.axis_W = Eigen::Vector3d(0, 1, 0);  // 90 degrees away
  const Eigen::Vector3d tau = limited.controlTorque(s, c);
  EXPECT_NEAR(tau.cwiseAbs().maxCoeff(), RobotParams{}.wheels.torque_max, 1e-15);

  // A saturated wheel cannot absorb more momentum the same way: tau_x < 0 would push h_x up.
  s.h_B = Eigen::Vector3d(RobotParams{}.wheels.momentum_max, 0, 0);
  s.w_B.setZero();
  const Eigen::Vector3d tau2 = limited.controlTorque(s, c);
  EXPECT_EQ(tau2.x(), 0.0);
}

TEST(RobotModel, WheelsExchangeMomentumWithTheBody) {
  // Without external torque the total angular momentum J w + h in the body frame changes only
  // by rotation: d/dt (J w + h) = -w x (J w + h). Check the right-hand side satisfies it.
  const RobotModel m = marsModel();
  RobotState s = restingState();
  s.w_B = Eigen::Vector3d(0.2, -0.1, 0.3);
  s.h_B = Eigen::Vector3d(0.01, 0.02, -0.01);
  RobotCommand c;
  c.axis_W = Eigen::Vector3d(1, 0, 0.2);
  RobotState::Vector dx;
  m.derivative(s.pack(), c, dx);
  const double J = m.params().inertia;
  const Eigen::Vector3d H = J * s.w_B + s.h_B;
  const Eigen::Vector3d dH = J * dx.segment<3>(RobotState::kW) + dx.segment<3>(RobotState::kH);
  EXPECT_NEAR((dH + s.w_B.cross(H)).norm(), 0.0, 1e-14);
}

TEST(RobotModel, QuaternionRateMatchesBodyRate) {
  const RobotModel m = marsModel();
  RobotState s = restingState();
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  s.w_B = Eigen::Vector3d(0.4, -0.2, 0.7);
  RobotCommand c;
  c.mode = AttitudeMode::kTrackRate;
  c.rate_B = s.w_B;  // no torque
  RobotState::Vector dx;
  m.derivative(s.pack(), c, dx);
  // Finite step of the exact rotation: q(t + h) = q exp(w h / 2).
  const double h = 1e-6;
  const Eigen::Quaterniond q2 =
      s.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(s.w_B.norm() * h, s.w_B.normalized()));
  const Eigen::Vector4d fd = (q2.coeffs() - s.q_WB.coeffs()) / h;  // (x, y, z, w)
  EXPECT_NEAR(fd(3), dx(RobotState::kQ), 1e-6);
  EXPECT_NEAR(fd(0), dx(RobotState::kQ + 1), 1e-6);
  EXPECT_NEAR(fd(1), dx(RobotState::kQ + 2), 1e-6);
  EXPECT_NEAR(fd(2), dx(RobotState::kQ + 3), 1e-6);
}

TEST(RobotState, PackUnpackRoundTrip) {
  RobotState s;
  s.p_W = {1, 2, 3};
  s.v_W = {-1, 0.5, 2};
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()));
  s.w_B = {0.1, 0.2, 0.3};
  s.mass = 2.5;
  s.h_B = {0.01, 0, -0.02};
  const RobotState t = RobotState::unpack(s.pack());
  EXPECT_EQ(t.p_W, s.p_W);
  EXPECT_EQ(t.v_W, s.v_W);
  EXPECT_NEAR(t.q_WB.angularDistance(s.q_WB), 0.0, 1e-15);
  EXPECT_EQ(t.mass, s.mass);
  EXPECT_EQ(t.h_B, s.h_B);
}

}  // namespace
}  // namespace cliffhop::dynamics
