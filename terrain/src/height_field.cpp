#include "cliffhop/terrain/height_field.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

namespace cliffhop::terrain {

namespace {

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

inline double gap(double lo, double hi, double x) {
  return x < lo ? lo - x : (x > hi ? x - hi : 0.0);
}

}  // namespace

HeightField::HeightField(double x0, double z0, double spacing, int nx, int nz, std::vector<float> h)
    : x0_(x0),
      z0_(z0),
      spacing_(spacing),
      inv_spacing_(1.0 / spacing),
      nx_(nx),
      nz_(nz),
      h_(std::move(h)) {
  assert(nx >= 2 && nz >= 2 && spacing > 0.0);
  assert(h_.size() == static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz));
  const auto [lo, hi] = std::minmax_element(h_.begin(), h_.end());
  min_h_ = static_cast<double>(*lo);
  max_h_ = static_cast<double>(*hi);
  buildTiles();
}

void HeightField::buildTiles() {
  const int cells_x = nx_ - 1;
  const int cells_z = nz_ - 1;
  tx_ = (cells_x + kTile - 1) / kTile;
  tz_ = (cells_z + kTile - 1) / kTile;
  tile_min_.assign(static_cast<std::size_t>(tx_) * static_cast<std::size_t>(tz_),
                   std::numeric_limits<float>::infinity());
  tile_max_.assign(tile_min_.size(), -std::numeric_limits<float>::infinity());
  for (int k = 0; k < nz_; ++k) {
    // A vertex on a tile border belongs to both tiles.
    const int tk_lo = std::max(0, (k - 1) / kTile);
    const int tk_hi = std::min(tz_ - 1, k / kTile);
    for (int i = 0; i < nx_; ++i) {
      const float v = h_[static_cast<std::size_t>(k) * static_cast<std::size_t>(nx_) +
                         static_cast<std::size_t>(i)];
      const int ti_lo = std::max(0, (i - 1) / kTile);
      const int ti_hi = std::min(tx_ - 1, i / kTile);
      for (int tk = tk_lo; tk <= tk_hi; ++tk) {
        for (int ti = ti_lo; ti <= ti_hi; ++ti) {
          const std::size_t t = static_cast<std::size_t>(tk) * static_cast<std::size_t>(tx_) +
                                static_cast<std::size_t>(ti);
          tile_min_[t] = std::min(tile_min_[t], v);
          tile_max_[t] = std::max(tile_max_[t], v);
        }
      }
    }
  }
}

double HeightField::heightAndGradient(double x, double z, Eigen::Vector2d& grad) const noexcept {
  if (h_.empty()) {
    grad.setZero();
    return -std::numeric_limits<double>::infinity();
  }
  const double u = std::clamp((x - x0_) * inv_spacing_, 0.0, static_cast<double>(nx_ - 1));
  const double v = std::clamp((z - z0_) * inv_spacing_, 0.0, static_cast<double>(nz_ - 1));
  const int i = std::min(static_cast<int>(u), nx_ - 2);
  const int k = std::min(static_cast<int>(v), nz_ - 2);
  const double fu = u - i;
  const double fv = v - k;
  const double h00 = at(i, k);
  const double h10 = at(i + 1, k);
  const double h01 = at(i, k + 1);
  const double h11 = at(i + 1, k + 1);
  if (fu >= fv) {
    grad = {(h10 - h00) * inv_spacing_, (h11 - h10) * inv_spacing_};
    return h00 + fu * (h10 - h00) + fv * (h11 - h10);
  }
  grad = {(h11 - h01) * inv_spacing_, (h01 - h00) * inv_spacing_};
  return h00 + fv * (h01 - h00) + fu * (h11 - h01);
}

double HeightField::height(double x, double z) const noexcept {
  Eigen::Vector2d g;
  return heightAndGradient(x, z, g);
}

