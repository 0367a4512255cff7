#include "cliffhop/dynamics/hop_replay.hpp"

#include <algorithm>
#include <cmath>

#include "cliffhop/core/constants.hpp"

namespace cliffhop::dynamics {
HopReplay replayHop(const HopSolution& solution, const HopRequest& request,
                    const ReplayOptions& options) {
  HopReplay out;
  if (solution.nodes.size() < 2) {
    out.message = "the solution has no trajectory to replay";
    return out;
  }
  const RobotModel model(request.robot, request.gravity);
  using Vec = RobotState::Vector;

  RobotState s0;
  s0.p_W = request.start_W;
  s0.mass = request.takeoffMass();
  Eigen::Vector3d axis0 = Eigen::Vector3d::UnitZ();
  for (const HopNode& n : solution.nodes) {
    if (n.thrust_W.norm() > 1e-9) {
      axis0 = n.thrust_W.normalized();
      break;
    }
  }
  s0.q_WB = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis0);

  // The command from a thrust profile: magnitude, direction (held through zero thrust) and the
  // feed-forward body rate that turns the axis as the direction turns.
  Eigen::Vector3d last_axis = axis0;
  auto commandFrom = [&](const auto& thrust, double t, double dt, const RobotState& s) {
    RobotCommand c;
    c.mode = options.mode;
    const Eigen::Vector3d T = thrust(t);
    c.thrust = T.norm();
    c.axis_W = c.thrust > 1e-9 ? Eigen::Vector3d(T / c.thrust) : last_axis;
    const Eigen::Vector3d T1 = thrust(t + dt), T0 = thrust(t - dt);
    if (T1.norm() > 1e-9 && T0.norm() > 1e-9) {
      const Eigen::Vector3d w_W = c.axis_W.cross((T1.normalized() - T0.normalized()) / (2 * dt));
      c.rate_B = s.q_WB.conjugate() * w_W;
    }
    return c;
  };
  auto command = [&](double t, const RobotState& s) {
    return commandFrom([&](double tt) { return solution.thrustAt(tt); }, t, 1e-6, s);
  };

  Vec x = s0.pack();
  double next_sample = 0.0;
  auto record = [&](double t, const Vec& xv) {
    const RobotState s = RobotState::unpack(xv);
    const RobotCommand c = command(t, s);
    const double err =
        std::acos(std::clamp((s.q_WB * Eigen::Vector3d::UnitZ()).dot(c.axis_W), -1.0, 1.0));
    if (c.thrust > 1e-9)
      out.max_pointing_error_deg = std::max(out.max_pointing_error_deg, err / kDegToRad);
    if (options.sample_interval > 0.0 && t + 1e-12 >= next_sample) {
      ReplaySample r;
      r.t = t;
      r.state = s;
      r.thrust_W = (s.q_WB * Eigen::Vector3d::UnitZ()) * model.thrust(s, c);
      r.wheel_speed = s.h_B / request.robot.wheels.wheel_inertia;
      out.samples.push_back(r);
      next_sample += options.sample_interval;
    }
  };

  // While the engine is off the body turns to where the next burn will point (a braking burn
  // after a coast needs its direction on arrival, not the last burn's).
  std::vector<Eigen::Vector3d> upcoming(solution.nodes.size(), axis0);
  {
    Eigen::Vector3d next = solution.nodes.back().thrust_W.norm() > 1e-9
                               ? Eigen::Vector3d(solution.nodes.back().thrust_W.normalized())
                               : Eigen::Vector3d::Zero();
    for (std::size_t k = solution.nodes.size(); k-- > 0;) {
      const Eigen::Vector3d& T = solution.nodes[k].thrust_W;
      if (T.norm() > 1e-9) next = T.normalized();
      upcoming[k] = next;
    }
  }

  Dopri5<Vec> dopri(options.integrator);
  record(0.0, x);
  for (std::size_t k = 0; k + 1 < solution.nodes.size(); ++k) {
    const double ta = solution.nodes[k].t, tb = solution.nodes[k + 1].t;
    if (tb <= ta) continue;
    // The profile is linear inside the interval: evaluate it from this interval's nodes only.
    const HopNode& na = solution.nodes[k];
    const HopNode& nb = solution.nodes[k + 1];
    auto thrust_in = [&](double t) {
      const double u = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
      return Eigen::Vector3d((1 - u) * na.thrust_W + u * nb.thrust_W);
    };
    if (na.thrust_W.norm() <= 1e-9 && nb.thrust_W.norm() <= 1e-9 && upcoming[k + 1].norm() > 0.0) {
      last_axis = upcoming[k + 1];
    }
    auto rhs = [&](double t, const Vec& xv, Vec& dx) {
      model.derivative(xv, commandFrom(thrust_in, t, 1e-4 * (tb - ta), RobotState::unpack(xv)), dx);
    };
    auto observer = [&](double t, const Vec& xv) { record(t, xv); };
    const auto r = dopri.integrate(rhs, ta, x, tb, {}, observer);
    out.steps += r.steps_accepted;
    if (r.status != IntegrationStatus::kReachedEnd) {
      out.message = std::string("integration stopped: ") + toString(r.status);
      return out;
    }
    x = r.x;
    if (nb.thrust_W.norm() > 1e-9) last_axis = nb.thrust_W.normalized();
  }
  const RobotState sf = RobotState::unpack(x);
  out.ok = true;
  out.landing_error = (sf.p_W - request.target_W).norm();
  out.propellant = request.takeoffMass() - sf.mass;
  out.touchdown_speed = sf.v_W.norm();
  return out;
}

}  // namespace cliffhop::dynamics
