#include "cliffhop/dynamics/hop_shooting.hpp"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/dynamics/hop_collocation.hpp"
#include "cliffhop/dynamics/hop_optimizer.hpp"

namespace cliffhop::dynamics {
namespace {

constexpr int kUnknowns = 6;  // tb, tc (scaled by tau), alpha0, alpha1, beta0, beta1
constexpr double kAngleMax = 0.5 * kPi;
constexpr double kOutMax = 1.2;

Eigen::Vector3d direction(double a, double b) {
  return {std::cos(b) * std::sin(a), std::sin(b), std::cos(b) * std::cos(a)};
}

struct Point {
  double t;
  Eigen::Vector3d p, v;
  double m;
  Eigen::Vector3d thrust;
};

// The shooting problem: simulation, constraint values and their difference Jacobian.
class Shooting {
 public:
  Shooting(const HopRequest& req, const ShootingOptions& opt) : req_(req), opt_(opt) {
    g_ = req.gravity.surfaceGravity();
    L_ = std::max((req.target_W - req.start_W).norm(), req.robot.diameter);
    tau_ = std::sqrt(L_ / g_);
    V_ = L_ / tau_;
    mdot_ = req.robot.thruster.thrust_max / (req.robot.thruster.isp * kStandardGravity);
    tb_max_ = (req.takeoffMass() - req.robot.dryMass()) / mdot_;
    n_ineq_ = 2 + 4 + opt.clearance_samples;
  }

  int numInequality() const { return n_ineq_; }
  double timeScale() const { return tau_; }
  double burnTimeMax() const { return tb_max_; }

  // Simulate the hop of unknowns z; every RK4 node is appended to \p out when given.
  Point simulate(const double* z, std::vector<Point>* out) const {
    const double tb = z[0] * tau_, tc = z[1] * tau_;
    const double T = req_.robot.thruster.thrust_max;
    Point s{0.0, req_.start_W, Eigen::Vector3d::Zero(), req_.takeoffMass(),
            Eigen::Vector3d::Zero()};
    auto thrustAt = [&](double t) {
      const double u = tb > 0.0 ? std::clamp(t / tb, 0.0, 1.0) : 0.0;
      return Eigen::Vector3d(T * direction(z[2] + u * (z[3] - z[2]), z[4] + u * (z[5] - z[4])));
    };
    struct D {
      Eigen::Vector3d dp, dv;
      double dm;
    };
    auto deriv = [&](double t, const Point& x, bool burning) {
      D d;
      d.dp = x.v;
      d.dv = req_.gravity.acceleration(x.p);
      d.dm = 0.0;
      if (burning) {
        d.dv += thrustAt(t) / x.m;
        d.dm = -mdot_;
      }
      return d;
    };
    auto rk4 = [&](Point& x, double h, bool burning) {
      auto add = [](const Point& a, const D& d, double k) {
        Point r = a;
        r.p += k * d.dp;
        r.v += k * d.dv;
        r.m += k * d.dm;
        r.t += k;
        return r;
      };
      const D k1 = deriv(x.t, x, burning);
      const D k2 = deriv(x.t + 0.5 * h, add(x, k1, 0.5 * h), burning);
      const D k3 = deriv(x.t + 0.5 * h, add(x, k2, 0.5 * h), burning);
      const D k4 = deriv(x.t + h, add(x, k3, h), burning);
      x.p += h / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
      x.v += h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
      x.m += h / 6.0 * (k1.dm + 2.0 * k2.dm + 2.0 * k3.dm + k4.dm);
      x.t += h;
    };
    auto emit = [&](const Point& x, bool burning) {
      if (!out) return;
      Point r = x;
      r.thrust = burning ? thrustAt(x.t) : Eigen::Vector3d::Zero();
      out->push_back(r);
    };
    emit(s, true);
    for (int k = 0; k < opt_.burn_steps; ++k) {
      rk4(s, tb / opt_.burn_steps, true);
      emit(s, true);
    }
    const Point burnout = s;
    emit(s, false);
    for (int k = 0; k < opt_.coast_steps; ++k) {
      if (req_.gravity.isUniform()) {
        // Exact in uniform gravity.
        const double t = tc * (k + 1) / opt_.coast_steps;
        const Eigen::Vector3d gv = req_.gravity.acceleration(burnout.p);
        s.p = burnout.p + burnout.v * t + 0.5 * gv * t * t;
        s.v = burnout.v + gv * t;
        s.t = burnout.t + t;
      } else {
        rk4(s, tc / opt_.coast_steps, false);
      }
      emit(s, false);
    }
    return s;
  }