Eigen::Vector3d HeightField::normal(double x, double z, double footprint) const noexcept {
  if (h_.empty()) return Eigen::Vector3d::UnitY();
  const double a = std::max(0.5 * footprint, spacing_);
  // Differences over the part of [x - a, x + a] (and in z) that lies on the grid.
  const double x_hi = x0_ + (nx_ - 1) * spacing_;
  const double z_hi = z0_ + (nz_ - 1) * spacing_;
  const double xa = std::clamp(x - a, x0_, x_hi), xb = std::clamp(x + a, x0_, x_hi);
  const double za = std::clamp(z - a, z0_, z_hi), zb = std::clamp(z + a, z0_, z_hi);
  const double zc = std::clamp(z, z0_, z_hi), xc = std::clamp(x, x0_, x_hi);
  const double hx = xb > xa ? (height(xb, zc) - height(xa, zc)) / (xb - xa) : 0.0;
  const double hz = zb > za ? (height(xc, zb) - height(xc, za)) / (zb - za) : 0.0;
  return Eigen::Vector3d(-hx, 1.0, -hz).normalized();
}

void HeightField::searchCells(const Eigen::Vector3d& p, int i0, int i1, int k0, int k1,
                              double& best2, Eigen::Vector3d& best_q) const noexcept {
  for (int k = k0; k < k1; ++k) {
    const double za = z0_ + k * spacing_;
    const double zb = za + spacing_;
    const double gz = gap(za, zb, p.z());
    const double gz2 = gz * gz;
    if (gz2 >= best2) continue;
    const float* row0 = &h_[static_cast<std::size_t>(k) * static_cast<std::size_t>(nx_)];
    const float* row1 = row0 + nx_;
    for (int i = i0; i < i1; ++i) {
      const double xa = x0_ + i * spacing_;
      const double gx = gap(xa, xa + spacing_, p.x());
      const double gxz2 = gx * gx + gz2;
      if (gxz2 >= best2) continue;
      const double h00 = row0[i];
      const double h10 = row0[i + 1];
      const double h01 = row1[i];
      const double h11 = row1[i + 1];
      const double lo = std::min(std::min(h00, h10), std::min(h01, h11));
      const double hi = std::max(std::max(h00, h10), std::max(h01, h11));
      const double gy = gap(lo, hi, p.y());
      if (gxz2 + gy * gy >= best2) continue;
      const Eigen::Vector3d v00(xa, h00, za);
      const Eigen::Vector3d v10(xa + spacing_, h10, za);
      const Eigen::Vector3d v01(xa, h01, zb);
      const Eigen::Vector3d v11(xa + spacing_, h11, zb);
      const Eigen::Vector3d qa = closestOnTriangle(p, v00, v10, v11);
      const double da = (p - qa).squaredNorm();
      if (da < best2) {
        best2 = da;
        best_q = qa;
      }
      const Eigen::Vector3d qb = closestOnTriangle(p, v00, v01, v11);
      const double db = (p - qb).squaredNorm();
      if (db < best2) {
        best2 = db;
        best_q = qb;
      }
    }
  }
}

