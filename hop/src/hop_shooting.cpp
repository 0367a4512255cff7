#include "cliffhop/hop/hop_shooting.hpp"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/hop/hop_collocation.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"

namespace cliffhop::hop {
namespace {

// tb, tc (scaled by tau), alpha0, alpha1, beta0, beta1; with a braking burn also its
// duration tk (scaled by tau) and its constant direction alphak, betak.
constexpr int kCoastOnly = 6;
constexpr int kWithBrake = 9;
constexpr int kUnknowns = kWithBrake;  // storage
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
    const bool brake = opt.brake == Brake::kAlways;
    n_ = brake ? kWithBrake : kCoastOnly;
    n_ineq_ =
        2 + 4 + (brake ? 5 : 0) + opt.clearance_samples * (1 + static_cast<int>(req.reach.size()));
  }

  int numUnknowns() const { return n_; }

  int numInequality() const { return n_ineq_; }
  double timeScale() const { return tau_; }
  double burnTimeMax() const { return tb_max_; }

  // Simulate the hop of unknowns z; every RK4 node is appended to \p out when given.
  Point simulate(const double* z, std::vector<Point>* out) const {
    const double tb = z[0] * tau_, tc = z[1] * tau_;
    const double T = req_.robot.thruster.thrust_max;
    Point s{0.0, req_.start_W, Eigen::Vector3d::Zero(), req_.takeoffMass(),
            Eigen::Vector3d::Zero()};
    // The thrust of each phase: the burn's direction angles turn from rest to rest (a
    // smoothstep in time), the brake's are fixed, the coast has none.
    enum class Phase { kBurn, kCoast, kBrake };
    auto thrustAt = [&](double t, Phase phase) -> Eigen::Vector3d {
      if (phase == Phase::kCoast) return Eigen::Vector3d::Zero();
      if (phase == Phase::kBrake) return T * direction(z[7], z[8]);
      const double u = tb > 0.0 ? std::clamp(t / tb, 0.0, 1.0) : 0.0;
      const double w = u * u * (3.0 - 2.0 * u);
      return T * direction(z[2] + w * (z[3] - z[2]), z[4] + w * (z[5] - z[4]));
    };
    struct D {
      Eigen::Vector3d dp, dv;
      double dm;
    };
    auto deriv = [&](double t, const Point& x, Phase phase) {
      D d;
      d.dp = x.v;
      d.dv = req_.gravity.acceleration(x.p);
      d.dm = 0.0;
      if (phase != Phase::kCoast) {
        d.dv += thrustAt(t, phase) / x.m;
        d.dm = -mdot_;
      }
      return d;
    };
    auto rk4 = [&](Point& x, double h, Phase phase) {
      auto add = [](const Point& a, const D& d, double k) {
        Point r = a;
        r.p += k * d.dp;
        r.v += k * d.dv;
        r.m += k * d.dm;
        r.t += k;
        return r;
      };
      const D k1 = deriv(x.t, x, phase);
      const D k2 = deriv(x.t + 0.5 * h, add(x, k1, 0.5 * h), phase);
      const D k3 = deriv(x.t + 0.5 * h, add(x, k2, 0.5 * h), phase);
      const D k4 = deriv(x.t + h, add(x, k3, h), phase);
      x.p += h / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
      x.v += h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
      x.m += h / 6.0 * (k1.dm + 2.0 * k2.dm + 2.0 * k3.dm + k4.dm);
      x.t += h;
    };
    auto emit = [&](const Point& x, Phase phase) {
      if (!out) return;
      Point r = x;
      r.thrust = thrustAt(x.t, phase);
      out->push_back(r);
    };
    emit(s, Phase::kBurn);
    for (int k = 0; k < opt_.burn_steps; ++k) {
      rk4(s, tb / opt_.burn_steps, Phase::kBurn);
      emit(s, Phase::kBurn);
    }
    const Point burnout = s;
    emit(s, Phase::kCoast);  // a step in thrust: the same instant twice
    for (int k = 0; k < opt_.coast_steps; ++k) {
      if (req_.gravity.isUniform()) {
        // Exact in uniform gravity.
        const double t = tc * (k + 1) / opt_.coast_steps;
        const Eigen::Vector3d gv = req_.gravity.acceleration(burnout.p);
        s.p = burnout.p + burnout.v * t + 0.5 * gv * t * t;
        s.v = burnout.v + gv * t;
        s.t = burnout.t + t;
      } else {
        rk4(s, tc / opt_.coast_steps, Phase::kCoast);
      }
      emit(s, Phase::kCoast);
    }
    if (n_ == kWithBrake) {
      // The braking burn: full thrust in one direction, the last tk of the flight.
      const double h = z[6] * tau_ / opt_.burn_steps;
      emit(s, Phase::kBrake);
      for (int k = 0; k < opt_.burn_steps; ++k) {
        rk4(s, h, Phase::kBrake);
        emit(s, Phase::kBrake);
      }
    }
    return s;
  }

