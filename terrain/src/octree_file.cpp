#include "cliffhop/terrain/octree_file.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "read_file.hpp"

namespace cliffhop::terrain {

namespace {

constexpr const char* kBinaryFirstLine = "# Octomap OcTree binary file";
constexpr const char* kFullFirstLine = "# Octomap OcTree file";
constexpr int kMaxDepth = 16;  // OcTree's fixed depth: nodes at depth 16 are leaves

/// Walks the node data as OctoMap's readers would, without creating nodes.
class NodeWalker {
 public:
  NodeWalker(const std::string& bytes, std::size_t pos, const std::string& name)
      : b_(bytes), pos_(pos), name_(name) {}

  // .bt: two bytes of 2-bit child codes per inner node (10 free, 01 occupied, 11 inner).
  void binaryNode(int depth) {
    ++nodes_;
    const char* c = take(2);
    int n_inner = 0;
    for (int i = 0; i < 8; ++i) {
      const auto code = static_cast<unsigned>(static_cast<unsigned char>(c[i / 4]));
      const int j = i % 4;
      const bool lo = ((code >> (2 * j)) & 1U) != 0;
      const bool hi = ((code >> (2 * j + 1)) & 1U) != 0;
      if (!lo && !hi) continue;  // unknown: no child
      if (depth + 1 > kMaxDepth) corrupt("a node below the tree's 16 levels");
      if (lo && hi) {
        if (depth + 1 >= kMaxDepth) corrupt("a leaf with children");
        ++n_inner;
      } else {
        ++nodes_;  // a free or occupied leaf
      }
    }
    for (int k = 0; k < n_inner; ++k) binaryNode(depth + 1);
  }

  // .ot: a float log-odds value then a byte of child-exists bits per node.
  void fullNode(int depth) {
    ++nodes_;
    float v = 0.0F;
    std::memcpy(&v, take(sizeof(float)), sizeof(float));
    if (!std::isfinite(v)) corrupt("a node whose occupancy is not a finite number");
    const auto c = static_cast<unsigned char>(*take(1));
    for (int i = 0; i < 8; ++i) {
      if (((c >> i) & 1U) == 0) continue;
      if (depth + 1 > kMaxDepth) corrupt("a node below the tree's 16 levels");
      fullNode(depth + 1);
    }
  }

  [[nodiscard]] std::size_t nodes() const { return nodes_; }
  [[nodiscard]] std::size_t position() const { return pos_; }

 private:
  const char* take(std::size_t n) {
    if (b_.size() - pos_ < n) {
      throw InputError(
          "is truncated: its octree data ends after " + std::to_string(nodes_) + " nodes", "",
          name_);
    }
    const char* p = b_.data() + pos_;
    pos_ += n;
    return p;
  }
  [[noreturn]] void corrupt(const std::string& what) const {
    throw InputError("is corrupt: its octree data has " + what, "", name_);
  }

