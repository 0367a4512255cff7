#include "cliffhop/terrain/wm_surface.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "cliffhop/core/check_fields.hpp"
#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/random.hpp"

namespace cliffhop::terrain {

namespace {
constexpr std::size_t kMaxTerms = 200000;
constexpr double kTwoPi = 2.0 * kPi;
}  // namespace

int WmParams::maxLevel() const {
  const double levels = std::log(sample_length / smallest_wavelength) / std::log(gamma);
  return static_cast<int>(std::floor(levels * (1.0 + 1e-9)));
}

std::size_t WmParams::termCount() const {
  return static_cast<std::size_t>(ridges) * static_cast<std::size_t>(maxLevel() + 1);
}

double WmParams::amplitudeConstant() const {
  return sample_length * std::pow(roughness / sample_length, fractal_dimension - 2.0) *
         std::sqrt(std::log(gamma) / static_cast<double>(ridges));
}

void WmParams::validate() const {
  checkFields(*this);
  if (!(smallest_wavelength < sample_length)) {
    throw InputError("must be less than sample_length_m (" + formatNumber(sample_length) +
                         " m), got " + formatNumber(smallest_wavelength),
                     "smallest_wavelength_m");
  }
  const double levels = std::log(sample_length / smallest_wavelength) / std::log(gamma);
  if (!(levels * ridges < static_cast<double>(kMaxTerms))) {
    throw InputError("gives more than " + std::to_string(kMaxTerms) +
                         " W-M terms with this sample_length_m, gamma and ridges; raise it",
                     "smallest_wavelength_m");
  }
}

WmSurface::WmSurface(const WmParams& params) : params_(params) {
  params_.validate();
  const int n_max = params_.maxLevel();
  const double c = params_.amplitudeConstant();
  const double d = params_.fractal_dimension;
  const std::size_t n_terms = params_.termCount();
  amp_.reserve(n_terms);
  kx_.reserve(n_terms);
  ky_.reserve(n_terms);
  phase_.reserve(n_terms);
  Xoshiro256StarStar rng(static_cast<std::uint64_t>(params_.seed));
  for (int m = 1; m <= params_.ridges; ++m) {
    const double a = kPi * m / params_.ridges;
    for (int n = 0; n <= n_max; ++n) {
      const double amp = c * std::pow(params_.gamma, (d - 3.0) * n);
      const double k = kTwoPi * std::pow(params_.gamma, n) / params_.sample_length;
      const double phi = kTwoPi * uniform01Fine(rng());
      amp_.push_back(amp);
      kx_.push_back(k * std::cos(a));
      ky_.push_back(k * std::sin(a));
      phase_.push_back(phi);
      offset_ += amp * std::cos(phi);
    }
  }
}

double WmSurface::height(double x, double y) const noexcept {
  double sum = 0.0;
  const std::size_t n = amp_.size();
  for (std::size_t t = 0; t < n; ++t)
    sum += amp_[t] * std::cos(kx_[t] * x + ky_[t] * y + phase_[t]);
  return offset_ - sum;
}

double WmSurface::heightAndGradient(double x, double y, Eigen::Vector2d& grad) const noexcept {
  double sum = 0.0;
  double gx = 0.0;
  double gy = 0.0;
  const std::size_t n = amp_.size();
  for (std::size_t t = 0; t < n; ++t) {
    const double arg = kx_[t] * x + ky_[t] * y + phase_[t];
    const double s = amp_[t] * std::sin(arg);
    sum += amp_[t] * std::cos(arg);
    gx += s * kx_[t];
    gy += s * ky_[t];
  }
  grad = Eigen::Vector2d(gx, gy);
  return offset_ - sum;
}

Eigen::Vector2d WmSurface::gradient(double x, double y) const noexcept {
  Eigen::Vector2d g;
  (void)heightAndGradient(x, y, g);
  return g;
}

Eigen::Vector3d WmSurface::normal(double x, double y) const noexcept {
  const Eigen::Vector2d g = gradient(x, y);
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

double WmSurface::surfaceAngle(double x, double y) const noexcept {
  return std::atan(gradient(x, y).norm());
}

void WmSurface::heights(std::span<const double> x, std::span<const double> y,
                        std::span<double> z) const {
  if (x.size() != y.size() || x.size() != z.size()) {
    throw InputError("WmSurface::heights: x, y and z must have the same size");
  }
  for (std::size_t i = 0; i < x.size(); ++i) z[i] = height(x[i], y[i]);
}

WmProfileBasis::WmProfileBasis(const WmSurface& surface, double direction_rad, double spacing)
    : surface_(&surface),
      direction_(direction_rad),
      spacing_(spacing),
      unit_(std::cos(direction_rad), std::sin(direction_rad)) {
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw InputError("profile spacing must be > 0 m, got " + formatNumber(spacing));
  }
  const std::size_t n = surface.amp_.size();
  kappa_.assign(n, 0.0);
  tc_.assign(n * kBlock, 0.0);
  ts_.assign(n * kBlock, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    kappa_[t] = surface.kx_[t] * unit_.x() + surface.ky_[t] * unit_.y();
    for (std::size_t i = 0; i < kBlock; ++i) {
      const double a = kappa_[t] * spacing * static_cast<double>(i);
      tc_[t * kBlock + i] = std::cos(a);
      ts_[t * kBlock + i] = std::sin(a);
    }
  }
}

void WmSurface::sampleProfile(const WmProfileBasis& basis, const Eigen::Vector2d& origin,
                              std::int64_t first, std::size_t n, double* z, double* dz,
                              double* d2z) const {
  if (basis.surface_ != this) {
    throw InputError("WmSurface::sampleProfile: the profile basis was made for another surface");
  }
  constexpr std::size_t B = WmProfileBasis::kBlock;
  const std::size_t n_terms = amp_.size();
  const double h = basis.spacing_;
  std::array<double, B> az{};
  std::array<double, B> adz{};
  std::array<double, B> ad2z{};
  for (std::size_t done = 0; done < n; done += B) {
    const std::size_t len = std::min(B, n - done);
    az.fill(0.0);
    adz.fill(0.0);
    ad2z.fill(0.0);
    const double s0 = static_cast<double>(first + static_cast<std::int64_t>(done)) * h;
    const Eigen::Vector2d p0 = origin + s0 * basis.unit_;
    for (std::size_t t = 0; t < n_terms; ++t) {
      const double beta = kx_[t] * p0.x() + ky_[t] * p0.y() + phase_[t];
      const double c0 = std::cos(beta);
      const double sn0 = std::sin(beta);
      const double a0 = amp_[t];
      const double a1 = a0 * basis.kappa_[t];
      const double a2 = a1 * basis.kappa_[t];
      const double* tc = &basis.tc_[t * B];
      const double* ts = &basis.ts_[t * B];
      for (std::size_t i = 0; i < B; ++i) {
        const double c = c0 * tc[i] - sn0 * ts[i];
        const double s = sn0 * tc[i] + c0 * ts[i];
        az[i] += a0 * c;
        adz[i] += a1 * s;
        ad2z[i] += a2 * c;
      }
    }
    for (std::size_t i = 0; i < len; ++i) {
      if (z) z[done + i] = offset_ - az[i];
      if (dz) dz[done + i] = adz[i];
      if (d2z) d2z[done + i] = ad2z[i];
    }
  }
}

std::vector<double> WmSurface::profile(const Eigen::Vector2d& origin, double direction_rad,
                                       double spacing, std::size_t count) const {
  std::vector<double> z(count);
  if (count == 0) return z;
  const WmProfileBasis basis(*this, direction_rad, spacing);
  sampleProfile(basis, origin, 0, count, z.data(), nullptr, nullptr);
  return z;
}

std::vector<ProfileSample> WmSurface::profileWithDerivatives(const Eigen::Vector2d& origin,
                                                             double direction_rad, double spacing,
                                                             std::size_t count) const {
  std::vector<double> z(count), dz(count), d2z(count);
  std::vector<ProfileSample> out(count);
  if (count == 0) return out;
  const WmProfileBasis basis(*this, direction_rad, spacing);
  sampleProfile(basis, origin, 0, count, z.data(), dz.data(), d2z.data());
  for (std::size_t i = 0; i < count; ++i) out[i] = {z[i], dz[i], d2z[i]};
  return out;
}

}  // namespace cliffhop::terrain
