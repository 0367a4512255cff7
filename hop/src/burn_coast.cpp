#include "cliffhop/hop/burn_coast.hpp"

#include <cassert>
#include <cmath>

#include "cliffhop/core/constants.hpp"

namespace cliffhop::hop {

BurnCoastHop burnCoastForBurnTime(double m0, double thrust, double isp, double g,
                                  double burn_time) {
  assert(thrust > m0 * g && burn_time >= 0.0);
  const double c = isp * kStandardGravity;  // exhaust speed [m/s]
  const double mdot = thrust / c;
  assert(mdot * burn_time < m0);
  BurnCoastHop h;
  h.burn_time = burn_time;
  h.propellant = mdot * burn_time;
  // With eps = mdot tb / m0 the fraction of the mass burnt: v(tb) = -c ln(1 - eps) - g tb and
  // the burn height is c (m0/mdot) f(eps) - g tb^2/2, f(eps) = eps + (1 - eps) ln(1 - eps).
  // f cancels badly for small eps (large Isp, short burns): use its series there,
  // f = sum_{k>=2} eps^k / (k (k - 1)).
  const double eps = mdot * burn_time / m0;
  double f = 0.0;
  if (eps < 1e-3) {
    double term = eps * eps;
    for (int k = 2; k <= 9; ++k, term *= eps) f += term / (k * (k - 1));
  } else {
    f = eps + (1.0 - eps) * std::log1p(-eps);
  }
  h.burnout_speed = -c * std::log1p(-eps) - g * burn_time;
  h.burnout_height = c * (m0 / mdot) * f - 0.5 * g * burn_time * burn_time;
  h.coast_time = h.burnout_speed / g;
  h.flight_time = h.burn_time + h.coast_time;
  h.rise = h.burnout_height + h.burnout_speed * h.burnout_speed / (2.0 * g);
  return h;
}

std::optional<BurnCoastHop> burnCoastForRise(double m0, double thrust, double isp, double g,
                                             double rise) {
  if (!(thrust > m0 * g) || !(rise >= 0.0)) return std::nullopt;
  if (rise == 0.0) return burnCoastForBurnTime(m0, thrust, isp, g, 0.0);
  // The rise grows monotonically with the burn time (the thrust-to-weight ratio only grows as
  // mass is burnt). Bracket, then bisect to machine precision; the closed form is cheap.
  const double mdot = thrust / (isp * kStandardGravity);
  const double t_dry = 0.999999 * m0 / mdot;  // cannot burn the whole robot
  double lo = 0.0;
  double hi = std::min(1.0, t_dry);
  while (burnCoastForBurnTime(m0, thrust, isp, g, hi).rise < rise) {
    if (hi >= t_dry) return std::nullopt;  // not even burning everything reaches it
    lo = hi;
    hi = std::min(2.0 * hi, t_dry);
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (burnCoastForBurnTime(m0, thrust, isp, g, mid).rise < rise ? lo : hi) = mid;
  }
  return burnCoastForBurnTime(m0, thrust, isp, g, 0.5 * (lo + hi));
}

double impulsivePropellantBound(double m0, double isp, double g, double rise) {
  const double dv = std::sqrt(2.0 * g * rise);
  return m0 * (1.0 - std::exp(-dv / (isp * kStandardGravity)));
}

}  // namespace cliffhop::hop
