#pragma once
/// \file hop_collocation.hpp
/// The least-propellant hop as a nonlinear program: trapezoidal direct collocation over phases
/// with free durations (a burn, a coast, optionally a braking burn), so that the switch from
/// burn to coast is exact rather than falling between nodes. Exact sparse Jacobians and
/// Hessians, all in nondimensional units (length by the hop distance, time by
/// sqrt(distance / g), mass by the take-off mass), since gravity spans 0.0058 to 9.8 m/s^2.
///
/// Per node: position, velocity, mass. Per node of a powered phase: thrust magnitude sigma in
/// [0, T_max] and the two angles of its direction, u = (cos b sin a, sin b, cos b cos a), whose
/// rates the reaction wheels bound (a linear constraint per interval). A coast has no controls;
/// in uniform gravity the trapezoidal rule is exact on it. Every interior node keeps its
/// clearance from the terrain and its tethers slack (HopRequest::reach).
///
/// The cost is the propellant in units of the initial guess's, of order one at the optimum. The
/// guess (\ref initialGuess) is a full-thrust burn in one direction by the rocket equation and a
/// coast: straight up, the burn-coast closed form, which a warm-started Ipopt refines in a few
/// iterations (docs/hop-optimisation.md).

#include <vector>

#include "cliffhop/hop/hop_request.hpp"
#include "cliffhop/hop/hop_solution.hpp"
#include "cliffhop/hop/nlp.hpp"

namespace cliffhop::hop {

/// Discretisation of a hop.
struct HopMesh {
  int burn_intervals{6};   ///< trapezoidal intervals of the burn
  int coast_intervals{4};  ///< intervals of the coast (exact in uniform gravity)
  int brake_intervals{0};  ///< intervals of a final braking burn; 0 for none
  /// Burn at full thrust in every powered phase. The least-propellant thrust magnitude is
  /// bang-bang (Pontryagin: the primer vector switches it between 0 and T_max), so the phases
  /// carry the switches exactly and only their durations and the thrust direction are free.
  /// With a free magnitude the trapezoidal rule admits a cheaper-looking ramp in the last
  /// interval of a burn, a local optimum about 1 % above the true one.
  bool full_thrust{true};
};

/// The hop NLP. Construct, hand to a solver, then decode the solver's x with \ref decode.
class HopCollocation final : public Nlp {
 public:
  HopCollocation(const HopRequest& request, const HopMesh& mesh);

  int numVariables() const override { return n_vars_; }
  int numConstraints() const override { return n_cons_; }
  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl,
              Eigen::VectorXd& gu) const override;
  Eigen::VectorXd initialGuess() const override { return guess_; }
  double objective(const Eigen::VectorXd& x) const override;
  void objectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const override;
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override;
  std::vector<SparsityEntry> jacobianStructure() const override;
  void jacobianValues(const Eigen::VectorXd& x, Eigen::VectorXd& values) const override;
  std::vector<SparsityEntry> hessianStructure() const override;
  void hessianValues(const Eigen::VectorXd& x, double obj_factor, const Eigen::VectorXd& lambda,
                     Eigen::VectorXd& values) const override;

  /// Replace the initial guess (e.g. by a solution of a neighbouring hop).
  void setInitialGuess(const Eigen::VectorXd& x) { guess_ = x; }

  /// The trajectory encoded by \p x, in SI units; propellant, times and touchdown speed filled.
  [[nodiscard]] HopSolution decode(const Eigen::VectorXd& x) const;

  /// Length [m], time [s] and mass [kg] scales of the nondimensional problem.
  [[nodiscard]] double lengthScale() const { return L_; }
  [[nodiscard]] double timeScale() const { return tau_; }
  [[nodiscard]] double massScale() const { return M_; }

 private:
  struct Phase {
    bool powered{false};
    int intervals{0};
    int first_node{0};  // global index of its first node
    int duration{0};    // variable index of its duration
    int controls{-1};   // variable index of its first control (powered only)
  };
  struct Emitter;  // shared by the structure and value passes

  void layout(const HopMesh& mesh);
  void buildGuess();
  template <class E>
  void emitJacobian(const Eigen::VectorXd* x, E& out) const;
  template <class E>
  void emitHessian(const Eigen::VectorXd* x, double obj_factor, const Eigen::VectorXd* lambda,
                   E& out) const;

  // Nondimensional dynamics at one node: f (7), its Jacobian in (state 7, control 3), and the
  // Hessian of mu' f in the 10 node variables.
  struct NodeEval {
    Eigen::Matrix<double, 7, 1> f;
    Eigen::Matrix<double, 7, 10> J;
  };
  [[nodiscard]] NodeEval evalNode(const double* s, const double* w) const;
  void nodeHessian(const double* s, const double* w, const Eigen::Matrix<double, 7, 1>& mu,
                   Eigen::Matrix<double, 10, 10>& H) const;
  [[nodiscard]] Eigen::Vector3d gravityHat(const Eigen::Vector3d& r_hat,
                                           Eigen::Matrix3d* grad) const;

  [[nodiscard]] int stateVar(int node) const { return 7 * node; }
  [[nodiscard]] int controlVar(const Phase& p, int k) const { return p.controls + 3 * k; }
  [[nodiscard]] double clearanceRequired(int node) const;
  // The node of reach row \p row (the rows of one interior node, one per tether, then the next
  // node's), and its nondimensional offset from the row's tether's anchor.
  [[nodiscard]] int reachNode(int row) const;
  [[nodiscard]] Eigen::Vector3d reachOffset(const Eigen::VectorXd& x, int row) const;

  HopRequest req_;
  std::vector<Phase> phases_;
  int n_nodes_{0};
  int n_vars_{0};
  int n_cons_{0};
  int row_defects_{0}, row_slew_{0}, row_speed_{0}, row_approach_{-1}, row_time_{0},
      row_clearance_{-1};
  int n_clearance_{0};
  int row_reach_{-1}, n_reach_{0};  // tethers kept slack: interior nodes x HopRequest::reach
  int row_gap_{0}, n_gaps_{0};      // slew of the thrust across a coast between two burns
  int row_accel_{0};                // angular acceleration of the steering (wheel torque)

  // Scales and nondimensional constants.
  double L_{1.0}, tau_{1.0}, M_{1.0}, g_{1.0}, V_{1.0}, F_{1.0};
  double kappa_{0.0};            // mass flow per unit nondimensional thrust
  double sigma_max_{0.0};        // T_max / (M g)
  double rate_max_{0.0};         // slew rate limit (wheel momentum), nondimensional
  double accel_max_{0.0};        // slew acceleration limit (wheel torque), nondimensional
  double mass_min_{0.0};         // dry mass / M
  double objective_scale_{1.0};  // 1 / the guess's propellant fraction
  bool full_thrust_{true};
  Eigen::Vector3d delta_hat_{Eigen::Vector3d::Zero()};  // (target - start) / L
  Eigen::VectorXd guess_;
};

}  // namespace cliffhop::hop
