#include "cliffhop/hop/hop_collocation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "cliffhop/core/constants.hpp"

namespace cliffhop::hop {
namespace {

constexpr double kInf = 1e20;  // Ipopt's infinity
constexpr double kAngleMax = 0.5 * kPi;
constexpr double kOutMax = 1.2;  // largest out-of-wall tilt of the thrust [rad]
// The flat-wall bound y >= r is loosened by 1 mm: a straight-up optimum runs along the wall,
// exactly on the bound with a zero multiplier, and that degenerate complementarity doubles
// Ipopt's iterations. 1 mm is below any resolution of the terrain.
constexpr double kWallAllowance = 1e-3;  // [m]

// Sinks for the two passes over the derivative entries: one records positions, one values.
struct StructureSink {
  std::vector<SparsityEntry>& entries;
  bool lower{false};  // Hessian: store (max, min)
  void add(int r, int c, double /*v*/) {
    if (lower && r < c) std::swap(r, c);
    entries.emplace_back(r, c);
  }
};
struct ValueSink {
  Eigen::VectorXd& values;
  Eigen::Index k{0};
  void add(int /*r*/, int /*c*/, double v) { values(k++) = v; }
};

// Direction of thrust from its angles, and its first and second derivatives.
struct Direction {
  Eigen::Vector3d u, ua, ub, uaa, uab, ubb;
  Direction(double a, double b) {
    const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
    u = {cb * sa, sb, cb * ca};
    ua = {cb * ca, 0.0, -cb * sa};
    ub = {-sb * sa, cb, -sb * ca};
    uaa = {-cb * sa, 0.0, -cb * ca};
    uab = {-sb * ca, 0.0, sb * sa};
    ubb = {-cb * sa, -sb, -cb * ca};
  }
};

// Speed gained [m/s] and distance travelled [m] along the thrust axis, gravity aside, in a
// full-thrust burn of \p t [s] from mass \p m0 [kg] at mass flow \p mdot [kg/s] and exhaust
// speed \p c [m/s] (the rocket equation). With eps = mdot t / m0 the fraction burnt:
// speed -c ln(1 - eps), distance c (m0 / mdot) f(eps), f = eps + (1 - eps) ln(1 - eps), which
// cancels badly for small eps and is summed as its series there (as in burn_coast.cpp).
struct RocketBurn {
  double speed{0.0};
  double distance{0.0};
};
RocketBurn rocketBurn(double m0, double mdot, double c, double t) {
  const double eps = std::min(mdot * t / m0, 1.0 - 1e-9);
  double f = 0.0;
  if (eps < 1e-3) {
    double term = eps * eps;
    for (int k = 2; k <= 9; ++k, term *= eps) f += term / (k * (k - 1));
  } else {
    f = eps + (1.0 - eps) * std::log1p(-eps);
  }
  return {-c * std::log1p(-eps), c * (m0 / mdot) * f};
}

}  // namespace

HopCollocation::HopCollocation(const HopRequest& request, const HopMesh& mesh) : req_(request) {
  const double m0 = req_.takeoffMass();
  const Eigen::Vector3d delta = req_.target_W - req_.start_W;
  g_ = req_.gravity.surfaceGravity();
  L_ = std::max(delta.norm(), req_.robot.diameter);
  tau_ = std::sqrt(L_ / g_);
  V_ = L_ / tau_;
  M_ = m0;
  F_ = M_ * g_;
  kappa_ = g_ * tau_ / (req_.robot.thruster.isp * kStandardGravity);
  sigma_max_ = req_.robot.thruster.thrust_max / F_;
  rate_max_ = (req_.robot.wheels.momentum_max / req_.robot.inertia) * tau_;
  accel_max_ = (req_.robot.wheels.torque_max / req_.robot.inertia) * tau_ * tau_;
  mass_min_ = std::min(1.0, req_.robot.dryMass() / M_);
  delta_hat_ = delta / L_;
  full_thrust_ = mesh.full_thrust;
  layout(mesh);
  buildGuess();
  // The cost is the propellant in units of the guess's (a mass fraction of order 1e-3 would
  // leave its curvature to be swamped by the barrier terms near the bounds): of order one at
  // the optimum, on every body. A guess that burns nothing falls back on one time unit of
  // full thrust.
  const double guess_burnt = 1.0 - guess_(stateVar(n_nodes_ - 1) + 6);
  objective_scale_ = 1.0 / (guess_burnt > 1e-9 ? guess_burnt : kappa_ * sigma_max_);
}

void HopCollocation::layout(const HopMesh& mesh) {
  assert(mesh.burn_intervals >= 1 && mesh.coast_intervals >= 1 && mesh.brake_intervals >= 0);
  phases_.clear();
  auto add = [&](bool powered, int intervals) {
    Phase p;
    p.powered = powered;
    p.intervals = intervals;
    phases_.push_back(p);
  };
  add(true, mesh.burn_intervals);
  add(false, mesh.coast_intervals);
  if (mesh.brake_intervals > 0) add(true, mesh.brake_intervals);

  int node = 0;
  for (Phase& p : phases_) {
    p.first_node = node;
    node += p.intervals;
  }
  n_nodes_ = node + 1;
  int var = 7 * n_nodes_;
  for (Phase& p : phases_) p.duration = var++;
  for (Phase& p : phases_) {
    if (!p.powered) continue;
    p.controls = var;
    var += 3 * (p.intervals + 1);
  }
  n_vars_ = var;

  int row = 0;
  row_defects_ = row;
  for (const Phase& p : phases_) row += 7 * p.intervals;
  row_slew_ = row;
  for (const Phase& p : phases_) {
    if (p.powered) row += 4 * p.intervals;
  }
  // Turning the thrust between two burns happens during the coast between them.
  row_gap_ = row;
  n_gaps_ = 0;
  for (std::size_t i = 0; i + 2 < phases_.size(); ++i) {
    if (phases_[i].powered && !phases_[i + 1].powered && phases_[i + 2].powered) ++n_gaps_;
  }
  row += 4 * n_gaps_;
  // Angular acceleration of the steering, which the wheel torque bounds: second differences of
  // the angles inside a burn, and the first interval of the first burn (the body leaves the
  // wall at rest).
  row_accel_ = row;
  for (const Phase& p : phases_) {
    if (p.powered) row += 4 * p.intervals;  // (N - 1) second differences + 1 first, x 2 angles x 2
  }
  row_time_ = row++;
  row_speed_ = row++;
  if (req_.limits.approach_min_deg || req_.limits.approach_max_deg) {
    row_approach_ = row;
    row += 3;
  }
  if (req_.terrain) {
    row_clearance_ = row;
    n_clearance_ = n_nodes_ - 2;
    row += n_clearance_;
  }
  if (!req_.reach.empty()) {
    row_reach_ = row;
    n_reach_ = (n_nodes_ - 2) * static_cast<int>(req_.reach.size());
    row += n_reach_;
  }
  n_cons_ = row;
}

double HopCollocation::clearanceRequired(int node) const {
  const double s = static_cast<double>(node) / static_cast<double>(n_nodes_ - 1);
  return req_.limits.clearanceRequired(s, req_.robot.radius());
}

void HopCollocation::bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl,
                            Eigen::VectorXd& gu) const {
  xl.setConstant(n_vars_, -kInf);
  xu.setConstant(n_vars_, kInf);
  gl.setZero(n_cons_);
  gu.setZero(n_cons_);

  for (int j = 0; j < n_nodes_; ++j) {
    const int s = stateVar(j);
    xl(s + 6) = mass_min_;
    xu(s + 6) = 1.0;
    if (!req_.terrain) {
      // Flat wall y = 0: the sphere's centre stays at least its radius (plus margin) out.
      const double y_min = (clearanceRequired(j) - kWallAllowance - req_.start_W.y()) / L_;
      xl(s + 1) = y_min;  // the fixed ends below override this
    }
  }
  // Take-off at rest with the full mass.
  for (int i = 0; i < 7; ++i) {
    xl(i) = xu(i) = (i == 6) ? 1.0 : 0.0;
  }
  // Touchdown at the target, past the apex.
  const int f = stateVar(n_nodes_ - 1);
  for (int i = 0; i < 3; ++i) xl(f + i) = xu(f + i) = delta_hat_(i);
  xu(f + 5) = -req_.limits.descentSpeedMin() / V_;

  for (const Phase& p : phases_) {
    xl(p.duration) = 0.0;
    xu(p.duration) = req_.limits.flight_time_max / tau_;
    if (!p.powered) continue;
    for (int k = 0; k <= p.intervals; ++k) {
      const int c = controlVar(p, k);
      xl(c) = full_thrust_ ? sigma_max_ : 0.0;
      xu(c) = sigma_max_;
      xl(c + 1) = -kAngleMax;
      xu(c + 1) = kAngleMax;
      xl(c + 2) = -kOutMax;
      xu(c + 2) = kOutMax;
    }
  }

  // Defects = 0 (already). Slew rows <= 0.
  int row = row_slew_;
  for (const Phase& p : phases_) {
    if (!p.powered) continue;
    for (int k = 0; k < p.intervals; ++k) {
      for (int i = 0; i < 4; ++i) {
        gl(row) = -kInf;
        gu(row) = 0.0;
        ++row;
      }
    }
  }
  for (int k = 0; k < 4 * n_gaps_; ++k) {
    gl(row_gap_ + k) = -kInf;
    gu(row_gap_ + k) = 0.0;
  }
  for (int k = row_accel_; k < row_time_; ++k) {
    gl(k) = -kInf;
    gu(k) = 0.0;
  }
  gl(row_time_) = req_.limits.flight_time_min / tau_;
  gu(row_time_) = req_.limits.flight_time_max / tau_;
  const double vmax = req_.limits.touchdown_speed_max / V_;
  gl(row_speed_) = -kInf;
  gu(row_speed_) = vmax * vmax;
  if (row_approach_ >= 0) {
    // Rows: vy^2 - s_min^2 |v|^2 >= 0, vy^2 - s_max^2 |v|^2 <= 0, |v|^2 >= v_min^2.
    gl(row_approach_) = 0.0;
    gu(row_approach_) = kInf;
    gl(row_approach_ + 1) = -kInf;
    gu(row_approach_ + 1) = 0.0;
    const double vmin = 0.2 * req_.limits.touchdown_speed_max / V_;
    gl(row_approach_ + 2) = vmin * vmin;
    gu(row_approach_ + 2) = kInf;
    xu(f + 4) = 0.0;  // moving into the wall
  }
  for (int j = 0; j < n_clearance_; ++j) {
    gl(row_clearance_ + j) = 0.0;
    gu(row_clearance_ + j) = kInf;
  }
  // Reach rows: |p - anchor|^2 / L^2 <= (length / L)^2.
  for (int j = 0; j < n_reach_; ++j) {
    const double len = req_.reach[static_cast<std::size_t>(j) % req_.reach.size()].length_m / L_;
    gl(row_reach_ + j) = -kInf;
    gu(row_reach_ + j) = len * len;
  }
}

