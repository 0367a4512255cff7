#pragma once
/// \file wm_surface.hpp
/// The 3-D Weierstrass–Mandelbrot (W-M) rough surface of the paper's eqs. 6–7, in the form of
/// Ausloos & Berman (1985) and Yan & Komvopoulos (1998), with the corrections of
/// shared/docs/paper-notes.md:
///
///     z(x, y) = C sum_{m=1..M} sum_{n=0..n_max} gamma^((D_s - 3) n)
///               { cos phi_mn - cos[ 2 pi gamma^n r / L cos(atan2(y, x) - pi m / M) + phi_mn ] }
///     C       = L (G / L)^(D_s - 2) (ln gamma / M)^(1/2),   n_max = int(log(L / L_s) / log gamma)
///
/// with r = |(x, y)| and phases phi_mn independent and uniform on [0, 2 pi) from a seeded
/// cliffhop::Xoshiro256StarStar (core/random.hpp; drawn in the order m = 1..M, n = 0..n_max). Since
/// r cos(atan2(y, x) - a) = x cos a + y sin a, each term is a plane wave of wavenumber
/// 2 pi gamma^n / L along the ridge direction a = pi m / M: that is how it is evaluated (no
/// atan2, smooth at the origin, analytic gradient). Coordinates (x, y) lie in the mean plane of
/// the surface; z is the height above it. All lengths are metres.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::terrain {

/// Parameters of a W-M surface (eqs. 6–7).
///
/// Defaults: a rock surface at the scale of microspine tips. D_s = 2.5 (rock joints
/// 2.46–2.52), gamma = 1.5 and M = 10 are the notes' typical rock values. L = 10 mm is the
/// largest wavelength, larger than the few-mm drag of a spine; L_s = 2 um is the smallest
/// wavelength, a few times the Hertz contact radius of a loaded spine tip (about 0.6 um at
/// 1.5 N), so finer roughness is averaged out by the contact. G = 2e-6 m sets the amplitude:
/// since the profile's RMS slope at the finest scale depends on G / L_s only
/// (slope^2 ~ pi^2 ln(gamma) (G/L_s)^(2 D_s - 4) / (1 - gamma^(4 - 2 D_s)), about 12 G/L_s at
/// D_s = 2.5), it gives RMS slopes of about 3.5 at 2 um and 1.1 at 20 um, the steep 10–100 um
/// asperities that let about 40 % of a skin's spines engage within 3 mm of drag
/// (docs/microspines.md).
struct WmParams {
  double fractal_dimension{2.5};     ///< surface fractal dimension D_s, 2 < D_s < 3 [-]
  double roughness{2e-6};            ///< fractal roughness G [m]
  double sample_length{10e-3};       ///< sample length L, the largest wavelength [m]
  double gamma{1.5};                 ///< frequency density gamma > 1 [-]
  int ridges{10};                    ///< number of superposed ridges M [-]
  double smallest_wavelength{2e-6};  ///< smallest wavelength resolved L_s [m]
  int seed{1};                       ///< seed of the phases phi_mn

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("fractal_dimension", s.fractal_dimension, Bounds::open(2.0, 3.0), "-",
             "surface fractal dimension D_s (rock 2.3-2.9, joints 2.46-2.52)");
    v.number("roughness_m", s.roughness, Bounds::positive(), "m",
             "fractal roughness G of eq. 7 (a length; larger is rougher)");
    v.number("sample_length_m", s.sample_length, Bounds::positive(), "m",
             "sample length L of eqs. 6-7, the largest wavelength");
    v.number("gamma", s.gamma, Bounds{1.0, 1e3, true, false}, "-",
             "frequency density gamma > 1 of the W-M series (typical 1.5)");
    v.integer("ridges", s.ridges, IntBounds{1, 1000}, "number of superposed ridges M (typical 10)");
    v.number("smallest_wavelength_m", s.smallest_wavelength, Bounds::positive(), "m",
             "smallest wavelength L_s resolved; n_max = int(log(L/L_s)/log(gamma))");
    v.integer("seed", s.seed, IntBounds{0, 2147483647}, "seed of the random phases phi_mn");
  }

  /// Highest frequency index n_max = int(log(L/L_s)/log(gamma)) (a relative 1e-9 guards the
  /// floor against rounding when L/L_s is an exact power of gamma).
  [[nodiscard]] int maxLevel() const;
  /// Number of plane-wave terms M (n_max + 1).
  [[nodiscard]] std::size_t termCount() const;
  /// Amplitude constant C of eq. 7 [m].
  [[nodiscard]] double amplitudeConstant() const;

  /// Checks every declared range and the cross-field rules (L_s < L, at most 200000 terms);
  /// throws InputError naming the key.
  void validate() const;
};

