#include "cliffhop/dynamics/landing_guidance.hpp"

#include <algorithm>
#include <cmath>

#include "cliffhop/core/constants.hpp"

namespace cliffhop::dynamics {

namespace {
constexpr double kOff = 1e-9;  // thrust below this is off [N]

// Cubic Hermite between (x0, d0) at u = 0 and (x1, d1) at u = 1, the slopes scaled by h.
Eigen::Vector3d hermite(const Eigen::Vector3d& x0, const Eigen::Vector3d& d0,
                        const Eigen::Vector3d& x1, const Eigen::Vector3d& d1, double h, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * x0 + (u3 - 2 * u2 + u) * h * d0 + (3 * u2 - 2 * u3) * x1 +
         (u3 - u2) * h * d1;
}
}  // namespace

LandingGuidance::LandingGuidance(const RobotModel& model, const std::vector<ThrustNode>& nodes,
                                 const Eigen::Vector3d& start_W, double mass0,
                                 const Eigen::Vector3d& target_W, GuidanceOptions options)
    : target_W_(target_W), thrust_max_(model.params().thruster.thrust_max), o_(options) {
  o_.substeps = std::max(o_.substeps, 1);
  const double flow = 1.0 / (model.params().thruster.isp * kStandardGravity);
  const GravityField& g = model.gravity();
  Eigen::Vector3d p = start_W, v = Eigen::Vector3d::Zero();
  double m = mass0;
  const auto thrustAt = [&](std::size_t k, double t) {
    const ThrustNode& a = nodes[k];
    const ThrustNode& b = nodes[k + 1];
    const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
    return Eigen::Vector3d((1 - u) * a.thrust_W + u * b.thrust_W);
  };
  const double t0 = nodes.empty() ? 0.0 : nodes.front().t;
  samples_.push_back(
      {t0, p, v,
       g.acceleration(p) + (nodes.empty() ? Eigen::Vector3d::Zero()
                                          : Eigen::Vector3d(nodes.front().thrust_W / m))});
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    const double ta = nodes[k].t, tb = nodes[k + 1].t;
    if (!(tb > ta)) continue;
    if (nodes[k].thrust_W.norm() > kOff || nodes[k + 1].thrust_W.norm() > kOff) {
      burns_.push_back({ta, tb});
    }
    const double h = (tb - ta) / o_.substeps;
    // (p, v, m)' = (v, T/m + g, -|T| flow)
    struct D {
      Eigen::Vector3d dp, dv;
      double dm;
    };
    const auto f = [&](double t, const Eigen::Vector3d& pp, const Eigen::Vector3d& vv, double mm) {
      const Eigen::Vector3d T = thrustAt(k, t);
      return D{vv, T / mm + g.acceleration(pp), -T.norm() * flow};
    };
    // Where the thrust jumps (a burn's end, a braking burn's start), the last sample holds the
    // acceleration of the interval before: the interval's own starts it again, else the
    // velocity's Hermite over its first substep bends with the burn it follows (on Phobos,
    // 0.015 m/s just after a 25 ms burn: a 0.35 m miss the coast guidance acted on).
    if (const Eigen::Vector3d a0 = f(ta, p, v, m).dv; (a0 - samples_.back().a).norm() > 1e-12) {
      samples_.push_back({ta, p, v, a0});
    }
    for (int i = 0; i < o_.substeps; ++i) {
      const double t = ta + i * h;
      const D k1 = f(t, p, v, m);
      const D k2 = f(t + h / 2, p + h / 2 * k1.dp, v + h / 2 * k1.dv, m + h / 2 * k1.dm);
      const D k3 = f(t + h / 2, p + h / 2 * k2.dp, v + h / 2 * k2.dv, m + h / 2 * k2.dm);
      const D k4 = f(t + h, p + h * k3.dp, v + h * k3.dv, m + h * k3.dm);
      p += h / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
      v += h / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
      m += h / 6 * (k1.dm + 2 * k2.dm + 2 * k3.dm + k4.dm);
      const double t1 = i + 1 == o_.substeps ? tb : t + h;
      samples_.push_back({t1, p, v, f(t1, p, v, m).dv});
    }
  }
  t_f_ = samples_.back().t;
}

std::size_t LandingGuidance::sampleAt(double t) const {
  // The last sample at or before t, and one before the end.
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double v, const Sample& s) { return v < s.t; });
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - samples_.begin() - 1, 0));
  return std::min(i, samples_.size() - 2);
}

Eigen::Vector3d LandingGuidance::interpolate(double t, bool velocity) const {
  if (samples_.size() < 2) return velocity ? samples_.front().v : samples_.front().p;
  const Sample& a = samples_[sampleAt(t)];
  const Sample& b = samples_[sampleAt(t) + 1];
  const double h = b.t - a.t;
  const double u = h > 0.0 ? std::clamp((t - a.t) / h, 0.0, 1.0) : 1.0;
  return velocity ? hermite(a.v, a.a, b.v, b.a, h, u) : hermite(a.p, a.v, b.p, b.v, h, u);
}

Eigen::Vector3d LandingGuidance::position(double t) const { return interpolate(t, false); }

Eigen::Vector3d LandingGuidance::velocity(double t) const { return interpolate(t, true); }

double LandingGuidance::lever(double t) const {
  double g = 0.0;
  for (const Burn& b : burns_) {
    if (b.tb <= t) continue;
    const double u = std::max(t, b.ta);
    g += 0.5 * ((t_f_ - u) * (t_f_ - u) - (t_f_ - b.tb) * (t_f_ - b.tb));
  }
  return g;
}

Eigen::Vector3d LandingGuidance::miss(double t, const RobotState& s) const {
  const double tc = std::clamp(t, samples_.front().t, t_f_);
  return (nominalLanding() - target_W_) + (s.p_W - position(tc)) +
         (s.v_W - velocity(tc)) * (t_f_ - tc);
}

Eigen::Vector3d LandingGuidance::thrust(double t, const Eigen::Vector3d& nominal_W,
                                        const RobotState& s) const {
  const double tn = nominal_W.norm();
  if (!(tn > kOff)) return nominal_W;
  const double g = lever(t);
  if (!(g > 1e-12)) return nominal_W;
  Eigen::Vector3d d = (-s.mass / g) * miss(t, s);
  const double cap = o_.authority * tn;
  if (d.norm() > cap) d *= cap / d.norm();
  Eigen::Vector3d T = nominal_W + d;
  if (T.norm() > thrust_max_) T *= thrust_max_ / T.norm();
  return T;
}

double LandingGuidance::coastThrust(double t, const Eigen::Vector3d& axis_W,
                                    const RobotState& s) const {
  const double left = t_f_ - t;
  if (!(left > o_.coast_cutoff)) return 0.0;
  const double along = -s.mass * miss(t, s).dot(axis_W) / (0.5 * left * left);
  return std::clamp(along, 0.0, o_.authority * thrust_max_);
}

}  // namespace cliffhop::dynamics