  // Objective, equalities (3) and inequalities at z.
  void values(const double* z, double& f, double* eq, double* ineq) const {
    std::vector<Point> pts;
    const Point end = simulate(z, &pts);
    f = z[0] + (n_ == kWithBrake ? z[6] : 0.0);  // burning time: propellant at full thrust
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
    if (n_ == kWithBrake) {
      // The wheels turn the thruster from the burn's last direction to the brake's in the coast.
      for (int i : {0, 1}) {
        const double turn = z[7 + i] - z[3 + 2 * i];
        ineq[k++] = turn - rate * z[1];
        ineq[k++] = -turn - rate * z[1];
      }
      ineq[k++] = z[0] + z[6] - tb_max_ / tau_;  // the propellant aboard
    }
    // Clearance and tethers at evenly spread interior points of the arc, tapered margin as in
    // collocation.
    const int n = static_cast<int>(pts.size());
    for (int j = 0; j < opt_.clearance_samples; ++j) {
      const int idx = 1 + (j * (n - 2)) / std::max(1, opt_.clearance_samples - 1);
      const Point& p = pts[static_cast<std::size_t>(std::clamp(idx, 1, n - 2))];
      const double s = static_cast<double>(idx) / (n - 1);
      const double required = req_.limits.clearanceRequired(s, req_.robot.radius());
      const double dist = req_.terrain ? (*req_.terrain)(p.p, nullptr) : p.p.y();
      ineq[k++] = (required - dist) / L_;
      for (const TetherReach& t : req_.reach) {
        ineq[k++] = ((p.p - t.anchor_W).squaredNorm() - t.length_m * t.length_m) / (L_ * L_);
      }
    }
  }