  const std::string& b_;
  std::size_t pos_;
  const std::string& name_;
  std::size_t nodes_{0};
};

/// Parses the text header; returns the offset of the node data.
std::size_t parseHeader(const std::string& bytes, const std::string& name, OctreeFileInfo& info) {
  std::size_t pos = 0;
  int line_no = 0;
  const auto next_line = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    const std::size_t end = bytes.find('\n', pos);
    const std::size_t stop = end == std::string::npos ? bytes.size() : end;
    line.assign(bytes, pos, stop - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end == std::string::npos ? bytes.size() : end + 1;
    ++line_no;
    return true;
  };
  std::string line;
  if (!next_line(line)) throw InputError("is empty, not an OctoMap file", "", name);
  if (line.rfind(kBinaryFirstLine, 0) == 0) {
    info.binary = true;
  } else if (line.rfind(kFullFirstLine, 0) == 0) {
    info.binary = false;
  } else {
    throw InputError("is not an OctoMap octree file (its first line is not '" +
                         std::string(kBinaryFirstLine) + "' nor '" + kFullFirstLine + "')",
                     "", name, 1);
  }
  bool have_id = false, have_size = false, have_res = false;
  while (true) {
    if (line_no > 1000 || !next_line(line)) {
      throw InputError("is truncated: its header has no 'data' line", "", name, line_no);
    }
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string token;
    in >> token;
    if (token == "data") break;
    if (token == "id") {
      in >> info.id;
      have_id = !info.id.empty();
    } else if (token == "size") {
      long long n = -1;
      in >> n;
      if (!in || n < 0)
        throw InputError("has a bad 'size' line: '" + line + "'", "", name, line_no);
      info.nodes = static_cast<std::size_t>(n);
      have_size = true;
    } else if (token == "res") {
      std::string text;
      in >> text;
      char* end = nullptr;
      info.resolution = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(info.resolution) ||
          !(info.resolution > 0.0)) {
        throw InputError("has a bad resolution: 'res " + text + "' (must be a number > 0 m)", "",
                         name, line_no);
      }
      have_res = true;
    }  // other keywords: OctoMap skips them too
  }
  if (!have_id) throw InputError("has no 'id' line in its header", "", name);
  if (!have_size) throw InputError("has no 'size' line in its header", "", name);
  if (!have_res) throw InputError("has no 'res' line in its header", "", name);
  if (info.id != "OcTree") {
    throw InputError("holds an octree of type '" + info.id + "'; only 'OcTree' is supported", "",
                     name);
  }
  return pos;
}

}  // namespace

OctreeFileInfo checkOctree(const std::string& bytes, const std::string& name,
                           std::size_t* data_offset) {
  OctreeFileInfo info;
  const std::size_t data = parseHeader(bytes, name, info);
  std::size_t end = data;
  if (info.nodes > 0) {
    NodeWalker w(bytes, data, name);
    if (info.binary) {
      w.binaryNode(0);
    } else {
      w.fullNode(0);
    }
    if (w.nodes() != info.nodes) {
      throw InputError("is corrupt: its header says " + std::to_string(info.nodes) +
                           " nodes, its data holds " + std::to_string(w.nodes()),
                       "", name);
    }
    end = w.position();
  }
  // OctoMap's readers stop at the tree's last node and ignore the rest: junk, or a second tree
  // appended, would be dropped without a word.
  if (end != bytes.size()) {
    throw InputError("is corrupt: " + std::to_string(bytes.size() - end) +
                         " bytes follow the end of its octree data",
                     "", name);
  }
  if (data_offset != nullptr) *data_offset = data;
  return info;
}

std::unique_ptr<octomap::OcTree> parseOctree(const std::string& bytes, const std::string& name,
                                             OctreeFileInfo* info_out) {
  std::size_t data = 0;
  const OctreeFileInfo info = checkOctree(bytes, name, &data);
  // Checked: OctoMap's own node readers parse it (from the data, so they print nothing).
  std::istringstream in(bytes);
  in.seekg(static_cast<std::streamoff>(data));
  auto tree = std::make_unique<octomap::OcTree>(info.resolution);
  if (info.nodes > 0) {
    if (info.binary) {
      tree->readBinaryData(in);
    } else {
      tree->readData(in);
    }
    if (!in || tree->size() != info.nodes) {
      throw InputError("could not be read by OctoMap", "", name);
    }
  }
  if (info_out != nullptr) *info_out = info;
  return tree;
}

std::unique_ptr<octomap::OcTree> readOctree(const std::filesystem::path& path,
                                            OctreeFileInfo* info) {
  return parseOctree(detail::readWholeFile(path, "octree file"), path.string(), info);
}

std::string encodeOctree(const octomap::OcTree& tree, bool binary) {
  std::ostringstream out(std::ios::out | std::ios::binary);
  const bool ok = binary ? tree.writeBinaryConst(out) : tree.write(out);
  if (!ok || !out) throw InputError("could not be written by OctoMap");
  return std::move(out).str();
}

void writeOctree(const octomap::OcTree& tree, const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext != ".bt" && ext != ".ot") {
    throw InputError(
        "must end in .bt (binary) or .ot (full) to be an OctoMap file, got '" + ext + "'", "",
        path.string());
  }
  const std::string bytes = encodeOctree(tree, ext == ".bt");
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      },
      std::ios::out | std::ios::binary);
}

}  // namespace cliffhop::terrain
