#pragma once
/// \file signed_distance.hpp
/// A signed distance to a surface with its gradient: what the terrain answers and what the hop
/// optimiser keeps a hop's arc clear with, so that neither needs the other's types.

#include <functional>

#include <Eigen/Core>

namespace cliffhop {

/// Signed distance from \p p_W to the surface [m] (negative inside the rock) and, when
/// \p gradient is not null, its gradient there (unit length, pointing away from the rock).
using SignedDistance = std::function<double(const Eigen::Vector3d& p_W, Eigen::Vector3d* gradient)>;

}  // namespace cliffhop