Eigen::Vector3d HopCollocation::gravityHat(const Eigen::Vector3d& r_hat,
                                           Eigen::Matrix3d* grad) const {
  if (req_.gravity.isUniform()) {
    if (grad) grad->setZero();
    return {0.0, 0.0, -1.0};
  }
  const Eigen::Vector3d p = req_.start_W + L_ * r_hat;
  const Eigen::Vector3d d = p - Eigen::Vector3d(0.0, 0.0, -req_.gravity.radius());
  const double rho = d.norm();
  const double gm = req_.gravity.gm();
  if (grad) {
    *grad = -gm *
            (Eigen::Matrix3d::Identity() / std::pow(rho, 3) -
             3.0 * d * d.transpose() / std::pow(rho, 5)) *
            (L_ / g_);
  }
  return -gm * d / (rho * rho * rho) / g_;
}

HopCollocation::NodeEval HopCollocation::evalNode(const double* s, const double* w) const {
  NodeEval e;
  e.f.setZero();
  e.J.setZero();
  const Eigen::Vector3d r(s[0], s[1], s[2]);
  const Eigen::Vector3d v(s[3], s[4], s[5]);
  const double m = s[6];
  Eigen::Matrix3d G;
  const Eigen::Vector3d a_g = gravityHat(r, &G);
  e.f.segment<3>(0) = v;
  e.J.block<3, 3>(0, 3).setIdentity();
  e.f.segment<3>(3) = a_g;
  e.J.block<3, 3>(3, 0) = G;
  if (w != nullptr) {
    const double sigma = w[0];
    const Direction d(w[1], w[2]);
    e.f.segment<3>(3) += sigma * d.u / m;
    e.f(6) = -kappa_ * sigma;
    e.J.block<3, 1>(3, 6) = -sigma * d.u / (m * m);
    e.J.block<3, 1>(3, 7) = d.u / m;
    e.J.block<3, 1>(3, 8) = sigma * d.ua / m;
    e.J.block<3, 1>(3, 9) = sigma * d.ub / m;
    e.J(6, 7) = -kappa_;
  }
  return e;
}

