#include "cliffhop/terrain/site_index.hpp"

#include <algorithm>
#include <cmath>

namespace cliffhop::terrain {

SiteIndex::SiteIndex(std::span<const Eigen::Vector3d> positions, double cell) {
  if (positions.empty()) return;
  double x_lo = positions[0].x(), x_hi = x_lo, z_lo = positions[0].z(), z_hi = z_lo;
  for (const auto& p : positions) {
    x_lo = std::min(x_lo, p.x());
    x_hi = std::max(x_hi, p.x());
    z_lo = std::min(z_lo, p.z());
    z_hi = std::max(z_hi, p.z());
  }
  if (!(cell > 0.0)) {
    const double area = std::max((x_hi - x_lo) * (z_hi - z_lo), 1e-6);
    cell = 2.0 * std::sqrt(area / static_cast<double>(positions.size()));
  }
  // At most about 4 buckets a site, and at most 2^26 buckets.
  const double min_cell = std::sqrt(std::max((x_hi - x_lo + 1e-9) * (z_hi - z_lo + 1e-9), 1e-12) /
                                    std::min(4.0 * static_cast<double>(positions.size()), 6.7e7));
  cell_ = std::max({cell, min_cell, 1e-6});
  inv_cell_ = 1.0 / cell_;
  x0_ = x_lo;
  z0_ = z_lo;
  nx_ = static_cast<int>(std::floor((x_hi - x_lo) * inv_cell_)) + 1;
  nz_ = static_cast<int>(std::floor((z_hi - z_lo) * inv_cell_)) + 1;
  const std::size_t buckets = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_);
  std::vector<std::uint32_t> bucket_of(positions.size());
  start_.assign(buckets + 1, 0);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const int bx = std::min(nx_ - 1, static_cast<int>((positions[i].x() - x0_) * inv_cell_));
    const int bz = std::min(nz_ - 1, static_cast<int>((positions[i].z() - z0_) * inv_cell_));
    bucket_of[i] = static_cast<std::uint32_t>(bz * nx_ + bx);
    ++start_[bucket_of[i] + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  ids_.resize(positions.size());
  x_.resize(positions.size());
  y_.resize(positions.size());
  z_.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::uint32_t e = fill[bucket_of[i]]++;
    ids_[e] = static_cast<std::uint32_t>(i);
    x_[e] = static_cast<float>(positions[i].x() - x0_);
    y_[e] = static_cast<float>(positions[i].y());
    z_[e] = static_cast<float>(positions[i].z() - z0_);
  }
}

template <class F>
void SiteIndex::scan(const Eigen::Vector3d& p, double r, F&& f) const {
  if (ids_.empty() || !(r >= 0.0)) return;
  const double px = p.x() - x0_;
  const double pz = p.z() - z0_;
  const int bx0 = std::max(0, static_cast<int>(std::floor((px - r) * inv_cell_)));
  const int bx1 = std::min(nx_ - 1, static_cast<int>(std::floor((px + r) * inv_cell_)));
  const int bz0 = std::max(0, static_cast<int>(std::floor((pz - r) * inv_cell_)));
  const int bz1 = std::min(nz_ - 1, static_cast<int>(std::floor((pz + r) * inv_cell_)));
  const auto fx = static_cast<float>(px);
  const auto fy = static_cast<float>(p.y());
  const auto fz = static_cast<float>(pz);
  const auto r2 = static_cast<float>(r * r);
  for (int bz = bz0; bz <= bz1; ++bz) {
    const std::size_t row = static_cast<std::size_t>(bz) * static_cast<std::size_t>(nx_);
    // Buckets of one row are contiguous: scan them as one run of entries.
    const std::uint32_t a = start_[row + static_cast<std::size_t>(bx0)];
    const std::uint32_t b = start_[row + static_cast<std::size_t>(bx1) + 1];
    for (std::uint32_t e = a; e < b; ++e) {
      const float dx = x_[e] - fx;
      const float dy = y_[e] - fy;
      const float dz = z_[e] - fz;
      const float d2 = dx * dx + dy * dy + dz * dz;
      if (d2 <= r2) f(e, d2);
    }
  }
}

