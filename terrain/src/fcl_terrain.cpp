#include "cliffhop/terrain/fcl_terrain.hpp"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <utility>

namespace cliffhop::terrain {

struct FclTerrain::Impl {
  std::shared_ptr<const octomap::OcTree> octree;
  std::shared_ptr<fcl::OcTree<double>> geometry;
  std::unique_ptr<fcl::CollisionObject<double>> object;

  explicit Impl(std::shared_ptr<const octomap::OcTree> t)
      : octree(std::move(t)),
        geometry(std::make_shared<fcl::OcTree<double>>(octree)),
        object(std::make_unique<fcl::CollisionObject<double>>(geometry)) {}
};

namespace {
fcl::CollisionObject<double> sphereAt(const Eigen::Vector3d& c, double radius) {
  fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
  tf.translation() = c;
  return fcl::CollisionObject<double>(std::make_shared<fcl::Sphere<double>>(radius), tf);
}
}  // namespace

FclTerrain::FclTerrain(std::shared_ptr<const octomap::OcTree> tree)
    : impl_(std::make_shared<const Impl>(std::move(tree))) {}
FclTerrain::~FclTerrain() = default;
FclTerrain::FclTerrain(FclTerrain&&) noexcept = default;
FclTerrain& FclTerrain::operator=(FclTerrain&&) noexcept = default;

bool FclTerrain::sphereCollides(const Eigen::Vector3d& c, double radius) const {
  const auto sphere = sphereAt(c, radius);
  fcl::CollisionRequest<double> request;
  fcl::CollisionResult<double> result;
  fcl::collide(&sphere, impl_->object.get(), request, result);
  return result.isCollision();
}

double FclTerrain::sphereDistance(const Eigen::Vector3d& c, double radius,
                                  Eigen::Vector3d* nearest) const {
  const auto sphere = sphereAt(c, radius);
  fcl::DistanceRequest<double> request;
  request.enable_nearest_points = nearest != nullptr;
  fcl::DistanceResult<double> result;
  // The tree first: FCL then reports its nearest point first (shared/docs/dependencies.md).
  const double d = fcl::distance(impl_->object.get(), &sphere, request, result);
  if (nearest != nullptr) *nearest = result.nearest_points[0];
  return d;
}

SignedDistance FclTerrain::clearance() const {
  constexpr double kProbe = 1e-4;  // radius of the probe sphere [m]
  return [impl = impl_](const Eigen::Vector3d& p, Eigen::Vector3d* gradient) {
    const auto sphere = sphereAt(p, kProbe);
    fcl::DistanceRequest<double> request;
    request.enable_nearest_points = gradient != nullptr;
    fcl::DistanceResult<double> result;
    const double d = fcl::distance(impl->object.get(), &sphere, request, result);
    if (d < 0.0) {
      if (gradient != nullptr) gradient->setZero();
      return -1.0;
    }
    if (gradient != nullptr) {
      const Eigen::Vector3d v = p - result.nearest_points[0];
      const double n = v.norm();
      *gradient = n > 0.0 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::UnitY();
    }
    return d + kProbe;
  };
}

}  // namespace cliffhop::terrain
