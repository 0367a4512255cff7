#pragma once
/// \file octree_file.hpp
/// Reading and writing OctoMap octrees in OctoMap's own formats: `.bt` (binary, occupancy
/// bits only, `OcTree::writeBinaryConst`) and `.ot` (full, log-odds values,
/// `AbstractOcTree::write`). Files written here open in OctoMap's tools (octovis,
/// binvox2bt, ...). Before OctoMap parses a file its header and every node are checked
/// here: OctoMap's readers recurse without a depth limit and read past a truncated stream, so
/// a corrupt file could crash them. A bad file is an InputError naming it.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace octomap {
class OcTree;
}

namespace cliffhop::terrain {

/// What an octree file's header says.
struct OctreeFileInfo {
  bool binary{true};       ///< `.bt` (true) or `.ot` (false) data
  std::string id;          ///< tree type ("OcTree")
  std::size_t nodes{0};    ///< node count of the header
  double resolution{0.0};  ///< leaf size [m]
};

/// Checks the bytes of a `.bt` or `.ot` file as \ref parseOctree does, without building the
/// tree: its header, every node, and that nothing follows the last node. Returns the header;
/// \p data_offset, if given, receives where the node data starts. InputError naming \p name.
OctreeFileInfo checkOctree(const std::string& bytes, const std::string& name,
                           std::size_t* data_offset = nullptr);

/// Reads a `.bt` or `.ot` file (told apart by its first line, not its name). Throws
/// InputError naming \p path when it is missing, not an OcTree file, truncated or corrupt.
[[nodiscard]] std::unique_ptr<octomap::OcTree> readOctree(const std::filesystem::path& path,
                                                          OctreeFileInfo* info = nullptr);
/// The same from the bytes of a file; \p name is used in messages.
[[nodiscard]] std::unique_ptr<octomap::OcTree> parseOctree(const std::string& bytes,
                                                           const std::string& name,
                                                           OctreeFileInfo* info = nullptr);

/// The bytes of \p tree as a `.bt` (\p binary) or `.ot` file.
[[nodiscard]] std::string encodeOctree(const octomap::OcTree& tree, bool binary);

/// Writes \p tree atomically as `.bt` or `.ot`, chosen by the extension of \p path (InputError
/// for another extension or an unwritable place).
void writeOctree(const octomap::OcTree& tree, const std::filesystem::path& path);

}  // namespace cliffhop::terrain