double HeightField::signedDistance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient,
                                   double max_search) const noexcept {
  if (h_.empty()) {  // no terrain
    if (gradient != nullptr) *gradient = Eigen::Vector3d::UnitY();
    return std::numeric_limits<double>::infinity();
  }
  Eigen::Vector2d g;
  const double hp = heightAndGradient(p.x(), p.z(), g);
  const double e = p.y() - hp;
  const double sign = e < 0.0 ? -1.0 : 1.0;
  double best2 = e * e;
  Eigen::Vector3d best_q(p.x(), hp, p.z());
  const double r = std::min(std::abs(e), max_search);
  // Cells whose x-z rectangle meets the square [p - r, p + r].
  const int cells_x = nx_ - 1;
  const int cells_z = nz_ - 1;
  const auto cell = [&](double c, double o, int n) {
    return static_cast<int>(
        std::clamp(std::floor((c - o) * inv_spacing_), -1.0, static_cast<double>(n)));
  };
  const int i0 = std::max(0, cell(p.x() - r, x0_, cells_x));
  const int i1 = std::min(cells_x, cell(p.x() + r, x0_, cells_x) + 1);
  const int k0 = std::max(0, cell(p.z() - r, z0_, cells_z));
  const int k1 = std::min(cells_z, cell(p.z() + r, z0_, cells_z) + 1);
  if (i0 < i1 && k0 < k1) {
    // The cell under p first: it usually bounds the rest tightly.
    const int ic = std::clamp(static_cast<int>((p.x() - x0_) * inv_spacing_), i0, i1 - 1);
    const int kc = std::clamp(static_cast<int>((p.z() - z0_) * inv_spacing_), k0, k1 - 1);
    searchCells(p, ic, ic + 1, kc, kc + 1, best2, best_q);
    const double tile_size = kTile * spacing_;
    for (int tk = k0 / kTile; tk <= (k1 - 1) / kTile; ++tk) {
      const double tza = z0_ + tk * tile_size;
      const double gz = gap(tza, tza + tile_size, p.z());
      for (int ti = i0 / kTile; ti <= (i1 - 1) / kTile; ++ti) {
        const double txa = x0_ + ti * tile_size;
        const double gx = gap(txa, txa + tile_size, p.x());
        const std::size_t t = static_cast<std::size_t>(tk) * static_cast<std::size_t>(tx_) +
                              static_cast<std::size_t>(ti);
        const double gy = gap(tile_min_[t], tile_max_[t], p.y());
        if (gx * gx + gz * gz + gy * gy >= best2) continue;
        searchCells(p, std::max(i0, ti * kTile), std::min(i1, (ti + 1) * kTile),
                    std::max(k0, tk * kTile), std::min(k1, (tk + 1) * kTile), best2, best_q);
      }
    }
  }
  const double d = std::sqrt(best2);
  if (gradient != nullptr) {
    if (d > 1e-9) {
      *gradient = sign * (p - best_q) / d;
    } else {
      *gradient = Eigen::Vector3d(-g.x(), 1.0, -g.y()).normalized();
    }
  }
  return sign * d;
}

bool HeightField::sphereCollides(const Eigen::Vector3d& c, double radius) const noexcept {
  if (h_.empty()) return false;
  // Quick rejection: above the highest vertex of the tiles under the sphere.
  const double tile_size = kTile * spacing_;
  const auto tile = [&](double x, double o, int n) {
    return static_cast<int>(
        std::clamp(std::floor((x - o) / tile_size), 0.0, static_cast<double>(n - 1)));
  };
  const int ti0 = tile(c.x() - radius, x0_, tx_);
  const int ti1 = tile(c.x() + radius, x0_, tx_);
  const int tk0 = tile(c.z() - radius, z0_, tz_);
  const int tk1 = tile(c.z() + radius, z0_, tz_);
  float top = -std::numeric_limits<float>::infinity();
  for (int tk = tk0; tk <= tk1; ++tk) {
    for (int ti = ti0; ti <= ti1; ++ti) {
      top = std::max(top, tile_max_[static_cast<std::size_t>(tk) * static_cast<std::size_t>(tx_) +
                                    static_cast<std::size_t>(ti)]);
    }
  }
  if (c.y() - radius > static_cast<double>(top)) return false;
  return signedDistance(c, nullptr, radius) <= radius;
}

SignedDistance HeightField::clearance(std::shared_ptr<const HeightField> field, double max_search) {
  return [field = std::move(field), max_search](const Eigen::Vector3d& p, Eigen::Vector3d* g) {
    return field->signedDistance(p, g, max_search);
  };
}

std::size_t HeightField::memoryBytes() const noexcept {
  return sizeof(*this) + h_.capacity() * sizeof(float) +
         (tile_min_.capacity() + tile_max_.capacity()) * sizeof(float);
}

}  // namespace cliffhop::terrain
