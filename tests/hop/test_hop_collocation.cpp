#include "cliffhop/hop/hop_collocation.hpp"

#include <gtest/gtest.h>

#include <map>

#include "cliffhop/hop/burn_coast.hpp"

namespace cliffhop::hop {
namespace {

// Dense Jacobian from the sparse emission (duplicates summed).
Eigen::MatrixXd denseJacobian(const Nlp& nlp, const Eigen::VectorXd& x) {
  const auto s = nlp.jacobianStructure();
  Eigen::VectorXd v(static_cast<Eigen::Index>(s.size()));
  nlp.jacobianValues(x, v);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nlp.numConstraints(), nlp.numVariables());
  for (std::size_t k = 0; k < s.size(); ++k)
    J(s[k].first, s[k].second) += v(static_cast<Eigen::Index>(k));
  return J;
}

Eigen::MatrixXd denseHessian(const Nlp& nlp, const Eigen::VectorXd& x,
                             const Eigen::VectorXd& lambda) {
  const auto s = nlp.hessianStructure();
  Eigen::VectorXd v(static_cast<Eigen::Index>(s.size()));
  nlp.hessianValues(x, 1.0, lambda, v);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nlp.numVariables(), nlp.numVariables());
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_GE(s[k].first, s[k].second);
    H(s[k].first, s[k].second) += v(static_cast<Eigen::Index>(k));
  }
  return H.selfadjointView<Eigen::Lower>();
}

// A point away from the guess so that every term is exercised.
Eigen::VectorXd perturbed(const Nlp& nlp, unsigned seed) {
  Eigen::VectorXd x = nlp.initialGuess();
  std::srand(seed);
  Eigen::VectorXd noise = Eigen::VectorXd::Random(x.size());
  return x + 0.05 * noise.cwiseProduct(x.cwiseAbs() + Eigen::VectorXd::Constant(x.size(), 0.1));
}

// \p exact_rows: leading constraint rows whose curvature is exact (the terrain clearance rows at
// the end use a Gauss-Newton approximation and are left out of the Hessian check).
void checkDerivatives(const HopRequest& req, const HopMesh& mesh, int exact_rows = -1) {
  const HopCollocation nlp(req, mesh);
  const Eigen::VectorXd x = perturbed(nlp, 7);
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  const Eigen::MatrixXd J = denseJacobian(nlp, x);
  Eigen::VectorXd gp(m), gm(m);
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    nlp.constraints(xp, gp);
    nlp.constraints(xm, gm);
    const Eigen::VectorXd fd = (gp - gm) / (2 * h);
    worst = std::max(worst, (fd - J.col(j)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6) << "Jacobian vs central differences";

  // Hessian of lambda' g against differences of the exact Jacobian.
  Eigen::VectorXd lambda = Eigen::VectorXd::Random(m);
  if (exact_rows >= 0) lambda.tail(m - exact_rows).setZero();
  const Eigen::MatrixXd H = denseHessian(nlp, x, lambda);
  double worst_h = 0.0;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    const Eigen::VectorXd fd = (denseJacobian(nlp, xp).transpose() * lambda -
                                denseJacobian(nlp, xm).transpose() * lambda) /
                               (2 * h);
    worst_h = std::max(worst_h, (fd - H.col(j)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_h, 1e-5) << "Hessian vs differences of the Jacobian";

  // Objective gradient (the cost is scaled to be of order one at the optimum: its gradient in
  // the final mass is large, and the check relative).
  Eigen::VectorXd grad(n);
  nlp.objectiveGradient(x, grad);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += 1e-6;
    xm(j) -= 1e-6;
    EXPECT_NEAR((nlp.objective(xp) - nlp.objective(xm)) / 2e-6, grad(j),
                1e-8 * std::max(1.0, std::abs(grad(j))));
  }
}

HopRequest marsHop(Eigen::Vector3d target) {
  HopRequest r;
  r.start_W = Eigen::Vector3d(0, 0.15, 0);
  r.target_W = target;
  return r;
}

TEST(HopCollocation, DerivativesUniformGravity) {
  checkDerivatives(marsHop({0.4, 0.15, 1.27}), HopMesh{});
}

TEST(HopCollocation, DerivativesWithBrakeAndApproach) {
  HopRequest r = marsHop({1.0, 0.15, 0.5});
  r.limits.approach_min_deg = 10.0;
  r.limits.approach_max_deg = 60.0;
  r.limits.clearance_margin = 0.1;
  checkDerivatives(r, HopMesh{4, 3, 2});
}

TEST(HopCollocation, DerivativesInverseSquareGravity) {
  HopRequest r = marsHop({30.0, 0.15, 200.0});
  r.gravity = dynamics::GravityField::inverseSquare(7.087e5, 11.08e3);
  checkDerivatives(r, HopMesh{5, 6, 0});
}

TEST(HopCollocation, DerivativesWithTerrainClearance) {
  HopRequest r = marsHop({0.2, 0.15, 1.5});
  // A wall with a bulge: distance to the surface y = 0.05 sin(z), approximately.
  r.terrain = SignedDistance{[](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    if (grad) *grad = Eigen::Vector3d(0, 1, -0.05 * std::cos(p.z()));
    return p.y() - 0.05 * std::sin(p.z());
  }};
  HopRequest flat = r;
  flat.terrain.reset();
  checkDerivatives(r, HopMesh{}, HopCollocation(flat, HopMesh{}).numConstraints());
}

TEST(HopCollocation, DerivativesWithTethersHeldSlack) {
  // Two tethers, on a braking mesh: the reach rows' gradients and curvature are exact.
  HopRequest r = marsHop({1.0, 0.15, 0.5});
  r.reach.push_back({Eigen::Vector3d(0.5, 0.15, -0.8), 1.2});
  r.reach.push_back({Eigen::Vector3d(-0.4, 0.3, 0.6), 1.6});
  checkDerivatives(r, HopMesh{4, 3, 2});
  const HopCollocation free(marsHop({1.0, 0.15, 0.5}), HopMesh{4, 3, 2});
  const HopCollocation held(r, HopMesh{4, 3, 2});
  // A row per interior node and tether.
  EXPECT_EQ(held.numConstraints() - free.numConstraints(), 2 * (4 + 3 + 2 + 1 - 2));
}

TEST(HopCollocation, GuessMeetsTheEndsAndBounds) {
  const HopCollocation nlp(marsHop({0.0, 0.15, 1.27}), HopMesh{});
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  Eigen::VectorXd xl(n), xu(n), gl(m), gu(m);
  nlp.bounds(xl, xu, gl, gu);
  const Eigen::VectorXd x = nlp.initialGuess();
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(x(i), xl(i) - 1e-9) << i;
    EXPECT_LE(x(i), xu(i) + 1e-9) << i;
  }
  // A straight-up guess is the burn-coast closed form, dynamically consistent but for the
  // trapezoidal rule's error in the burn.
  Eigen::VectorXd g(m);
  nlp.constraints(x, g);
  EXPECT_LT(g.head(7 * 10).cwiseAbs().maxCoeff(), 2e-5);
}