  // Objective, equalities (3) and inequalities at z.
  void values(const double* z, double& f, double* eq, double* ineq) const {
    std::vector<Point> pts;
    const Point end = simulate(z, &pts);
    f = z[0];
    const Eigen::Vector3d e = (end.p - req_.target_W) / L_;
    for (int i = 0; i < 3; ++i) eq[i] = e(i);
    const Eigen::Vector3d v = end.v / V_;
    const double vmax = req_.limits.touchdown_speed_max / V_;
    int k = 0;
    ineq[k++] = v.z() + req_.limits.descentSpeedMin() / V_;  // past the apex
    ineq[k++] = v.squaredNorm() - vmax * vmax;
    const double rate = req_.robot.wheels.momentum_max / req_.robot.inertia * tau_;
    for (int i : {2, 4}) {
      ineq[k++] = (z[i + 1] - z[i]) - rate * z[0];
      ineq[k++] = (z[i] - z[i + 1]) - rate * z[0];
    }
    // Clearance at evenly spread interior points of the arc, tapered margin as in collocation.
    const int n = static_cast<int>(pts.size());
    for (int j = 0; j < opt_.clearance_samples; ++j) {
      const int idx = 1 + (j * (n - 2)) / std::max(1, opt_.clearance_samples - 1);
      const Point& p = pts[static_cast<std::size_t>(std::clamp(idx, 1, n - 2))];
      const double s = static_cast<double>(idx) / (n - 1);
      const double required = req_.robot.radius() + req_.limits.clearance_margin * 4 * s * (1 - s);
      const double dist = req_.terrain ? req_.terrain->distance(p.p, nullptr) : p.p.y();
      ineq[k++] = (required - dist) / L_;
    }
  }

  // Values and central-difference Jacobians at z, cached for the last z asked.
  void evaluate(const double* z) {
    if (have_ && std::equal(z, z + kUnknowns, z_.begin())) return;
    std::copy(z, z + kUnknowns, z_.begin());
    eq_.resize(3);
    ineq_.resize(static_cast<std::size_t>(n_ineq_));
    values(z, f_, eq_.data(), ineq_.data());
    jeq_.assign(3 * kUnknowns, 0.0);
    jineq_.assign(static_cast<std::size_t>(n_ineq_) * kUnknowns, 0.0);
    std::vector<double> ep(3), em(3), ip(ineq_.size()), im(ineq_.size());
    for (int j = 0; j < kUnknowns; ++j) {
      std::array<double, kUnknowns> zp{}, zm{};
      std::copy(z, z + kUnknowns, zp.begin());
      std::copy(z, z + kUnknowns, zm.begin());
      const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
      zp[static_cast<std::size_t>(j)] += h;
      zm[static_cast<std::size_t>(j)] -= h;
      double fp = 0, fm = 0;
      values(zp.data(), fp, ep.data(), ip.data());
      values(zm.data(), fm, em.data(), im.data());
      for (int i = 0; i < 3; ++i)
        jeq_[static_cast<std::size_t>(i * kUnknowns + j)] = (ep[i] - em[i]) / (2 * h);
      for (std::size_t i = 0; i < ip.size(); ++i) {
        jineq_[i * kUnknowns + static_cast<std::size_t>(j)] = (ip[i] - im[i]) / (2 * h);
      }
    }
    have_ = true;
  }

  double f_{0.0};
  std::vector<double> eq_, ineq_, jeq_, jineq_;
  int evaluations_{0};