void HopCollocation::nodeHessian(const double* s, const double* w,
                                 const Eigen::Matrix<double, 7, 1>& mu,
                                 Eigen::Matrix<double, 10, 10>& H) const {
  H.setZero();
  const Eigen::Vector3d muv = mu.segment<3>(3);
  if (!req_.gravity.isUniform()) {
    const Eigen::Vector3d p = req_.start_W + L_ * Eigen::Vector3d(s[0], s[1], s[2]);
    const Eigen::Vector3d d = p - Eigen::Vector3d(0.0, 0.0, -req_.gravity.radius());
    const double rho = d.norm();
    const double md = muv.dot(d);
    const Eigen::Matrix3d h =
        -req_.gravity.gm() *
        (-3.0 * (muv * d.transpose() + d * muv.transpose() + md * Eigen::Matrix3d::Identity()) /
             std::pow(rho, 5) +
         15.0 * md * d * d.transpose() / std::pow(rho, 7));
    H.block<3, 3>(0, 0) = h * (L_ * L_ / g_);
  }
  if (w == nullptr) return;
  const double m = s[6];
  const double sigma = w[0];
  const Direction dir(w[1], w[2]);
  const double U = muv.dot(dir.u), Ua = muv.dot(dir.ua), Ub = muv.dot(dir.ub);
  const double Uaa = muv.dot(dir.uaa), Uab = muv.dot(dir.uab), Ubb = muv.dot(dir.ubb);
  // psi = sigma U / m over (m, sigma, a, b) = indices 6..9.
  H(6, 6) = 2.0 * sigma * U / (m * m * m);
  H(7, 6) = H(6, 7) = -U / (m * m);
  H(8, 6) = H(6, 8) = -sigma * Ua / (m * m);
  H(9, 6) = H(6, 9) = -sigma * Ub / (m * m);
  H(8, 7) = H(7, 8) = Ua / m;
  H(9, 7) = H(7, 9) = Ub / m;
  H(8, 8) = sigma * Uaa / m;
  H(9, 8) = H(8, 9) = sigma * Uab / m;
  H(9, 9) = sigma * Ubb / m;
}