TEST(HopCollocation, GuessStraightUpIsTheBurnCoastClosedForm) {
  // The guess burns by the rocket equation: straight up it is the burn-coast hop whose apex lies
  // the required descent's fall above the target, so that it touches down at that speed.
  const HopRequest req = marsHop({0.0, 0.15, 1.27});
  const HopCollocation nlp(req, HopMesh{});
  const HopSolution guess = nlp.decode(nlp.initialGuess());
  const double v = req.limits.descentSpeedMin();
  const auto ref = burnCoastForRise(req.robot.mass, req.robot.thruster.thrust_max,
                                    req.robot.thruster.isp, 3.71, 1.27 + v * v / (2 * 3.71));
  ASSERT_TRUE(ref);
  EXPECT_NEAR(guess.burn_time / ref->burn_time, 1.0, 1e-9);
  EXPECT_NEAR(guess.propellant / ref->propellant, 1.0, 1e-9);
  EXPECT_NEAR(guess.nodes.back().v_W.z(), -v, 1e-9);
}

TEST(HopCollocation, GuessDefectsAreTheTrapezoidalRulesOnly) {
  // Exact states at the nodes leave only the trapezoidal rule's local error in the defects,
  // third order in the interval: doubling the burn's intervals shrinks the worst defect by
  // about eight (four would mean a first-order inconsistency left in the guess).
  auto worstDefect = [](int burn_intervals) {
    const HopCollocation nlp(marsHop({0.8, 0.15, 1.27}), HopMesh{burn_intervals, 4, 0});
    Eigen::VectorXd g(nlp.numConstraints());
    nlp.constraints(nlp.initialGuess(), g);
    return g.head(7 * (burn_intervals + 4)).cwiseAbs().maxCoeff();
  };
  const double coarse = worstDefect(6), fine = worstDefect(12);
  EXPECT_GT(coarse, 0.0);
  EXPECT_GT(coarse / fine, 6.0) << coarse << " " << fine;
}

TEST(HopSolution, ThrustIsPiecewiseLinearAndSwitchesAtRepeatedTimes) {
  auto node = [](double t, double thrust_z) {
    HopNode n;
    n.t = t;
    n.mass = 3.0;
    n.thrust_W = Eigen::Vector3d(0, 0, thrust_z);
    return n;
  };
  HopSolution s;
  s.nodes = {node(0.0, 10), node(1.0, 20), node(1.0, 0), node(2.0, 0)};
  EXPECT_DOUBLE_EQ(s.thrustAt(0.5).z(), 15.0);
  EXPECT_DOUBLE_EQ(s.thrustAt(1.5).z(), 0.0);
  EXPECT_DOUBLE_EQ(s.thrustAt(3.0).z(), 0.0);
}

}  // namespace
}  // namespace cliffhop::hop
