#include "cliffhop/hop/ipopt_solver.hpp"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

namespace cliffhop::hop {

const char* toString(NlpStatus s) {
  switch (s) {
    case NlpStatus::kSolved:
      return "solved";
    case NlpStatus::kSolvedAcceptable:
      return "solved_acceptable";
    case NlpStatus::kInfeasible:
      return "infeasible";
    case NlpStatus::kIterationLimit:
      return "iteration_limit";
    case NlpStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

// The TNLP view of an Nlp. Duplicate structure entries are merged here, since Ipopt sums
// duplicates in the Jacobian but its Hessian handling is clearer with unique entries.
class TnlpAdapter : public Ipopt::TNLP {
 public:
  explicit TnlpAdapter(const Nlp& nlp) : nlp_(nlp) {
    n_ = nlp.numVariables();
    m_ = nlp.numConstraints();
    compact(nlp.jacobianStructure(), jac_rows_, jac_cols_, jac_map_);
    compact(nlp.hessianStructure(), hess_rows_, hess_cols_, hess_map_);
    x_.resize(n_);
    lambda_.resize(m_);
    raw_jac_.resize(static_cast<Eigen::Index>(jac_map_.size()));
    raw_hess_.resize(static_cast<Eigen::Index>(hess_map_.size()));
    result_.x = nlp.initialGuess();
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    nnz_jac = static_cast<Index>(jac_rows_.size());
    nnz_h = static_cast<Index>(hess_rows_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    Eigen::VectorXd vxl(n), vxu(n), vgl(m), vgu(m);
    nlp_.bounds(vxl, vxu, vgl, vgu);
    std::copy(vxl.data(), vxl.data() + n, xl);
    std::copy(vxu.data(), vxu.data() + n, xu);
    std::copy(vgl.data(), vgl.data() + m, gl);
    std::copy(vgu.data(), vgu.data() + m, gu);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x) {
      const Eigen::VectorXd x0 = nlp_.initialGuess();
      std::copy(x0.data(), x0.data() + n, x);
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = nlp_.objective(view(n, x));
    return std::isfinite(f);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    Eigen::VectorXd g(n);
    nlp_.objectiveGradient(view(n, x), g);
    std::copy(g.data(), g.data() + n, grad);
    return g.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::VectorXd v(m);
    nlp_.constraints(view(n, x), v);
    std::copy(v.data(), v.data() + m, g);
    return v.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
      std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
      return true;
    }
    nlp_.jacobianValues(view(n, x), raw_jac_);
    scatter(raw_jac_, jac_map_, values, jac_rows_.size());
    return raw_jac_.allFinite();
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
      std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
      return true;
    }
    std::copy(lambda, lambda + m, lambda_.data());
    nlp_.hessianValues(view(n, x), obj_factor, lambda_, raw_hess_);
    scatter(raw_hess_, hess_map_, values, hess_rows_.size());
    return raw_hess_.allFinite();
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_.objective = obj;
  }

  NlpResult& result() { return result_; }

 private:
  const Eigen::VectorXd& view(Index n, const Number* x) {
    std::copy(x, x + n, x_.data());
    return x_;
  }

  static void compact(const std::vector<SparsityEntry>& entries, std::vector<Index>& rows,
                      std::vector<Index>& cols, std::vector<std::size_t>& map) {
    std::vector<SparsityEntry> unique(entries);
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    for (const auto& [r, c] : unique) {
      rows.push_back(r);
      cols.push_back(c);
    }
    map.reserve(entries.size());
    for (const auto& e : entries) {
      map.push_back(static_cast<std::size_t>(std::lower_bound(unique.begin(), unique.end(), e) -
                                             unique.begin()));
    }
  }

  static void scatter(const Eigen::VectorXd& raw, const std::vector<std::size_t>& map,
                      Number* values, std::size_t nnz) {
    std::fill(values, values + nnz, 0.0);
    for (std::size_t k = 0; k < map.size(); ++k)
      values[map[k]] += raw(static_cast<Eigen::Index>(k));
  }

  const Nlp& nlp_;
  Index n_{0};
  Index m_{0};
  std::vector<Index> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  std::vector<std::size_t> jac_map_, hess_map_;
  Eigen::VectorXd x_, lambda_, raw_jac_, raw_hess_;
  NlpResult result_;
};

std::mutex& ipoptMutex() {
  static std::mutex m;
  return m;
}

// Ipopt's registry of its options, built once: registering them costs a warm hop solve 5 % and
// destroying them as much again. Every solve runs on a clone, which shares the registry and
// the journalist and starts from an empty list of options (this one never solves or holds any).
Ipopt::IpoptApplication& prototypeApplication() {
  static const Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  return *app;
}

double violation(const Nlp& nlp, const Eigen::VectorXd& x) {
  const int n = nlp.numVariables();
  const int m = nlp.numConstraints();
  Eigen::VectorXd xl(n), xu(n), gl(m), gu(m), g(m);
  nlp.bounds(xl, xu, gl, gu);
  nlp.constraints(x, g);
  double v = 0.0;
  for (int i = 0; i < n; ++i) v = std::max({v, xl(i) - x(i), x(i) - xu(i)});
  for (int i = 0; i < m; ++i) v = std::max({v, gl(i) - g(i), g(i) - gu(i)});
  return v;
}

}  // namespace

NlpResult solveWithIpopt(const Nlp& nlp, const IpoptSettings& settings) {
  std::lock_guard<std::mutex> lock(ipoptMutex());
  // MUMPS allocates and frees large workspaces on every factorisation; keeping glibc from
  // returning them to the system makes solve times steadier (docs: design notes).
  static const bool malloc_tuned = [] {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    return true;
  }();
  (void)malloc_tuned;

  Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(nlp);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = prototypeApplication().clone();
  auto& o = *app->Options();
  o.SetIntegerValue("print_level", settings.print_level);
  o.SetStringValue("sb", "yes");
  o.SetNumericValue("tol", settings.tolerance);
  o.SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetNumericValue("max_cpu_time", settings.max_time_s);
  o.SetStringValue("hessian_approximation", settings.exact_hessian ? "exact" : "limited-memory");
  o.SetStringValue("linear_solver", "mumps");
  o.SetIntegerValue("mumps_mem_percent", 100);
  o.SetIntegerValue("mumps_scaling", 0);
  o.SetIntegerValue("mumps_permuting_scaling", 0);
  o.SetIntegerValue("min_refinement_steps", settings.min_refinement_steps);
  if (settings.warm_start) {
    o.SetNumericValue("mu_init", settings.mu_init);
    o.SetNumericValue("bound_push", 1e-6);
    o.SetNumericValue("bound_frac", 1e-6);
    o.SetStringValue("bound_mult_init_method", "mu-based");
  }

  NlpResult& r = tnlp->result();
  for (const auto& [name, value] : settings.options) {
    auto reg = app->RegOptions()->GetOption(name);
    bool set = false;
    if (Ipopt::IsValid(reg)) {
      try {
        switch (reg->Type()) {
          case Ipopt::OT_Number:
            set = o.SetNumericValue(name, std::stod(value));
            break;
          case Ipopt::OT_Integer:
            set = o.SetIntegerValue(name, std::stoi(value));
            break;
          default:
            set = o.SetStringValue(name, value);
            break;
        }
      } catch (const std::exception&) {
        set = false;
      }
    }
    if (!set) {
      r.status = NlpStatus::kFailed;
      r.message = "Ipopt option '";
      r.message += name;
      r.message += "' = '";
      r.message += value;
      r.message += "' is unknown or invalid";
      return r;
    }
  }
  // Initialise from an empty stream, so that a stray ipopt.opt in the working directory is
  // never read.
  std::istringstream no_options;
  if (app->Initialize(no_options) != Ipopt::Solve_Succeeded) {
    r.status = NlpStatus::kFailed;
    r.message = "Ipopt failed to initialise";
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(tnlp);
  r.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (auto stats = app->Statistics(); Ipopt::IsValid(stats)) r.iterations = stats->IterationCount();

  switch (status) {
    case Ipopt::Solve_Succeeded:
      r.status = NlpStatus::kSolved;
      r.message = "optimal solution found";
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      r.status = NlpStatus::kSolvedAcceptable;
      r.message = "solved to acceptable level";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r.status = NlpStatus::kInfeasible;
      r.message = "converged to a point of local infeasibility";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      r.status = NlpStatus::kIterationLimit;
      r.message = "iteration or time limit reached";
      break;
    default:
      r.status = NlpStatus::kFailed;
      r.message = "Ipopt status " + std::to_string(static_cast<int>(status));
      break;
  }
  r.constraint_violation = violation(nlp, r.x);
  return r;
}

}  // namespace cliffhop::hop
