#pragma once
/// \file gravity.hpp
/// Gravity near a body's surface, in the wall frame W (x along the wall, y out of it, z up,
/// origin on the surface at the body's mean radius). Uniform gravity is a constant -g z; the
/// inverse-square model puts a point mass GM at (0, 0, -R), so that on Phobos a hop of
/// kilometres curves and one faster than escape speed does not return.

#include <limits>

#include <Eigen/Core>

#include "cliffhop/dynamics/body.hpp"

namespace cliffhop::dynamics {

/// A gravity field; a small value type.
class GravityField {
 public:
  /// Constant acceleration -g z [m/s^2].
  static GravityField uniform(double g);
  /// Point mass \p gm [m^3/s^2] at depth \p radius [m] below the origin.
  static GravityField inverseSquare(double gm, double radius);
  /// The field \p body's gravity_model selects.
  static GravityField of(const Body& body);

  /// Acceleration at \p p_W [m/s^2].
  [[nodiscard]] Eigen::Vector3d acceleration(const Eigen::Vector3d& p_W) const {
    if (uniform_) return {0.0, 0.0, -g_};
    const Eigen::Vector3d r = p_W - centre();
    const double n = r.norm();
    return -gm_ / (n * n * n) * r;
  }

  /// Potential per unit mass at \p p_W [J/kg]: g z, or -GM/|p - c|. The acceleration is
  /// minus its gradient; with the kinetic energy it makes the conserved energy of a coast.
  [[nodiscard]] double potential(const Eigen::Vector3d& p_W) const {
    if (uniform_) return g_ * p_W.z();
    return -gm_ / (p_W - centre()).norm();
  }

  /// Magnitude of gravity at the origin [m/s^2].
  [[nodiscard]] double surfaceGravity() const { return uniform_ ? g_ : gm_ / (radius_ * radius_); }
  /// True for the uniform model.
  [[nodiscard]] bool isUniform() const { return uniform_; }
  /// Speed above which a coast from the origin never returns [m/s]; infinite when uniform.
  [[nodiscard]] double escapeSpeed() const;
  /// Gravitational parameter [m^3/s^2] (0 when uniform).
  [[nodiscard]] double gm() const { return gm_; }
  /// Radius of the surface through the origin [m] (0 when uniform).
  [[nodiscard]] double radius() const { return radius_; }

 private:
  GravityField() = default;
  [[nodiscard]] Eigen::Vector3d centre() const { return {0.0, 0.0, -radius_}; }

  bool uniform_{true};
  double g_{0.0};
  double gm_{0.0};
  double radius_{0.0};
};

}  // namespace cliffhop::dynamics
