#include "cliffhop/dynamics/thrust_follower.hpp"

#include <algorithm>
#include <cmath>

namespace cliffhop::dynamics {

namespace {
constexpr double kOff = 1e-9;  // thrust below this is off [N]
}  // namespace

ThrustFollower::ThrustFollower(std::vector<ThrustNode> nodes, AttitudeMode mode)
    : nodes_(std::move(nodes)), mode_(mode) {
  for (const ThrustNode& n : nodes_) {
    if (n.thrust_W.norm() > kOff) {
      axis0_ = n.thrust_W.normalized();
      break;
    }
  }
  // Where the next burn will point, seen from each node.
  std::vector<Eigen::Vector3d> upcoming(nodes_.size(), axis0_);
  Eigen::Vector3d next = !nodes_.empty() && nodes_.back().thrust_W.norm() > kOff
                             ? Eigen::Vector3d(nodes_.back().thrust_W.normalized())
                             : Eigen::Vector3d::Zero();
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    const Eigen::Vector3d& T = nodes_[k].thrust_W;
    if (T.norm() > kOff) next = T.normalized();
    upcoming[k] = next;
  }
  // The axis through zero thrust, interval by interval: that of the last burn; in a coast
  // between two burns, a turn from the last burn's direction to the next one's, from rest to
  // rest over the whole coast.
  Eigen::Vector3d last = axis0_;
  std::size_t k = 0;
  while (k < intervals()) {
    const bool off = nodes_[k].thrust_W.norm() <= kOff && nodes_[k + 1].thrust_W.norm() <= kOff;
    if (!off) {
      hold_.push_back({last, last, 0.0, 0.0});
      if (nodes_[k + 1].thrust_W.norm() > kOff) last = nodes_[k + 1].thrust_W.normalized();
      ++k;
      continue;
    }
    std::size_t e = k;  // the coast is intervals k..e-1
    while (e < intervals() && nodes_[e].thrust_W.norm() <= kOff &&
           nodes_[e + 1].thrust_W.norm() <= kOff) {
      ++e;
    }
    const bool between = k > 0 && e < intervals() && upcoming[e].norm() > 0.0;
    const Eigen::Vector3d to = between ? upcoming[e] : last;
    for (std::size_t j = k; j < e; ++j) hold_.push_back({last, to, nodes_[k].t, nodes_[e].t});
    last = to;
    k = e;
  }
}

std::size_t ThrustFollower::interval(double t) const {
  if (intervals() == 0) return 0;
  const auto it = std::upper_bound(nodes_.begin(), nodes_.end(), t,
                                   [](double v, const ThrustNode& n) { return v < n.t; });
  const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - nodes_.begin() - 1, 0));
  return std::min(k, intervals() - 1);
}

Eigen::Vector3d ThrustFollower::thrust(std::size_t k, double t) const {
  if (intervals() == 0) return Eigen::Vector3d::Zero();
  const ThrustNode& na = nodes_[k];
  const ThrustNode& nb = nodes_[k + 1];
  const double span = nb.t - na.t;
  const double u = span > 0.0 ? std::clamp((t - na.t) / span, 0.0, 1.0) : 1.0;
  return (1 - u) * na.thrust_W + u * nb.thrust_W;
}

Eigen::Vector3d ThrustFollower::takeOffAxis(const RobotState& s) const {
  if (intervals() == 0) return axis0_;
  const RobotCommand c = command(0, nodes_.front().t, s);
  return c.thrust > kOff ? c.axis_W : axis0_;
}

RobotCommand ThrustFollower::command(std::size_t k, double t, const RobotState& s) const {
  RobotCommand c;
  c.mode = mode_;
  if (intervals() == 0) {
    c.thrust = 0.0;
    c.axis_W = axis0_;
    return c;
  }
  Eigen::Vector3d T = thrust(k, t);
  if (guidance_ && T.norm() > kOff) T = guidance_->thrust(t, T, s);
  c.thrust = T.norm();
  if (c.thrust > kOff) {
    c.axis_W = T / c.thrust;
  } else {
    const Hold& h = hold_[k];
    const double span = h.t1 - h.t0;
    const Eigen::Vector3d n = h.from.cross(h.to);
    if (span > 0.0 && n.norm() > 1e-12) {
      // A smoothstep w(u) = 3u^2 - 2u^3 of the angle about n: the body starts and ends at rest.
      const double u = std::clamp((t - h.t0) / span, 0.0, 1.0);
      const double w = u * u * (3.0 - 2.0 * u), w_dot = 6.0 * u * (1.0 - u) / span;
      const double angle = std::atan2(n.norm(), h.from.dot(h.to));
      const Eigen::Vector3d axis = n.normalized();
      c.axis_W = std::cos(w * angle) * h.from + std::sin(w * angle) * axis.cross(h.from);
      c.rate_B = s.q_WB.conjugate() * (angle * w_dot * axis);
    } else {
      c.axis_W = h.to;
    }
    if (guidance_) c.thrust = guidance_->coastThrust(t, s.q_WB * Eigen::Vector3d::UnitZ(), s);
    return c;
  }
  const double dt = 1e-4 * (nodes_[k + 1].t - nodes_[k].t);
  if (dt > 0.0) {
    const Eigen::Vector3d T1 = thrust(k, t + dt), T0 = thrust(k, t - dt);
    if (T1.norm() > kOff && T0.norm() > kOff) {
      const Eigen::Vector3d w_W = c.axis_W.cross((T1.normalized() - T0.normalized()) / (2 * dt));
      c.rate_B = s.q_WB.conjugate() * w_W;
    }
  }
  return c;
}

}  // namespace cliffhop::dynamics