void SiteIndex::radius(const Eigen::Vector3d& p, double r, std::vector<std::uint32_t>& out) const {
  out.clear();
  scan(p, r, [&](std::uint32_t e, float) { out.push_back(ids_[e]); });
}

void SiteIndex::band(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (ids_.empty() || !(z_lo <= z_hi)) return;
  const double a = z_lo - z0_;
  const double b = z_hi - z0_;
  const int bz0 = std::max(0, static_cast<int>(std::floor(std::max(a, -1.0) * inv_cell_)));
  const int bz1 =
      std::min(nz_ - 1, static_cast<int>(std::floor(std::min(b, nz_ * cell_) * inv_cell_)));
  if (bz0 > bz1) return;
  // The rows' buckets are contiguous: one run of entries.
  const std::uint32_t first = start_[static_cast<std::size_t>(bz0) * static_cast<std::size_t>(nx_)];
  const std::uint32_t last =
      start_[static_cast<std::size_t>(bz1 + 1) * static_cast<std::size_t>(nx_)];
  const auto fa = static_cast<float>(a);
  const auto fb = static_cast<float>(b);
  for (std::uint32_t e = first; e < last; ++e) {
    if (z_[e] >= fa && z_[e] <= fb) out.push_back(ids_[e]);
  }
}

std::size_t SiteIndex::countInRadius(const Eigen::Vector3d& p, double r) const {
  std::size_t n = 0;
  scan(p, r, [&](std::uint32_t, float) { ++n; });
  return n;
}

std::int64_t SiteIndex::nearest(const Eigen::Vector3d& p, double max_radius) const {
  if (ids_.empty()) return -1;
  const double px = p.x() - x0_;
  const double pz = p.z() - z0_;
  const int cx = std::clamp(static_cast<int>(std::floor(px * inv_cell_)), 0, nx_ - 1);
  const int cz = std::clamp(static_cast<int>(std::floor(pz * inv_cell_)), 0, nz_ - 1);
  const auto fx = static_cast<float>(px);
  const auto fy = static_cast<float>(p.y());
  const auto fz = static_cast<float>(pz);
  float best = std::numeric_limits<float>::infinity();
  std::int64_t best_id = -1;
  const auto visit = [&](int bx, int bz) {
    const std::size_t b =
        static_cast<std::size_t>(bz) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(bx);
    for (std::uint32_t e = start_[b]; e < start_[b + 1]; ++e) {
      const float dx = x_[e] - fx;
      const float dy = y_[e] - fy;
      const float dz = z_[e] - fz;
      const float d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < best || (d2 == best && ids_[e] < best_id)) {
        best = d2;
        best_id = ids_[e];
      }
    }
  };
  const int max_ring = std::max(nx_, nz_);
  for (int k = 0; k <= max_ring; ++k) {
    // Ring k: buckets at Chebyshev distance k from (cx, cz).
    for (int bz = cz - k; bz <= cz + k; ++bz) {
      if (bz < 0 || bz >= nz_) continue;
      const bool edge = bz == cz - k || bz == cz + k;
      for (int bx = cx - k; bx <= cx + k; bx += (edge ? 1 : 2 * k)) {
        if (bx >= 0 && bx < nx_) visit(bx, bz);
        if (k == 0) break;
      }
    }
    // Buckets beyond ring k are at least k cells from p in x or z.
    const double bound = k * cell_;
    if (best_id >= 0 && static_cast<double>(best) <= bound * bound) break;
    if (bound > max_radius) break;
  }
  if (best_id < 0 || static_cast<double>(best) > max_radius * max_radius) return -1;
  return best_id;
}

std::size_t SiteIndex::memoryBytes() const noexcept {
  return sizeof(*this) + start_.capacity() * sizeof(std::uint32_t) +
         ids_.capacity() * sizeof(std::uint32_t) +
         (x_.capacity() + y_.capacity() + z_.capacity()) * sizeof(float);
}

}  // namespace cliffhop::terrain
