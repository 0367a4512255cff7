#include "cliffhop/dynamics/gravity.hpp"

#include <cmath>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::dynamics {

GravityField GravityField::uniform(double g) {
  if (!(g > 0.0) || !std::isfinite(g)) {
    throw InputError("must be > 0 m/s^2, got " + formatNumber(g), "surface_gravity_m_s2");
  }
  GravityField f;
  f.uniform_ = true;
  f.g_ = g;
  return f;
}

GravityField GravityField::inverseSquare(double gm, double radius) {
  if (!(gm > 0.0) || !std::isfinite(gm)) {
    throw InputError("must be > 0 m^3/s^2, got " + formatNumber(gm), "gm_m3_s2");
  }
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw InputError("must be > 0 m, got " + formatNumber(radius), "mean_radius_m");
  }
  GravityField f;
  f.uniform_ = false;
  f.gm_ = gm;
  f.radius_ = radius;
  f.g_ = gm / (radius * radius);
  return f;
}

GravityField GravityField::of(const Body& body) {
  return body.gravity_model == GravityModel::kUniform ? uniform(body.surface_gravity)
                                                      : inverseSquare(body.gm, body.mean_radius);
}

double GravityField::escapeSpeed() const {
  if (uniform_) return std::numeric_limits<double>::infinity();
  return std::sqrt(2.0 * gm_ / radius_);
}

}  // namespace cliffhop::dynamics
