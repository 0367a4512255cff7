#include "cliffhop/dynamics/thrust_follower.hpp"

#include <algorithm>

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
  // The axis held through zero thrust, interval by interval: that of the last burn, or the
  // next burn's during a coast before one.
  Eigen::Vector3d last = axis0_;
  for (std::size_t k = 0; k < intervals(); ++k) {
    const ThrustNode& na = nodes_[k];
    const ThrustNode& nb = nodes_[k + 1];
    if (nb.t <= na.t) {  // an empty interval changes nothing
      hold_axis_.push_back(last);
      continue;
    }
    if (na.thrust_W.norm() <= kOff && nb.thrust_W.norm() <= kOff && upcoming[k + 1].norm() > 0.0) {
      last = upcoming[k + 1];
    }
    hold_axis_.push_back(last);
    if (nb.thrust_W.norm() > kOff) last = nb.thrust_W.normalized();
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

RobotCommand ThrustFollower::command(std::size_t k, double t, const RobotState& s) const {
  RobotCommand c;
  c.mode = mode_;
  if (intervals() == 0) {
    c.thrust = 0.0;
    c.axis_W = axis0_;
    return c;
  }
  const Eigen::Vector3d T = thrust(k, t);
  c.thrust = T.norm();
  c.axis_W = c.thrust > kOff ? Eigen::Vector3d(T / c.thrust) : hold_axis_[k];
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