double HopCollocation::objective(const Eigen::VectorXd& x) const {
  return objective_scale_ * (1.0 - x(stateVar(n_nodes_ - 1) + 6));
}

void HopCollocation::objectiveGradient(const Eigen::VectorXd& /*x*/, Eigen::VectorXd& grad) const {
  grad.setZero(n_vars_);
  grad(stateVar(n_nodes_ - 1) + 6) = -objective_scale_;
}

void HopCollocation::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  g.setZero(n_cons_);
  int row = row_defects_;
  for (const Phase& p : phases_) {
    const double h = x(p.duration) / p.intervals;
    for (int k = 0; k < p.intervals; ++k) {
      const int a = p.first_node + k, b = a + 1;
      const double* wa = p.powered ? x.data() + controlVar(p, k) : nullptr;
      const double* wb = p.powered ? x.data() + controlVar(p, k + 1) : nullptr;
      const NodeEval ea = evalNode(x.data() + stateVar(a), wa);
      const NodeEval eb = evalNode(x.data() + stateVar(b), wb);
      g.segment<7>(row) =
          x.segment<7>(stateVar(b)) - x.segment<7>(stateVar(a)) - 0.5 * h * (ea.f + eb.f);
      row += 7;
    }
  }
  row = row_slew_;
  for (const Phase& p : phases_) {
    if (!p.powered) continue;
    const double c = rate_max_ / p.intervals;
    for (int k = 0; k < p.intervals; ++k) {
      for (int i = 1; i <= 2; ++i) {
        const double d = x(controlVar(p, k + 1) + i) - x(controlVar(p, k) + i);
        g(row++) = d - c * x(p.duration);
        g(row++) = -d - c * x(p.duration);
      }
    }
  }
  row = row_gap_;
  for (std::size_t i = 0; i + 2 < phases_.size(); ++i) {
    const Phase &a = phases_[i], &c = phases_[i + 1], &b = phases_[i + 2];
    if (!(a.powered && !c.powered && b.powered)) continue;
    for (int k = 1; k <= 2; ++k) {
      const double d = x(controlVar(b, 0) + k) - x(controlVar(a, a.intervals) + k);
      g(row++) = d - rate_max_ * x(c.duration);
      g(row++) = -d - rate_max_ * x(c.duration);
    }
  }
  row = row_accel_;
  for (const Phase& p : phases_) {
    if (!p.powered) continue;
    const double t = x(p.duration);
    const double h2 = accel_max_ * t * t / (p.intervals * p.intervals);
    for (int k = 0; k < p.intervals; ++k) {
      for (int i = 1; i <= 2; ++i) {
        // k = 0: from rest over the first interval, |a1 - a0| <= accel h^2 / 2;
        // k >= 1: |a(k+1) - 2 a(k) + a(k-1)| <= accel h^2.
        const double d = k == 0 ? x(controlVar(p, 1) + i) - x(controlVar(p, 0) + i)
                                : x(controlVar(p, k + 1) + i) - 2.0 * x(controlVar(p, k) + i) +
                                      x(controlVar(p, k - 1) + i);
        const double lim = k == 0 ? 0.5 * h2 : h2;
        g(row++) = d - lim;
        g(row++) = -d - lim;
      }
    }
  }
  double total = 0.0;
  for (const Phase& p : phases_) total += x(p.duration);
  g(row_time_) = total;
  const Eigen::Vector3d vf = x.segment<3>(stateVar(n_nodes_ - 1) + 3);
  g(row_speed_) = vf.squaredNorm();
  if (row_approach_ >= 0) {
    const double smin = std::sin(req_.limits.approach_min_deg.value_or(0.0) * kDegToRad);
    const double smax = std::sin(req_.limits.approach_max_deg.value_or(90.0) * kDegToRad);
    g(row_approach_) = vf.y() * vf.y() - smin * smin * vf.squaredNorm();
    g(row_approach_ + 1) = vf.y() * vf.y() - smax * smax * vf.squaredNorm();
    g(row_approach_ + 2) = vf.squaredNorm();
  }
  for (int j = 0; j < n_clearance_; ++j) {
    const int node = j + 1;
    const Eigen::Vector3d p = req_.start_W + L_ * x.segment<3>(stateVar(node));
    g(row_clearance_ + j) = ((*req_.terrain)(p, nullptr) - clearanceRequired(node)) / L_;
  }
  for (int j = 0; j < n_reach_; ++j) g(row_reach_ + j) = reachOffset(x, j).squaredNorm();
}

