#include "cliffhop/hop/hop_replay.hpp"

#include <algorithm>
#include <cmath>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/dynamics/integrator.hpp"
#include "cliffhop/dynamics/thrust_follower.hpp"

namespace cliffhop::hop {
HopReplay replayHop(const HopSolution& solution, const HopRequest& request,
                    const ReplayOptions& options) {
  HopReplay out;
  if (solution.nodes.size() < 2) {
    out.message = "the solution has no trajectory to replay";
    return out;
  }
  const dynamics::RobotModel model(request.robot, request.gravity);
  using Vec = dynamics::RobotState::Vector;

  dynamics::RobotState s0;
  s0.p_W = options.start_W.value_or(request.start_W);
  s0.mass = request.takeoffMass();
  dynamics::ThrustFollower follower(solution.thrustProfile(), options.mode);
  if (options.guided) {
    follower.guide(dynamics::LandingGuidance(model, follower.nodes(), request.start_W, s0.mass,
                                             request.target_W, options.guidance));
  }
  s0.q_WB = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), follower.takeOffAxis(s0));

  Vec x = s0.pack();
  double next_sample = 0.0;
  auto record = [&](double t, const Vec& xv) {
    const dynamics::RobotState s = dynamics::RobotState::unpack(xv);
    dynamics::RobotCommand c;
    const Eigen::Vector3d T = solution.thrustAt(t);
    c.thrust = T.norm();
    if (c.thrust > 1e-9) {
      const double err =
          std::acos(std::clamp((s.q_WB * Eigen::Vector3d::UnitZ()).dot(T / c.thrust), -1.0, 1.0));
      out.max_pointing_error_deg = std::max(out.max_pointing_error_deg, err / kDegToRad);
    }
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

  dynamics::Dopri5<Vec> dopri(options.integrator);
  record(0.0, x);
  for (std::size_t k = 0; k + 1 < solution.nodes.size(); ++k) {
    const double ta = solution.nodes[k].t, tb = solution.nodes[k + 1].t;
    if (tb <= ta) continue;
    auto rhs = [&](double t, const Vec& xv, Vec& dx) {
      model.derivative(xv, follower.command(k, t, dynamics::RobotState::unpack(xv)), dx);
    };
    auto observer = [&](double t, const Vec& xv) { record(t, xv); };
    const auto r = dopri.integrate(rhs, ta, x, tb, {}, observer);
    out.steps += r.steps_accepted;
    if (r.status != dynamics::IntegrationStatus::kReachedEnd) {
      out.message = std::string("integration stopped: ") + toString(r.status);
      return out;
    }
    x = r.x;
  }
  const dynamics::RobotState sf = dynamics::RobotState::unpack(x);
  out.ok = true;
  out.landing_error = (sf.p_W - request.target_W).norm();
  out.propellant = request.takeoffMass() - sf.mass;
  out.touchdown_speed = sf.v_W.norm();
  return out;
}

}  // namespace cliffhop::hop
