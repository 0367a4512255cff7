#include "cliffhop/terrain/microspine_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numeric>
#include <utility>
#include <vector>

#include "cliffhop/core/check_fields.hpp"
#include "cliffhop/core/random.hpp"

namespace cliffhop::terrain {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Empirical quantile q of sorted values (linear interpolation between order statistics).
double quantileSorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double w = pos - static_cast<double>(lo);
  return v[lo] * (1.0 - w) + v[hi] * w;
}

struct Moments {
  double mean{0.0}, std{0.0}, p05{0.0};
};
Moments moments(std::vector<double> v) {
  Moments m;
  if (v.empty()) return m;
  const double n = static_cast<double>(v.size());
  m.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.std = v.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  std::sort(v.begin(), v.end());
  m.p05 = quantileSorted(v, 0.05);
  return m;
}

/// Profile samples along the drag line, computed block by block as the drag proceeds.
class LazyProfile {
 public:
  LazyProfile(const WmSurface& surface, const WmProfileBasis& basis, Eigen::Vector2d origin,
              std::size_t capacity)
      : surface_(surface), basis_(basis), origin_(std::move(origin)) {
    z_.reserve(capacity);
    dz_.reserve(capacity);
    d2z_.reserve(capacity);
  }
  /// Makes samples 0..i available.
  void ensure(std::size_t i) {
    if (i < z_.size()) return;
    const std::size_t have = z_.size();
    const std::size_t want =
        ((i + 1 - have + WmProfileBasis::kBlock - 1) / WmProfileBasis::kBlock) *
        WmProfileBasis::kBlock;
    z_.resize(have + want);
    dz_.resize(have + want);
    d2z_.resize(have + want);
    surface_.sampleProfile(basis_, origin_, static_cast<std::int64_t>(have), want, &z_[have],
                           &dz_[have], &d2z_[have]);
  }
  [[nodiscard]] double z(std::size_t i) const { return z_[i]; }
  [[nodiscard]] double dz(std::size_t i) const { return dz_[i]; }
  [[nodiscard]] double d2z(std::size_t i) const { return d2z_[i]; }

 private:
  const WmSurface& surface_;
  const WmProfileBasis& basis_;
  Eigen::Vector2d origin_;
  std::vector<double> z_, dz_, d2z_;
};

