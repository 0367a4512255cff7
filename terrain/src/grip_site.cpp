#include "cliffhop/terrain/grip_site.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "cliffhop/core/check_fields.hpp"

namespace cliffhop::terrain {

void SiteParams::validate() const { checkFields(*this); }

void rateRegionClasses(std::vector<RegionClass>& classes, const MicrospineParams& spines,
                       const SiteParams& params) {
  params.validate();
  RatingOptions o;
  o.simulated_spines = params.rating_spines;
  o.resamples = params.rating_resamples;
  o.seed = static_cast<std::uint64_t>(params.rating_seed);
  for (auto& c : classes) {
    try {
      c.rating = rateGrip(WmSurface(c.micro), spines, {0.0, 0.0}, o);
    } catch (const InputError& e) {
      throw e.underKey(c.name);
    }
  }
}

Eigen::Matrix3d siteFrame(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d n = normal.normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - n.z() * n;
  if (up.norm() < 1e-6) {
    // A floor or a roof: "up the slope" is into the wall (-y), projected.
    up = -Eigen::Vector3d::UnitY() - (-n.y()) * n;
  }
  up.normalize();
  Eigen::Matrix3d f;
  f.col(0) = n.cross(up);
  f.col(1) = n;
  f.col(2) = up;
  return f;
}

double siteCapacityAlong(const GripSite& site, const GripRating& rating,
                         const Eigen::Vector3d& direction_W) {
  const Eigen::Matrix3d f = siteFrame(site.normal);
  return capacityAlong(rating, f.transpose() * direction_W);
}

GripSite makeSite(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                  std::uint16_t region, const std::vector<RegionClass>& classes,
                  const SiteParams& params) {
  GripSite s;
  s.position = position;
  s.normal = normal.normalized();
  s.slope = std::acos(std::clamp(s.normal.z(), -1.0, 1.0));
  s.region = region;
  const GripRating& r = classes.at(region).rating;
  s.engaged_mean = r.engaged_mean;
  s.force_mean = r.force_mean;
  s.force_std = r.force_std;
  s.force_p05 = r.force_p05;
  s.shear_capacity = r.shear_capacity;
  s.pull_off_capacity = r.pull_off_capacity;
  s.weight_capacity = siteCapacityAlong(s, r, -Eigen::Vector3d::UnitZ());
  s.usable = s.shear_capacity >= params.min_holding_force && s.shear_capacity > 0.0 &&
             s.weight_capacity >= params.min_holding_force;
  return s;
}

std::vector<std::size_t> spreadSites(std::span<const Eigen::Vector3d> points, double spacing) {
  struct Entry {
    std::uint64_t cube;
    double d2;
    std::size_t index;
  };
  std::vector<Entry> e;
  e.reserve(points.size());
  const double inv = 1.0 / spacing;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d c = (points[i] * inv).array().floor();
    // 21 bits a coordinate, offset so that negative cubes sort before positive ones.
    const auto key = [](double v) {
      return static_cast<std::uint64_t>(std::clamp(v + 1048576.0, 0.0, 2097151.0));
    };
    const std::uint64_t cube = (key(c.z()) << 42) | (key(c.y()) << 21) | key(c.x());
    const Eigen::Vector3d centre = (c.array() + 0.5) * spacing;
    e.push_back({cube, (points[i] - centre).squaredNorm(), i});
  }
  std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) {
    if (a.cube != b.cube) return a.cube < b.cube;
    if (a.d2 != b.d2) return a.d2 < b.d2;
    return a.index < b.index;
  });
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (i == 0 || e[i].cube != e[i - 1].cube) out.push_back(e[i].index);
  }
  return out;
}

}  // namespace cliffhop::terrain
