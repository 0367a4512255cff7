#include "cliffhop/terrain/point_cloud.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "cliffhop/core/error.hpp"
#include "read_file.hpp"

namespace cliffhop::terrain {

namespace {

std::string readAll(const std::filesystem::path& path) {
  return detail::readWholeFile(path, "point-cloud file");
}

bool parseDouble(std::string_view t, double& v) {
  const char* end = t.data() + t.size();
  auto [p, ec] = std::from_chars(t.data(), end, v);
  return ec == std::errc{} && p == end;
}

/// Whitespace-separated tokens of \p line.
void tokens(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t a = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > a) out.push_back(line.substr(a, i - a));
  }
}

struct PlyProperty {
  std::string name;
  int bytes{0};  // 0 for a list
  bool floating{false};
  std::string type;
};

struct PlyElement {
  std::string name;
  std::size_t count{0};
  std::vector<PlyProperty> props;
  [[nodiscard]] bool hasList() const {
    return std::any_of(props.begin(), props.end(), [](const auto& p) { return p.bytes == 0; });
  }
  [[nodiscard]] std::size_t rowBytes() const {
    std::size_t n = 0;
    for (const auto& p : props) n += static_cast<std::size_t>(p.bytes);
    return n;
  }
};

int plyTypeBytes(const std::string& t, bool& floating) {
  floating = t == "float" || t == "float32" || t == "double" || t == "float64";
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
      t == "float32") {
    return 4;
  }
  if (t == "double" || t == "float64") return 8;
  return -1;
}

// A PLY file being read: the bytes, where the reader is and the line it is on.
struct PlyCursor {
  const std::string& bytes;
  const std::string& name;
  std::size_t pos{0};
  int line_no{0};

  // The next line of the header or of an ASCII body.
  std::string_view nextLine() {
    if (pos >= bytes.size()) {
      throw InputError("is truncated: its PLY header has no 'end_header'", "", name, line_no);
    }
    const std::size_t end = std::min(bytes.find('\n', pos), bytes.size());
    std::string_view line(bytes.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    return line;
  }
};

struct PlyHeader {
  bool binary{false};
  std::vector<PlyElement> elements;
};

// One 'property' line of the header.
PlyProperty plyProperty(const std::vector<std::string_view>& tok, std::string_view line,
                        const PlyCursor& c) {
  PlyProperty p;
  if (tok.size() == 5 && tok[1] == "list") {
    p.bytes = 0;
    p.type = "list";
    p.name = std::string(tok[4]);
  } else if (tok.size() == 3) {
    p.type = std::string(tok[1]);
    p.bytes = plyTypeBytes(p.type, p.floating);
    p.name = std::string(tok[2]);
    if (p.bytes < 0) {
      throw InputError("has an unknown property type '" + p.type + "'", "", c.name, c.line_no);
    }
  } else {
    throw InputError("has a bad 'property' line: '" + std::string(line) + "'", "", c.name,
                     c.line_no);
  }
  return p;
}

// The header, from 'ply' to 'end_header'; the cursor is left at the body.
PlyHeader readPlyHeader(PlyCursor& c) {
  const std::string& name = c.name;
  if (c.nextLine() != "ply") {
    throw InputError("is not a PLY file (no 'ply' first line)", "", name, 1);
  }
  PlyHeader h;
  bool have_format = false;
  std::vector<std::string_view> tok;
  while (true) {
    if (c.line_no > 10000) throw InputError("has a PLY header that does not end", "", name);
    const std::string_view line = c.nextLine();
    tokens(line, tok);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "format") {
      if (tok.size() < 2) throw InputError("has a bad 'format' line", "", name, c.line_no);
      if (tok[1] == "ascii") {
        h.binary = false;
      } else if (tok[1] == "binary_little_endian") {
        h.binary = true;
      } else {
        throw InputError("has PLY format '" + std::string(tok[1]) +
                             "'; only ascii and binary_little_endian are read",
                         "", name, c.line_no);
      }
      have_format = true;
    } else if (tok[0] == "element") {
      std::size_t count = 0;
      if (tok.size() != 3 ||
          std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), count).ec != std::errc{}) {
        throw InputError("has a bad 'element' line: '" + std::string(line) + "'", "", name,
                         c.line_no);
      }
      h.elements.push_back({std::string(tok[1]), count, {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) {
        throw InputError("has a 'property' before any 'element'", "", name, c.line_no);
      }
      h.elements.back().props.push_back(plyProperty(tok, line, c));
    } else {
      throw InputError("has an unknown PLY header keyword '" + std::string(tok[0]) + "'", "", name,
                       c.line_no);
    }
  }
  if (!have_format) throw InputError("has no 'format' line in its PLY header", "", name);
  return h;
}

