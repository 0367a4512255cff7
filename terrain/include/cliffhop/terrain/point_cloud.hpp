#pragma once
/// \file point_cloud.hpp
/// Reading point clouds: `.xyz` text (x y z per line, more columns ignored, `#` comments,
/// blank lines skipped) and `.ply` (ascii and binary_little_endian; a `vertex` element with
/// float or double x, y, z among scalar properties of any type; elements before the
/// vertices must be scalar-only; faces after them are ignored). Coordinates are taken as
/// frame W (x along the wall, z up, y out of the wall). Every failure, an empty cloud and a
/// non-finite coordinate are InputErrors naming the file and, for text, the line.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cliffhop::terrain {

/// Reads \p path by its extension (.xyz, .txt, .pts as xyz; .ply).
[[nodiscard]] std::vector<Eigen::Vector3d> readPointCloud(const std::filesystem::path& path);
/// Parses xyz text; \p name is used in messages.
[[nodiscard]] std::vector<Eigen::Vector3d> parseXyz(const std::string& text,
                                                    const std::string& name);
/// Parses the bytes of a PLY file; \p name is used in messages.
[[nodiscard]] std::vector<Eigen::Vector3d> parsePly(const std::string& bytes,
                                                    const std::string& name);

}  // namespace cliffhop::terrain