  // Values and central-difference Jacobians at z, cached for the last z asked.
  void evaluate(const double* z) {
    if (have_ && std::equal(z, z + n_, z_.begin())) return;
    std::copy(z, z + n_, z_.begin());
    eq_.resize(3);
    ineq_.resize(static_cast<std::size_t>(n_ineq_));
    values(z, f_, eq_.data(), ineq_.data());
    const auto n = static_cast<std::size_t>(n_);
    jeq_.assign(3 * n, 0.0);
    jineq_.assign(static_cast<std::size_t>(n_ineq_) * n, 0.0);
    std::vector<double> ep(3), em(3), ip(ineq_.size()), im(ineq_.size());
    for (int j = 0; j < n_; ++j) {
      std::array<double, kUnknowns> zp{}, zm{};
      std::copy(z, z + n_, zp.begin());
      std::copy(z, z + n_, zm.begin());
      const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
      zp[static_cast<std::size_t>(j)] += h;
      zm[static_cast<std::size_t>(j)] -= h;
      double fp = 0, fm = 0;
      values(zp.data(), fp, ep.data(), ip.data());
      values(zm.data(), fm, em.data(), im.data());
      for (int i = 0; i < 3; ++i)
        jeq_[static_cast<std::size_t>(i * n_ + j)] = (ep[i] - em[i]) / (2 * h);
      for (std::size_t i = 0; i < ip.size(); ++i) {
        jineq_[i * n + static_cast<std::size_t>(j)] = (ip[i] - im[i]) / (2 * h);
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
  int n_{kCoastOnly};
  int n_ineq_{0};
  bool have_{false};
  std::array<double, kUnknowns> z_{};
};

double objectiveFn(unsigned n, const double* z, double* grad, void* data) {
  auto* s = static_cast<Shooting*>(data);
  ++s->evaluations_;
  if (grad) {
    std::fill(grad, grad + n, 0.0);
    grad[0] = 1.0;
    if (n == kWithBrake) grad[6] = 1.0;
  }
  return z[0] + (n == kWithBrake ? z[6] : 0.0);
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

namespace {

// One SLSQP run; a braking burn's first guess is brake_scale times the one below.
HopSolution shootOnce(const HopRequest& request, const ShootingOptions& options,
                      double brake_scale) {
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
  const int n = shooting.numUnknowns();
  std::array<double, kUnknowns> z{
      guess.burn_time / tau, (guess.flight_time - guess.burn_time) / tau, a0, a0, b0, b0};
  std::array<double, kUnknowns> lo{0.0, 0.0, -kAngleMax, -kAngleMax, -kOutMax, -kOutMax};
  std::array<double, kUnknowns> hi{shooting.burnTimeMax() / tau,
                                   request.limits.flight_time_max / tau,
                                   kAngleMax,
                                   kAngleMax,
                                   kOutMax,
                                   kOutMax};
  if (n == kWithBrake) {
    // The brake starts against the coast-only guess's arrival velocity, long enough to take
    // off what exceeds half the touchdown limit.
    const Point end = shooting.simulate(z.data(), nullptr);
    const Eigen::Vector3d against =
        end.v.norm() > 1e-9 ? Eigen::Vector3d(-end.v.normalized()) : Eigen::Vector3d::UnitZ();
    const double accel = request.robot.thruster.thrust_max / request.takeoffMass();
    const double excess = std::max(end.v.norm() - 0.5 * request.limits.touchdown_speed_max, 0.0);
    z[6] = brake_scale * std::max(excess / accel, 0.02 * tau) / tau;
    z[7] = std::atan2(against.x(), against.z());
    z[8] = std::asin(std::clamp(against.y(), -1.0, 1.0));
    lo[6] = 0.0;
    hi[6] = shooting.burnTimeMax() / tau;
    lo[7] = -kAngleMax;
    hi[7] = kAngleMax;
    lo[8] = -kOutMax;
    hi[8] = kOutMax;
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    z[i] = std::clamp(z[i], lo[i], hi[i]);
  }

  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(n));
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
  sol.flight_time = (z[0] + z[1] + (n == kWithBrake ? z[6] : 0.0)) * tau;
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

}  // namespace

HopSolution optimizeHopShooting(const HopRequest& request, const ShootingOptions& options) {
  if (options.brake == Brake::kNever) return shootOnce(request, options, 1.0);
  if (options.brake == Brake::kWhenNeeded) {
    ShootingOptions o = options;
    o.brake = Brake::kNever;
    HopSolution coast = shootOnce(request, o, 1.0);
    if (coast.status == HopStatus::kOptimal || coast.status == HopStatus::kEscape ||
        coast.nodes.empty()) {
      return coast;  // done, or refused before any solve (no brake will help)
    }
    o.brake = Brake::kAlways;
    HopSolution braked = optimizeHopShooting(request, o);
    if (braked.status != HopStatus::kOptimal) return coast;
    braked.solve_time_s += coast.solve_time_s;
    braked.iterations += coast.iterations;
    return braked;
  }
  // SLSQP from one guess of the brake finds a local answer or none: start again from a longer
  // and a shorter brake until one holds.
  HopSolution best;
  double seconds = 0.0;
  int evaluations = 0;
  for (double scale : {1.0, 3.0, 0.3, 8.0}) {
    HopSolution s = shootOnce(request, options, scale);
    seconds += s.solve_time_s;
    evaluations += s.iterations;
    const bool first = scale == 1.0;
    const bool stop = s.status == HopStatus::kOptimal || s.status == HopStatus::kEscape;
    if (first || stop) best = std::move(s);
    if (stop) break;
  }
  best.solve_time_s = seconds;
  best.iterations = evaluations;
  return best;
}

}  // namespace cliffhop::hop