 private:
  const HopRequest& req_;
  ShootingOptions opt_;
  double g_{1}, L_{1}, tau_{1}, V_{1}, mdot_{1}, tb_max_{0};
  int n_ineq_{0};
  bool have_{false};
  std::array<double, kUnknowns> z_{};
};

double objectiveFn(unsigned, const double* z, double* grad, void* data) {
  auto* s = static_cast<Shooting*>(data);
  ++s->evaluations_;
  if (grad) {
    std::fill(grad, grad + kUnknowns, 0.0);
    grad[0] = 1.0;
  }
  return z[0];
}

void equalityFn(unsigned m, double* result, unsigned, const double* z, double* grad, void* data) {
  auto* s = static_cast<Shooting*>(data);
  s->evaluate(z);
  std::copy(s->eq_.begin(), s->eq_.begin() + m, result);
  if (grad) std::copy(s->jeq_.begin(), s->jeq_.end(), grad);
}

void inequalityFn(unsigned m, double* result, unsigned, const double* z, double* grad, void* data) {
  auto* s = static_cast<Shooting*>(data);
  s->evaluate(z);
  std::copy(s->ineq_.begin(), s->ineq_.begin() + m, result);
  if (grad) std::copy(s->jineq_.begin(), s->jineq_.end(), grad);
}

}  // namespace

HopSolution optimizeHopShooting(const HopRequest& request, const ShootingOptions& options) {
  HopSolution sol = precheckHop(request, "nlopt-slsqp");
  if (!sol.reason.empty()) return sol;
  Shooting shooting(request, options);

  // Start from the collocation's closed-form guess: burn time, coast time, burn direction.
  const HopCollocation guess_nlp(request, HopMesh{});
  const HopSolution guess = guess_nlp.decode(guess_nlp.initialGuess());
  Eigen::Vector3d d0 = Eigen::Vector3d::UnitZ();
  for (const HopNode& n : guess.nodes) {
    if (n.thrust_W.norm() > 0.0) {
      d0 = n.thrust_W.normalized();
      break;
    }
  }
  const double a0 = std::atan2(d0.x(), d0.z()), b0 = std::asin(std::clamp(d0.y(), -1.0, 1.0));
  const double tau = shooting.timeScale();
  std::array<double, kUnknowns> z{
      guess.burn_time / tau, (guess.flight_time - guess.burn_time) / tau, a0, a0, b0, b0};
  const std::array<double, kUnknowns> lo{0.0, 0.0, -kAngleMax, -kAngleMax, -kOutMax, -kOutMax};
  const std::array<double, kUnknowns> hi{shooting.burnTimeMax() / tau,
                                         request.limits.flight_time_max / tau,
                                         kAngleMax,
                                         kAngleMax,
                                         kOutMax,
                                         kOutMax};
  for (std::size_t i = 0; i < kUnknowns; ++i) z[i] = std::clamp(z[i], lo[i], hi[i]);

  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, kUnknowns);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, objectiveFn, &shooting);
  std::vector<double> tol_eq(3, 1e-10),
      tol_in(static_cast<std::size_t>(shooting.numInequality()), 1e-10);
  nlopt_add_equality_mconstraint(opt, 3, equalityFn, &shooting, tol_eq.data());
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(shooting.numInequality()),
                                   inequalityFn, &shooting, tol_in.data());
  nlopt_set_xtol_rel(opt, options.tolerance);
  nlopt_set_ftol_rel(opt, options.tolerance);
  nlopt_set_maxeval(opt, options.max_evaluations);

  const auto t0 = std::chrono::steady_clock::now();
  double f = 0.0;
  const nlopt_result rc = nlopt_optimize(opt, z.data(), &f);
  sol.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlopt_destroy(opt);
  sol.iterations = shooting.evaluations_;

  // Decode the final point and check it ourselves: NLopt's status alone does not say the
  // constraints hold.
  std::vector<Point> pts;
  const Point end = shooting.simulate(z.data(), &pts);
  shooting.evaluate(z.data());
  double violation = 0.0;
  for (double e : shooting.eq_) violation = std::max(violation, std::abs(e));
  for (double c : shooting.ineq_) violation = std::max(violation, c);
  for (const Point& p : pts) sol.nodes.push_back({p.t, p.p, p.v, p.m, p.thrust});
  sol.burn_time = z[0] * tau;
  sol.flight_time = (z[0] + z[1]) * tau;
  sol.propellant = request.takeoffMass() - end.m;
  sol.touchdown_speed = end.v.norm();
  if (rc < 0 && rc != NLOPT_ROUNDOFF_LIMITED) {
    sol.status = HopStatus::kNotConverged;
    sol.reason = "NLopt SLSQP failed (code " + std::to_string(static_cast<int>(rc)) + ")";
  } else if (violation > 1e-6) {
    sol.status = rc == NLOPT_MAXEVAL_REACHED ? HopStatus::kNotConverged : HopStatus::kInfeasible;
    sol.reason = "constraints violated by " + std::to_string(violation) + " at the end";
  } else {
    sol.status = HopStatus::kOptimal;
  }
  return sol;
}

}  // namespace cliffhop::dynamics