/// Uniform double on [0, 1) and uniform index below n (multiply-shift) from \p rng.
double uniform(Xoshiro256StarStar& rng) { return uniform01Fine(rng()); }
std::size_t below(Xoshiro256StarStar& rng, std::size_t n) {
  return static_cast<std::size_t>(((rng() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
}

void checkSpine(const SpineGeometry& g) {
  if (!(g.tip_radius > 0.0) || !std::isfinite(g.tip_radius)) {
    throw InputError("must be > 0 m, got " + formatNumber(g.tip_radius), "tip_radius_m");
  }
  if (!(g.min_surface_angle > 0.0 && g.min_surface_angle < kPi)) {
    throw InputError("must be in (0, pi) rad, got " + formatNumber(g.min_surface_angle),
                     "min_surface_angle_rad");
  }
  if (!(g.approach_angle > 0.0 && g.approach_angle < 0.5 * kPi)) {
    throw InputError("must be in (0, pi/2) rad, got " + formatNumber(g.approach_angle),
                     "approach_angle_rad");
  }
}

double defaultSpacing(const WmSurface& surface, double tip_radius) {
  return std::min(tip_radius / 16.0, surface.params().smallest_wavelength / 4.0);
}
}  // namespace

double minimumSurfaceAngle(double loading_angle_rad, double friction) {
  return loading_angle_rad + std::atan2(1.0, friction);  // acot(mu) = atan(1/mu), mu > 0
}

double effectiveRadius(double tip_radius, double asperity_radius) {
  if (!std::isfinite(asperity_radius)) return tip_radius;
  return 1.0 / (1.0 / tip_radius + 1.0 / asperity_radius);
}

double hertzMaxLoad(const SpineMaterial& material, double effective_radius) {
  const double k = kPi * material.tensile_strength / (1.0 - 2.0 * material.poisson_ratio);
  return 4.5 * k * k * k * effective_radius * effective_radius /
         (material.contact_modulus * material.contact_modulus);
}

double spineHoldingForce(const MicrospineParams& params, double tip_radius,
                         double asperity_radius) {
  const double f = hertzMaxLoad(params.material, effectiveRadius(tip_radius, asperity_radius));
  return std::min(f, params.capacity.hi);
}

void DragOptions::validate() const {
  if (!(drag_length > 0.0) || !std::isfinite(drag_length)) {
    throw InputError("must be > 0 m, got " + formatNumber(drag_length), "drag_length_m");
  }
  if (!(spacing >= 0.0) || !std::isfinite(spacing)) {
    throw InputError("must be >= 0 m (0: automatic), got " + formatNumber(spacing), "spacing_m");
  }
  if (!(shaft_window >= 0.0) || !std::isfinite(shaft_window)) {
    throw InputError("must be >= 0 m, got " + formatNumber(shaft_window), "shaft_window_m");
  }
}

void RatingOptions::validate() const {
  if (simulated_spines < 0) {
    throw InputError("must be >= 0 (0: the skin's count), got " + std::to_string(simulated_spines),
                     "simulated_spines");
  }
  if (resamples < 1) {
    throw InputError("must be >= 1, got " + std::to_string(resamples), "resamples");
  }
  if (!(patch_size >= 0.0) || !std::isfinite(patch_size)) {
    throw InputError("must be >= 0 m, got " + formatNumber(patch_size), "patch_size_m");
  }
  if (!std::isfinite(drag_direction)) {
    throw InputError("must be finite, got " + formatNumber(drag_direction), "drag_direction_rad");
  }
  try {
    drag.validate();
  } catch (const InputError& e) {
    throw e.underKey("drag");
  }
}

SpineEngagement dragSpine(const WmSurface& surface, const WmProfileBasis& basis,
                          const Eigen::Vector2d& start, const SpineGeometry& spine,
                          const MicrospineParams& params, const DragOptions& options) {
  options.validate();
  checkSpine(spine);
  const double r = spine.tip_radius;
  const double h = basis.spacing();
  SpineEngagement out;
  // A height field has no face steeper than 90 degrees: such a theta_min never holds.
  if (spine.min_surface_angle >= 0.5 * kPi) return out;
  const double tan_min = std::tan(spine.min_surface_angle);
  const double tan_a = std::tan(spine.approach_angle);
  // Samples behind the start (disk and shaft checks), along the drag, and ahead (disk).
  const auto behind = static_cast<std::size_t>(std::ceil((2.0 * r + options.shaft_window) / h));
  const auto along = static_cast<std::size_t>(std::ceil(options.drag_length / h));
  const auto ahead = static_cast<std::size_t>(std::ceil(r / h)) + 1;
  const Eigen::Vector2d origin = start - static_cast<double>(behind) * h * basis.unit();
  LazyProfile prof(surface, basis, origin, behind + along + ahead + WmProfileBasis::kBlock);
  const double tol = 1e-3 * r;
  const double r2 = r * r;
  for (std::size_t j = behind; j <= behind + along; ++j) {
    prof.ensure(j);
    const double dz = prof.dz(j);
    if (dz < tan_min) continue;  // (a) not steep enough to hold (eq. 2)
    const double d2z = prof.d2z(j);
    const double q2 = 1.0 + dz * dz;
    const double q = std::sqrt(q2);
    const double bend = q2 * q;  // (1 + z'^2)^(3/2)
    // (b) radius of curvature: a convex asperity at least as large as the tip, or a concave
    // seat the tip fits into.
    double r_a = kInf;
    if (d2z < 0.0) {
      r_a = bend / -d2z;
      if (r_a < r) continue;
    } else if (d2z > 0.0 && bend / d2z < r) {
      continue;
    }
    // (c) the tip touching at j: its centre lies r along the normal (-z', 1)/q.
    const double s_j = static_cast<double>(j) * h;
    const double px = s_j - r * dz / q;
    const double pz = prof.z(j) + r / q;
    const auto i_lo = static_cast<std::size_t>(std::max(0.0, std::ceil((px - r) / h)));
    const auto i_hi = static_cast<std::size_t>(std::floor((px + r) / h));
    prof.ensure(i_hi);
    bool blocked = false;
    for (std::size_t i = i_lo; i <= i_hi && !blocked; ++i) {
      if (i == j) continue;
      const double dx = static_cast<double>(i) * h - px;
      const double under = r2 - dx * dx;
      if (under <= 0.0) continue;
      blocked = prof.z(i) > pz - std::sqrt(under) + tol;
    }
    if (blocked) continue;
    // (d) the shaft leaves the tip centre backwards at the approach angle and must clear the
    // profile behind the tip.
    const double s_far = px - r - options.shaft_window;
    for (std::size_t i = i_lo; i-- > 0 && !blocked;) {
      const double s_i = static_cast<double>(i) * h;
      if (s_i < s_far) break;
      blocked = prof.z(i) > pz + (px - s_i) * tan_a;
    }
    if (blocked) continue;
    out.engaged = true;
    out.drag_distance = static_cast<double>(j - behind) * h;
    out.surface_angle = std::atan(dz);
    out.asperity_radius = r_a;
    out.effective_radius = effectiveRadius(r, r_a);
    out.hertz_load = hertzMaxLoad(params.material, out.effective_radius);
    out.holding_force = std::min(out.hertz_load, params.capacity.hi);
    return out;
  }
  return out;
}

SpineEngagement dragSpine(const WmSurface& surface, const Eigen::Vector2d& start,
                          double direction_rad, const SpineGeometry& spine,
                          const MicrospineParams& params, const DragOptions& options) {
  options.validate();
  checkSpine(spine);
  const double h =
      options.spacing > 0.0 ? options.spacing : defaultSpacing(surface, spine.tip_radius);
  const WmProfileBasis basis(surface, direction_rad, h);
  return dragSpine(surface, basis, start, spine, params, options);
}

GripRating rateGrip(const WmSurface& surface, const MicrospineParams& params,
                    const Eigen::Vector2d& site, const RatingOptions& options) {
  checkFields(params);
  params.validate();
  options.validate();
  const int n_sim = options.simulated_spines > 0 ? options.simulated_spines : params.count;
  // One spacing for every spine, fine enough for the smallest tip, so that all share a basis.
  const double h = options.drag.spacing > 0.0 ? options.drag.spacing
                                              : defaultSpacing(surface, params.tip_radius.lo);
  const WmProfileBasis basis(surface, options.drag_direction, h);
  Xoshiro256StarStar rng(options.seed);
  const double load = params.loading_angle_nominal_deg * kDegToRad;

  std::vector<double> force(static_cast<std::size_t>(n_sim), 0.0);
  std::vector<double> drag;
  int engaged = 0;
  for (int k = 0; k < n_sim; ++k) {
    SpineGeometry g;
    g.tip_radius = params.tip_radius.at((k + 0.5) / n_sim);
    const double mu = params.friction.at(uniform(rng));
    g.min_surface_angle = minimumSurfaceAngle(load, mu);
    g.approach_angle = params.approach_angle_deg.at(uniform(rng)) * kDegToRad;
    const double u = uniform(rng);  // drawn one by one: argument order is unspecified
    const double v = uniform(rng);
    const Eigen::Vector2d start = site + options.patch_size * Eigen::Vector2d(u - 0.5, v - 0.5);
    const SpineEngagement e = dragSpine(surface, basis, start, g, params, options.drag);
    if (e.engaged) {
      ++engaged;
      force[static_cast<std::size_t>(k)] = e.holding_force;
      drag.push_back(e.drag_distance);
    }
  }

  GripRating out;
  out.spines = params.count;
  out.simulated = n_sim;
  out.engaged_fraction = static_cast<double>(engaged) / n_sim;
  out.friction = params.friction.lo;
  if (engaged > 0) {
    double f_sum = 0.0;
    for (double f : force) f_sum += f;
    out.spine_force_mean = f_sum / engaged;
    out.drag_distance_mean = std::accumulate(drag.begin(), drag.end(), 0.0) / engaged;
  }
  // Grips of `count` spines resampled from the simulated ones (spines engage independently).
  std::vector<double> grip_force(static_cast<std::size_t>(options.resamples));
  std::vector<double> grip_engaged(static_cast<std::size_t>(options.resamples));
  std::vector<double> picked(static_cast<std::size_t>(params.count));
  for (std::size_t t = 0; t < grip_force.size(); ++t) {
    int n_eng = 0;
    for (auto& f : picked) {
      f = force[below(rng, static_cast<std::size_t>(n_sim))];
      if (f > 0.0) ++n_eng;
    }
    double total = 0.0;
    if (options.sharing == LoadSharing::ideal) {
      for (double f : picked) total += f;
    } else {
      std::sort(picked.begin(), picked.end(), std::greater<>());
      for (std::size_t i = 0; i < picked.size(); ++i) {
        total = std::max(total, static_cast<double>(i + 1) * picked[i]);
      }
    }
    grip_force[t] = total;
    grip_engaged[t] = n_eng;
  }
  const Moments mf = moments(grip_force);
  const Moments me = moments(grip_engaged);
  out.force_mean = mf.mean;
  out.force_std = mf.std;
  out.force_p05 = mf.p05;
  out.engaged_mean = me.mean;
  out.engaged_std = me.std;
  out.engaged_p05 = me.p05;
  out.shear_capacity = out.force_p05;
  out.pull_off_capacity = params.pull_off_fraction * out.shear_capacity;
  return out;
}

double capacityAlong(const GripRating& rating, const Eigen::Vector3d& direction) {
  const double norm = direction.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return 0.0;
  const Eigen::Vector3d u = direction / norm;
  const double down = -u.z();  // along the drag direction
  const double lateral = std::abs(u.x());
  const double out = u.y();  // pull-off, out of the wall
  const double eps = 1e-12;
  if (std::abs(down) <= eps && lateral <= eps) {  // along the wall normal only
    return out < 0.0 ? kInf : rating.pull_off_capacity / out;
  }
  if (down <= 0.0 || lateral > rating.friction * down) return 0.0;
  double demand = rating.shear_capacity > 0.0 ? down / rating.shear_capacity : kInf;
  if (out > 0.0) demand += rating.pull_off_capacity > 0.0 ? out / rating.pull_off_capacity : kInf;
  return demand > 0.0 ? 1.0 / demand : kInf;
}

bool holds(const GripRating& rating, const Eigen::Vector3d& force) {
  const double f = force.norm();
  if (f == 0.0) return true;
  return f <= capacityAlong(rating, force);
}

}  // namespace cliffhop::terrain
