#pragma once
/// \file site_file.hpp
/// The grip-site file written beside an octree (`F.sites` next to `F.bt`): the region
/// classes with their ratings, the wall's height field and every grip site, so loading a
/// terrain needs no re-rating. Binary, little-endian, versioned and checksummed; the layout
/// is in docs/terrain.md. A truncated, corrupt or foreign file is an InputError naming it.
/// A site is stored as its position, normal and region class alone (50 bytes): everything
/// else it holds follows from its class's rating (makeSite), so it is derived on reading. The
/// file also records the size and fingerprint of the octree file it was written with, so a
/// site file beside another octree is refused.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cliffhop/terrain/grip_site.hpp"
#include "cliffhop/terrain/height_field.hpp"

namespace cliffhop::terrain {

/// What a site file holds.
struct SiteFileContents {
  double resolution{0.0};               ///< resolution of the octree the sites belong to [m]
  std::uint64_t octree_bytes{0};        ///< size of the octree file they belong to [bytes]
  std::uint64_t octree_fingerprint{0};  ///< its \ref fileFingerprint
  SiteParams params{};                  ///< how the sites were placed and rated
  std::vector<RegionClass> classes;
  HeightField height_field;  ///< may be empty
  std::vector<GripSite> sites;
};

/// Format version written (and the only one read).
inline constexpr std::uint32_t kSiteFileVersion = 2;

/// FNV-1a (64 bits) of \p bytes: what a site file records of its octree file.
[[nodiscard]] std::uint64_t fileFingerprint(std::string_view bytes);

/// The site file that goes with the octree file \p octree_path: same name, extension .sites.
[[nodiscard]] std::filesystem::path siteFilePath(const std::filesystem::path& octree_path);

/// The file's bytes.
[[nodiscard]] std::string encodeSiteFile(const SiteFileContents& contents);
/// Parses bytes written by \ref encodeSiteFile; \p name is used in messages.
[[nodiscard]] SiteFileContents decodeSiteFile(const std::string& bytes, const std::string& name);

/// Writes atomically (InputError if it cannot be written).
void writeSiteFile(const SiteFileContents& contents, const std::filesystem::path& path);
/// Reads and checks (InputError naming \p path).
[[nodiscard]] SiteFileContents readSiteFile(const std::filesystem::path& path);

}  // namespace cliffhop::terrain