// Which properties of the vertex element are x, y and z (float or double each).
std::array<int, 3> plyAxes(const PlyElement& vertex, const std::string& name) {
  std::array<int, 3> axis{-1, -1, -1};
  for (std::size_t i = 0; i < vertex.props.size(); ++i) {
    const auto& p = vertex.props[i];
    int* slot = p.name == "x"   ? &axis[0]
                : p.name == "y" ? &axis[1]
                : p.name == "z" ? &axis[2]
                                : nullptr;
    if (slot == nullptr) continue;
    if (!p.floating) {
      throw InputError("has vertex property '" + p.name + "' of type " + p.type +
                           "; x, y, z must be float or double",
                       "", name);
    }
    *slot = static_cast<int>(i);
  }
  if (axis[0] < 0 || axis[1] < 0 || axis[2] < 0) {
    throw InputError("has no float x, y, z vertex properties", "", name);
  }
  if (vertex.hasList()) throw InputError("has a list property in its vertex element", "", name);
  if (vertex.count == 0) throw InputError("contains no points", "", name);
  return axis;
}

void checkFinite(const Eigen::Vector3d& p, std::size_t k, int line, const std::string& name) {
  if (!p.allFinite()) {
    throw InputError("vertex " + std::to_string(k) + " has a coordinate that is not finite", "",
                     name, line);
  }
}

// The vertices of a binary_little_endian body, the elements before them skipped.
std::vector<Eigen::Vector3d> readPlyBinary(const PlyCursor& c, const PlyHeader& h,
                                           const PlyElement& vertex, std::array<int, 3> axis) {
  const std::string& bytes = c.bytes;
  const std::string& name = c.name;
  std::size_t at = c.pos;
  for (const auto& e : h.elements) {
    if (&e == &vertex) break;
    if (e.hasList()) {
      throw InputError(
          "has a list property in element '" + e.name + "' before the vertices; cannot skip it", "",
          name);
    }
    const std::size_t skip = e.count * e.rowBytes();
    if (bytes.size() - at < skip) {
      throw InputError("is truncated: it ends inside element '" + e.name + "'", "", name);
    }
    at += skip;
  }
  const std::size_t row = vertex.rowBytes();
  const std::size_t have = (bytes.size() - std::min(at, bytes.size())) / row;
  if (have < vertex.count) {
    throw InputError("is truncated: it ends after " + std::to_string(have) + " of " +
                         std::to_string(vertex.count) + " vertices",
                     "", name);
  }
  std::vector<std::size_t> offset(vertex.props.size());
  for (std::size_t i = 1; i < offset.size(); ++i) {
    offset[i] = offset[i - 1] + static_cast<std::size_t>(vertex.props[i - 1].bytes);
  }
  const auto value = [&](const char* r, int i) {
    const auto& p = vertex.props[static_cast<std::size_t>(i)];
    const char* q = r + offset[static_cast<std::size_t>(i)];
    if (p.bytes == 4) {
      float f = 0.0F;
      std::memcpy(&f, q, 4);
      return static_cast<double>(f);
    }
    double d = 0.0;
    std::memcpy(&d, q, 8);
    return d;
  };
  std::vector<Eigen::Vector3d> pts(vertex.count);
  for (std::size_t k = 0; k < vertex.count; ++k) {
    const char* r = bytes.data() + at + k * row;
    pts[k] = {value(r, axis[0]), value(r, axis[1]), value(r, axis[2])};
    checkFinite(pts[k], k, 0, name);
  }
  return pts;
}