int HopCollocation::reachNode(int row) const {
  return 1 + row / static_cast<int>(req_.reach.size());
}

Eigen::Vector3d HopCollocation::reachOffset(const Eigen::VectorXd& x, int row) const {
  const TetherReach& t = req_.reach[static_cast<std::size_t>(row) % req_.reach.size()];
  return x.segment<3>(stateVar(reachNode(row))) + (req_.start_W - t.anchor_W) / L_;
}

template <class E>
void HopCollocation::emitJacobian(const Eigen::VectorXd* xp, E& out) const {
  const Eigen::VectorXd& x = *xp;
  int row = row_defects_;
  for (const Phase& p : phases_) {
    const double h = x(p.duration) / p.intervals;
    for (int k = 0; k < p.intervals; ++k) {
      const int a = p.first_node + k, b = a + 1;
      const int ca = p.powered ? controlVar(p, k) : -1;
      const int cb = p.powered ? controlVar(p, k + 1) : -1;
      const NodeEval ea = evalNode(x.data() + stateVar(a), p.powered ? x.data() + ca : nullptr);
      const NodeEval eb = evalNode(x.data() + stateVar(b), p.powered ? x.data() + cb : nullptr);
      for (int i = 0; i < 7; ++i) {
        for (int j = 0; j < 7; ++j) {
          out.add(row + i, stateVar(a) + j, (i == j ? -1.0 : 0.0) - 0.5 * h * ea.J(i, j));
          out.add(row + i, stateVar(b) + j, (i == j ? 1.0 : 0.0) - 0.5 * h * eb.J(i, j));
        }
        if (p.powered) {
          for (int j = 0; j < 3; ++j) {
            out.add(row + i, ca + j, -0.5 * h * ea.J(i, 7 + j));
            out.add(row + i, cb + j, -0.5 * h * eb.J(i, 7 + j));
          }
        }
        out.add(row + i, p.duration, -0.5 / p.intervals * (ea.f(i) + eb.f(i)));
      }
      row += 7;
    }
  }
  row = row_slew_;
  for (const Phase& p : phases_) {
    if (!p.powered) continue;
    const double c = rate_max_ / p.intervals;
    for (int k = 0; k < p.intervals; ++k) {
      for (int i = 1; i <= 2; ++i) {
        for (const double sign : {1.0, -1.0}) {
          out.add(row, controlVar(p, k + 1) + i, sign);
          out.add(row, controlVar(p, k) + i, -sign);
          out.add(row, p.duration, -c);
          ++row;
        }
      }
    }
  }
  row = row_gap_;
  for (std::size_t i = 0; i + 2 < phases_.size(); ++i) {
    const Phase &a = phases_[i], &c = phases_[i + 1], &b = phases_[i + 2];
    if (!(a.powered && !c.powered && b.powered)) continue;
    for (int k = 1; k <= 2; ++k) {
      for (const double sign : {1.0, -1.0}) {
        out.add(row, controlVar(b, 0) + k, sign);
        out.add(row, controlVar(a, a.intervals) + k, -sign);
        out.add(row, c.duration, -rate_max_);
        ++row;
      }
    }
  }
  row = row_accel_;
  for (const Phase& p : phases_) {
    if (!p.powered) continue;
    const double t = x(p.duration);
    const double dh2 = 2.0 * accel_max_ * t / (p.intervals * p.intervals);
    for (int k = 0; k < p.intervals; ++k) {
      for (int i = 1; i <= 2; ++i) {
        const double dlim = k == 0 ? 0.5 * dh2 : dh2;
        for (const double sign : {1.0, -1.0}) {
          if (k == 0) {
            out.add(row, controlVar(p, 1) + i, sign);
            out.add(row, controlVar(p, 0) + i, -sign);
          } else {
            out.add(row, controlVar(p, k + 1) + i, sign);
            out.add(row, controlVar(p, k) + i, -2.0 * sign);
            out.add(row, controlVar(p, k - 1) + i, sign);
          }
          out.add(row, p.duration, -dlim);
          ++row;
        }
      }
    }
  }
  for (const Phase& p : phases_) out.add(row_time_, p.duration, 1.0);
  const int f = stateVar(n_nodes_ - 1);
  const Eigen::Vector3d vf = x.segment<3>(f + 3);
  for (int i = 0; i < 3; ++i) out.add(row_speed_, f + 3 + i, 2.0 * vf(i));
  if (row_approach_ >= 0) {
    const double smin = std::sin(req_.limits.approach_min_deg.value_or(0.0) * kDegToRad);
    const double smax = std::sin(req_.limits.approach_max_deg.value_or(90.0) * kDegToRad);
    for (int r = 0; r < 3; ++r) {
      const double s2 = r == 0 ? smin * smin : (r == 1 ? smax * smax : -1.0);
      for (int i = 0; i < 3; ++i) {
        const double dy = (i == 1 && r < 2) ? 2.0 * vf.y() : 0.0;
        out.add(row_approach_ + r, f + 3 + i, dy - 2.0 * s2 * vf(i));
      }
    }
  }
  for (int j = 0; j < n_clearance_; ++j) {
    const int node = j + 1;
    const Eigen::Vector3d p = req_.start_W + L_ * x.segment<3>(stateVar(node));
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    (void)(*req_.terrain)(p, &grad);
    for (int i = 0; i < 3; ++i) out.add(row_clearance_ + j, stateVar(node) + i, grad(i));
  }
  for (int j = 0; j < n_reach_; ++j) {
    const Eigen::Vector3d d = reachOffset(x, j);
    for (int i = 0; i < 3; ++i) out.add(row_reach_ + j, stateVar(reachNode(j)) + i, 2.0 * d(i));
  }
}

