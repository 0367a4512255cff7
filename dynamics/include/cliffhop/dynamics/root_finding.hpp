#pragma once
/// \file root_finding.hpp
/// Brent's method for a bracketed root of a scalar function of one variable (R. P. Brent,
/// "Algorithms for Minimization without Derivatives", 1973, ch. 4, procedure zero): inverse
/// quadratic interpolation and secant steps safeguarded by bisection, so it converges
/// superlinearly on smooth functions and never worse than bisection.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace cliffhop::dynamics {

/// Outcome of brentRoot().
struct RootResult {
  double x{0.0};          ///< the root estimate
  double f{0.0};          ///< f(x)
  int evaluations{0};     ///< calls of f made by brentRoot() (f(a), f(b) were given)
  bool converged{false};  ///< bracket shrunk below the tolerance (or f(x) = 0 exactly)
};

/// A root of \p f in the interval between \p a and \p b (in either order), given
/// \p fa = f(a) and \p fb = f(b) of opposite signs or one of them zero. Stops when the
/// bracket around the root is narrower than about \p tol + 4 eps |x| (so the estimate is
/// within that of a root), or after \p max_evaluations calls of f.
template <class F>
[[nodiscard]] RootResult brentRoot(F&& f, double a, double b, double fa, double fb, double tol,
                                   int max_evaluations = 100) {
  assert(tol > 0.0);
  if (fa == 0.0) return {a, fa, 0, true};
  if (fb == 0.0) return {b, fb, 0, true};
  assert((fa > 0.0) != (fb > 0.0));
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  double c = b;
  double fc = fb;
  double d = b - a;
  double e = d;
  RootResult out;
  for (;;) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      d = b - a;
      e = d;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b is the best estimate so far
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2.0 * kEps * std::abs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0.0) {
      out.x = b;
      out.f = fb;
      out.converged = true;
      return out;
    }
    if (out.evaluations >= max_evaluations) break;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      // Interpolate: secant if only two distinct points, inverse quadratic otherwise.
      const double s = fb / fa;
      double p = 0.0;
      double q = 0.0;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        const double qa = fa / fc;
        const double r = fb / fc;
        p = s * (2.0 * xm * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      const double min1 = 3.0 * xm * q - std::abs(tol1 * q);
      const double min2 = std::abs(e * q);
      if (2.0 * p < std::min(min1, min2)) {
        e = d;  // accept the interpolation
        d = p / q;
      } else {
        d = xm;  // bisect
        e = d;
      }
    } else {
      d = xm;  // bounds shrink too slowly: bisect
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : std::copysign(tol1, xm);
    fb = f(b);
    ++out.evaluations;
  }
  out.x = b;
  out.f = fb;
  out.converged = false;
  return out;
}

}  // namespace cliffhop::dynamics