// The vertices of an ASCII body, the elements before them skipped line by line.
std::vector<Eigen::Vector3d> readPlyAscii(PlyCursor& c, const PlyHeader& h,
                                          const PlyElement& vertex, std::array<int, 3> axis) {
  const std::string& name = c.name;
  for (const auto& e : h.elements) {
    if (&e == &vertex) break;
    for (std::size_t k = 0; k < e.count; ++k) {
      if (c.pos >= c.bytes.size()) {
        throw InputError("is truncated: it ends inside element '" + e.name + "'", "", name);
      }
      (void)c.nextLine();
    }
  }
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(std::min(vertex.count, c.bytes.size() / 6 + 1));
  std::vector<std::string_view> tok;
  for (std::size_t k = 0; k < vertex.count; ++k) {
    if (c.pos >= c.bytes.size()) {
      throw InputError("is truncated: it ends after " + std::to_string(k) + " of " +
                           std::to_string(vertex.count) + " vertices",
                       "", name);
    }
    const std::string_view line = c.nextLine();
    tokens(line, tok);
    if (tok.size() < vertex.props.size()) {
      throw InputError("vertex " + std::to_string(k) + " has " + std::to_string(tok.size()) +
                           " values, the header declares " + std::to_string(vertex.props.size()),
                       "", name, c.line_no);
    }
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      const std::string_view t = tok[static_cast<std::size_t>(axis[static_cast<std::size_t>(a)])];
      if (!parseDouble(t, p[a])) {
        throw InputError("'" + std::string(t) + "' is not a number", "", name, c.line_no);
      }
    }
    checkFinite(p, k, c.line_no, name);
    pts.push_back(p);
  }
  return pts;
}

}  // namespace

std::vector<Eigen::Vector3d> parseXyz(const std::string& text, const std::string& name) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::string_view> tok;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    tokens(line, tok);
    if (tok.empty()) continue;
    if (tok.size() < 3) {
      throw InputError(
          "must hold three coordinates x y z, got " + std::to_string(tok.size()) + " value(s)", "",
          name, line_no);
    }
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) {
      double v = 0.0;
      if (!parseDouble(tok[static_cast<std::size_t>(i)], v)) {
        throw InputError("'" + std::string(tok[static_cast<std::size_t>(i)]) + "' is not a number",
                         "", name, line_no);
      }
      if (!std::isfinite(v)) {
        throw InputError("has a coordinate that is not finite ('" +
                             std::string(tok[static_cast<std::size_t>(i)]) + "')",
                         "", name, line_no);
      }
      p[i] = v;
    }
    pts.push_back(p);
  }
  if (pts.empty()) throw InputError("contains no points", "", name);
  return pts;
}

std::vector<Eigen::Vector3d> parsePly(const std::string& bytes, const std::string& name) {
  PlyCursor c{bytes, name};
  const PlyHeader h = readPlyHeader(c);
  const auto vit = std::find_if(h.elements.begin(), h.elements.end(),
                                [](const auto& e) { return e.name == "vertex"; });
  if (vit == h.elements.end()) throw InputError("has no 'vertex' element", "", name);
  const std::array<int, 3> axis = plyAxes(*vit, name);
  return h.binary ? readPlyBinary(c, h, *vit, axis) : readPlyAscii(c, h, *vit, axis);
}

std::vector<Eigen::Vector3d> readPointCloud(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") return parsePly(readAll(path), path.string());
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts")
    return parseXyz(readAll(path), path.string());
  throw InputError("is not a point cloud this reads (.xyz, .txt, .pts or .ply), got '" + ext + "'",
                   "", path.string());
}

}  // namespace cliffhop::terrain