template <class E>
void HopCollocation::emitHessian(const Eigen::VectorXd* xp, double /*obj_factor*/,
                                 const Eigen::VectorXd* lp, E& out) const {
  // The objective is linear; only the constraints contribute.
  const Eigen::VectorXd& x = *xp;
  const Eigen::VectorXd& lambda = *lp;
  int row = row_defects_;
  Eigen::Matrix<double, 10, 10> Ha, Hb;
  for (const Phase& p : phases_) {
    const double h = x(p.duration) / p.intervals;
    const int nz = p.powered ? 10 : 7;
    for (int k = 0; k < p.intervals; ++k) {
      const int a = p.first_node + k, b = a + 1;
      const double* wa = p.powered ? x.data() + controlVar(p, k) : nullptr;
      const double* wb = p.powered ? x.data() + controlVar(p, k + 1) : nullptr;
      const Eigen::Matrix<double, 7, 1> mu = lambda.segment<7>(row);
      nodeHessian(x.data() + stateVar(a), wa, mu, Ha);
      nodeHessian(x.data() + stateVar(b), wb, mu, Hb);
      const NodeEval ea = evalNode(x.data() + stateVar(a), wa);
      const NodeEval eb = evalNode(x.data() + stateVar(b), wb);
      auto global = [&](int node, int k_local, int i) {
        return i < 7 ? stateVar(node) + i : controlVar(p, k_local) + (i - 7);
      };
      for (int i = 0; i < nz; ++i) {
        for (int j = 0; j <= i; ++j) {
          out.add(global(a, k, i), global(a, k, j), -0.5 * h * Ha(i, j));
          out.add(global(b, k + 1, i), global(b, k + 1, j), -0.5 * h * Hb(i, j));
        }
      }
      // d/dt of the defect is -(f_a + f_b) / (2N): its gradient pairs t with every node var.
      const Eigen::Matrix<double, 1, 10> ga = mu.transpose() * ea.J;
      const Eigen::Matrix<double, 1, 10> gb = mu.transpose() * eb.J;
      for (int i = 0; i < nz; ++i) {
        out.add(p.duration, global(a, k, i), -0.5 / p.intervals * ga(i));
        out.add(p.duration, global(b, k + 1, i), -0.5 / p.intervals * gb(i));
      }
      row += 7;
    }
  }
  row = row_accel_;
  for (const Phase& p : phases_) {
    if (!p.powered) continue;
    const double c = 2.0 * accel_max_ / (p.intervals * p.intervals);
    double sum = 0.0;
    for (int k = 0; k < p.intervals; ++k) {
      for (int i = 0; i < 4; ++i) sum += (k == 0 ? 0.5 : 1.0) * lambda(row++);
    }
    out.add(p.duration, p.duration, -c * sum);
  }
  const int f = stateVar(n_nodes_ - 1);
  double wv[3] = {2.0 * lambda(row_speed_), 2.0 * lambda(row_speed_), 2.0 * lambda(row_speed_)};
  if (row_approach_ >= 0) {
    const double smin = std::sin(req_.limits.approach_min_deg.value_or(0.0) * kDegToRad);
    const double smax = std::sin(req_.limits.approach_max_deg.value_or(90.0) * kDegToRad);
    const double l0 = lambda(row_approach_), l1 = lambda(row_approach_ + 1),
                 l2 = lambda(row_approach_ + 2);
    for (int i = 0; i < 3; ++i) {
      wv[i] += -2.0 * (l0 * smin * smin + l1 * smax * smax) + 2.0 * l2;
      if (i == 1) wv[i] += 2.0 * (l0 + l1);
    }
  }
  for (int i = 0; i < 3; ++i) out.add(f + 3 + i, f + 3 + i, wv[i]);
  // The clearance rows' curvature is left out (Gauss-Newton for the terrain term): terrain
  // distance fields give gradients, not Hessians. A reach row's is 2 I in its node's position.
  for (int j = 0; j < n_reach_; ++j) {
    const int s = stateVar(reachNode(j));
    for (int i = 0; i < 3; ++i) out.add(s + i, s + i, 2.0 * lambda(row_reach_ + j));
  }
}