/// Height, slope and curvature of a profile z(s) along a line.
struct ProfileSample {
  double z{0.0};    ///< height [m]
  double dz{0.0};   ///< dz/ds [-]
  double d2z{0.0};  ///< d2z/ds2 [1/m]
};

class WmProfileBasis;

/// A W-M surface: immutable after construction, cheap to copy; safe to read from threads.
class WmSurface {
 public:
  /// Validates \p params (InputError naming the key) and precomputes every term.
  explicit WmSurface(const WmParams& params);

  [[nodiscard]] const WmParams& params() const noexcept { return params_; }
  /// Number of plane-wave terms M (n_max + 1).
  [[nodiscard]] std::size_t termCount() const noexcept { return amp_.size(); }

  /// Height z(x, y) [m]; z(0, 0) = 0.
  [[nodiscard]] double height(double x, double y) const noexcept;
  /// Gradient (dz/dx, dz/dy), analytic [-].
  [[nodiscard]] Eigen::Vector2d gradient(double x, double y) const noexcept;
  /// Height and gradient in one pass.
  [[nodiscard]] double heightAndGradient(double x, double y, Eigen::Vector2d& grad) const noexcept;
  /// Unit normal (-dz/dx, -dz/dy, 1)/|.| of the surface, pointing out of the rock.
  [[nodiscard]] Eigen::Vector3d normal(double x, double y) const noexcept;
  /// Surface angle theta = atan(|grad z|): the angle of the normal to the mean-plane normal [rad].
  [[nodiscard]] double surfaceAngle(double x, double y) const noexcept;

  /// Heights at the points (x[i], y[i]); the spans must have equal sizes.
  void heights(std::span<const double> x, std::span<const double> y, std::span<double> z) const;

  /// Heights z(origin + s_i u) at s_i = i * spacing, i = 0..count-1, along the unit direction
  /// u = (cos direction, sin direction) (the drag direction of a spine).
  [[nodiscard]] std::vector<double> profile(const Eigen::Vector2d& origin, double direction_rad,
                                            double spacing, std::size_t count) const;
  /// Height, slope and curvature along the same line (analytic derivatives in s).
  [[nodiscard]] std::vector<ProfileSample> profileWithDerivatives(const Eigen::Vector2d& origin,
                                                                  double direction_rad,
                                                                  double spacing,
                                                                  std::size_t count) const;

  /// Fills z, dz/ds, d2z/ds2 at s_i = (first + i) * basis.spacing(), i = 0..n-1, along the
  /// line through \p origin in the direction of \p basis. Fast path for long, fine profiles:
  /// angle-addition tables make the inner loop a vectorisable multiply-add.
  void sampleProfile(const WmProfileBasis& basis, const Eigen::Vector2d& origin, std::int64_t first,
                     std::size_t n, double* z, double* dz, double* d2z) const;

 private:
  friend class WmProfileBasis;
  WmParams params_;
  double offset_{0.0};         // sum of C gamma^((D-3)n) cos phi
  std::vector<double> amp_;    // C gamma^((D-3)n)
  std::vector<double> kx_;     // 2 pi gamma^n / L cos(pi m / M)
  std::vector<double> ky_;     // 2 pi gamma^n / L sin(pi m / M)
  std::vector<double> phase_;  // phi_mn
};

/// Precomputed angle-addition tables of one surface for profiles in one direction at one
/// spacing; reusable for every origin (every spine dragged the same way).
class WmProfileBasis {
 public:
  /// Block length of the tables (samples).
  static constexpr std::size_t kBlock = 64;

  WmProfileBasis(const WmSurface& surface, double direction_rad, double spacing);

  [[nodiscard]] double spacing() const noexcept { return spacing_; }
  [[nodiscard]] double direction() const noexcept { return direction_; }
  [[nodiscard]] const Eigen::Vector2d& unit() const noexcept { return unit_; }

 private:
  friend class WmSurface;
  const WmSurface* surface_;
  double direction_;
  double spacing_;
  Eigen::Vector2d unit_;
  std::vector<double> kappa_;  // wavenumber of each term along the line [1/m]
  std::vector<double> tc_;     // cos(kappa_t * i * spacing), t-major, kBlock per term
  std::vector<double> ts_;     // sin(kappa_t * i * spacing)
};

}  // namespace cliffhop::terrain