std::vector<SparsityEntry> HopCollocation::jacobianStructure() const {
  std::vector<SparsityEntry> e;
  StructureSink sink{e, false};
  emitJacobian(&guess_, sink);
  return e;
}

void HopCollocation::jacobianValues(const Eigen::VectorXd& x, Eigen::VectorXd& values) const {
  ValueSink sink{values};
  emitJacobian(&x, sink);
}

std::vector<SparsityEntry> HopCollocation::hessianStructure() const {
  std::vector<SparsityEntry> e;
  StructureSink sink{e, true};
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(n_cons_);
  emitHessian(&guess_, 1.0, &lambda, sink);
  return e;
}

void HopCollocation::hessianValues(const Eigen::VectorXd& x, double obj_factor,
                                   const Eigen::VectorXd& lambda, Eigen::VectorXd& values) const {
  ValueSink sink{values};
  emitHessian(&x, obj_factor, &lambda, sink);
}

void HopCollocation::buildGuess() {
  guess_.setZero(n_vars_);
  const double g = g_;
  const double m0 = M_;
  const double c = req_.robot.thruster.isp * kStandardGravity;  // exhaust speed [m/s]
  const double mdot = req_.robot.thruster.thrust_max / c;
  const double t_dry = std::max(0.0, (m0 - req_.robot.dryMass()) / mdot);
  const bool lifts = req_.robot.thruster.thrust_max > m0 * g;
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d delta = req_.target_W - req_.start_W;

  // A constant-direction full-thrust burn, its mass falling by the rocket equation, and a coast
  // through the apex to the target. The apex height H is that of the slowest ballistic arc
  // through the target (launched on the bisector of the vertical and the line to the target,
  // impulsiveBound), and at least enough for the arrival to fall at the required descent speed.
  // With the thrust tilted by theta towards the target, the apex fixes the burn time (bisection:
  // the apex rises with it) and the horizontal travel fixes theta (bisection: the travel grows
  // with the tilt). Straight up this is the burn-coast closed form (burn_coast.hpp), the optimum
  // itself, so that Ipopt may start with a small barrier; tilted, it misses little more than the
  // optimum's slow turn of the thrust.
  const Eigen::Vector2d dir_h = std::hypot(delta.x(), delta.y()) > 1e-12
                                    ? Eigen::Vector2d(delta.x(), delta.y()).normalized()
                                    : Eigen::Vector2d(1.0, 0.0);
  const double dh = std::hypot(delta.x(), delta.y());
  const double dz = delta.z();
  const double reach = std::hypot(dz, dh);
  const double phi = std::atan2(dz, dh);         // elevation of the target
  const double launch = 0.25 * kPi - 0.5 * phi;  // from the vertical
  const double descent = req_.limits.descentSpeedMin();
  double H = 0.5 * (dz + reach) * std::cos(launch) * std::cos(launch);
  H = std::max({H, dz + 0.5 * descent * descent / g, 0.02});
  struct Arc {
    double tb{0.0}, t_up{0.0}, t_dn{0.0}, travel{0.0};
    RocketBurn burn{};
  };
  auto arcWithBurn = [&](double theta, double tb) {
    Arc a;
    a.tb = tb;
    a.burn = rocketBurn(m0, mdot, c, tb);
    const double vz = std::cos(theta) * a.burn.speed - g * tb;
    a.t_up = std::max(vz, 0.0) / g;
    a.t_dn = std::sqrt(2.0 * std::max(H - dz, 0.0) / g);
    a.travel = std::sin(theta) * (a.burn.distance + a.burn.speed * (a.t_up + a.t_dn));
    return a;
  };
  auto arc = [&](double theta) {
    auto apex = [&](double tb) {
      const Arc a = arcWithBurn(theta, tb);
      const double vz = g * a.t_up;
      return std::cos(theta) * a.burn.distance - 0.5 * g * tb * tb + 0.5 * vz * vz / g;
    };
    double lo = 0.0, hi = t_dry;
    if (apex(hi) > H) {
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (apex(mid) < H ? lo : hi) = mid;
      }
    }
    return arcWithBurn(theta, 0.5 * (lo + hi));
  };
  double theta = 0.0;
  const double a0 = req_.robot.thruster.thrust_max / m0;
  if (lifts && dh > 0.0) {
    double lo = 0.0, hi = std::acos(std::min(1.0, g / a0)) * 0.999;
    for (int i = 0; i < 60; ++i) {
      theta = 0.5 * (lo + hi);
      (arc(theta).travel < dh ? lo : hi) = theta;
    }
    theta = 0.5 * (lo + hi);
  }
  const Arc best = lifts ? arc(theta) : Arc{};
  const double tb = best.tb;
  const double tc = std::max(best.t_up + best.t_dn, 0.05);
  const Eigen::Vector3d u(std::sin(theta) * dir_h.x(), std::sin(theta) * dir_h.y(),
                          std::cos(theta));
  auto burnState = [&](double t, Eigen::Vector3d& r, Eigen::Vector3d& v) {
    const RocketBurn b = rocketBurn(m0, mdot, c, t);
    r = b.distance * u - 0.5 * g * t * t * ez;
    v = b.speed * u - g * t * ez;
  };
  Eigen::Vector3d r_b, v_b;
  burnState(tb, r_b, v_b);
  const double alpha = std::atan2(u.x(), u.z());
  const double beta = std::asin(std::clamp(u.y(), -1.0, 1.0));
  const double mb = std::max(m0 - mdot * tb, req_.robot.dryMass());

  auto setNode = [&](int node, const Eigen::Vector3d& r, const Eigen::Vector3d& v, double m) {
    const int s = stateVar(node);
    guess_.segment<3>(s) = r / L_;
    guess_.segment<3>(s + 3) = v / V_;
    guess_(s + 6) = m / M_;
  };
  for (const Phase& p : phases_) {
    const bool burn = (&p == &phases_.front());
    const bool coast = !p.powered;
    const double T = burn ? tb : (coast ? tc : 1e-3);
    guess_(p.duration) = T / tau_;
    for (int k = 0; k <= p.intervals; ++k) {
      const double t = T * k / p.intervals;
      if (burn) {
        Eigen::Vector3d r, v;
        burnState(t, r, v);
        setNode(p.first_node + k, r, v, m0 - mdot * t);
      } else if (coast) {
        setNode(p.first_node + k, r_b + v_b * t - 0.5 * g * t * t * ez, v_b - g * t * ez, mb);
      } else {
        setNode(p.first_node + k, delta, v_b - g * tc * ez, mb);
      }
      if (p.powered) {
        const int cv = controlVar(p, k);
        guess_(cv) = (burn || full_thrust_) ? sigma_max_ : 0.0;
        guess_(cv + 1) = alpha;
        guess_(cv + 2) = beta;
      }
    }
  }
  // The ends are fixed exactly.
  setNode(0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), m0);
  guess_.segment<3>(stateVar(n_nodes_ - 1)) = delta_hat_;
}

HopSolution HopCollocation::decode(const Eigen::VectorXd& x) const {
  HopSolution sol;
  double t0 = 0.0;
  for (const Phase& p : phases_) {
    const double T = x(p.duration) * tau_;
    for (int k = 0; k <= p.intervals; ++k) {
      HopNode n;
      const int s = stateVar(p.first_node + k);
      // The last node of a phase is exactly the first of the next: times never step back.
      n.t = k == p.intervals ? t0 + T : t0 + T * k / p.intervals;
      n.p_W = req_.start_W + L_ * x.segment<3>(s);
      n.v_W = V_ * x.segment<3>(s + 3);
      n.mass = M_ * x(s + 6);
      if (p.powered) {
        const int c = controlVar(p, k);
        n.thrust_W = x(c) * F_ * Direction(x(c + 1), x(c + 2)).u;
      }
      sol.nodes.push_back(n);
    }
    if (p.powered) sol.burn_time += T;
    t0 += T;
  }
  sol.flight_time = t0;
  sol.propellant = M_ * (1.0 - x(stateVar(n_nodes_ - 1) + 6));
  sol.touchdown_speed = sol.nodes.back().v_W.norm();
  return sol;
}

}  // namespace cliffhop::hop
