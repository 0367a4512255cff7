#pragma once
// Visitors over the declared fields of parameter structs (cliffhop/core/fields.hpp): a strict
// YAML reader, a JSON writer, a YAML writer and a table writer. Private to the planner
// library; the public entry points are in cliffhop/planner/scenario_io.hpp.

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <limits>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/core/interval.hpp"
#include "cliffhop/dynamics/body.hpp"

namespace cliffhop::planner::detail {

/// 1-based line of a YAML node, 0 when unknown.
inline int lineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

/// Levenshtein distance, for "did you mean" suggestions.
inline std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

inline std::string describeNode(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

/// Reads the fields of one struct from one YAML mapping, strictly.
class YamlReader {
 public:
  YamlReader(const YAML::Node& map, std::string prefix, std::string file)
      : map_(map), prefix_(std::move(prefix)), file_(std::move(file)) {}

  void number(std::string_view key, double& x, const Bounds& b, std::string_view unit,
              std::string_view /*doc*/) {
    if (auto n = take(key)) x = toNumber(*n, key, b, unit);
  }

  void integer(std::string_view key, int& x, const IntBounds& b, std::string_view /*doc*/) {
    if (auto n = take(key)) x = toInteger(*n, key, b);
  }

  void flag(std::string_view key, bool& x, std::string_view /*doc*/) {
    if (auto n = take(key)) {
      const std::string s = scalar(*n, key, "true or false");
      if (s == "true") {
        x = true;
      } else if (s == "false") {
        x = false;
      } else {
        fail(*n, key, "expected true or false, got '" + s + "'");
      }
    }
  }

  void text(std::string_view key, std::string& x, std::string_view /*doc*/) {
    if (auto n = take(key)) x = scalar(*n, key, "a text");
  }

  void interval(std::string_view key, Interval& x, const Bounds& b, std::string_view unit,
                std::string_view /*doc*/) {
    if (auto n = take(key)) {
      if (!n->IsSequence() || n->size() != 2) {
        fail(*n, key, "expected a range [low, high], got " + describeNode(*n));
      }
      Interval v{toNumber((*n)[0], key, b, unit), toNumber((*n)[1], key, b, unit)};
      if (v.lo > v.hi) {
        fail(*n, key,
             "range [" + formatNumber(v.lo) + ", " + formatNumber(v.hi) +
                 "] has its low end above its high end");
      }
      x = v;
    }
  }

  template <class E>
  void choice(std::string_view key, E& x, std::span<const Choice<E>> names,
              std::string_view /*doc*/) {
    if (auto n = take(key)) {
      const std::string s = scalar(*n, key, "a name");
      for (const auto& c : names) {
        if (c.name == s) {
          x = c.value;
          return;
        }
      }
      std::string list;
      for (const auto& c : names) list += (list.empty() ? "" : ", ") + std::string(c.name);
      fail(*n, key, "must be one of " + list + ", got '" + s + "'");
    }
  }

  void points(std::string_view key, std::vector<Eigen::Vector3d>& x, std::string_view unit,
              std::string_view /*doc*/) {
    if (auto n = take(key)) {
      if (!n->IsSequence()) fail(*n, key, "expected a list of [x, y, z], got " + describeNode(*n));
      std::vector<Eigen::Vector3d> out;
      for (std::size_t i = 0; i < n->size(); ++i) {
        const YAML::Node p = (*n)[i];
        if (!p.IsSequence() || p.size() != 3) {
          fail(p, key,
               "entry " + std::to_string(i + 1) + " must be [x, y, z], got " + describeNode(p));
        }
        out.emplace_back(toNumber(p[0], key, Bounds::any(), unit),
                         toNumber(p[1], key, Bounds::any(), unit),
                         toNumber(p[2], key, Bounds::any(), unit));
      }
      x = std::move(out);
    }
  }

  void pairs(std::string_view key, std::vector<std::array<int, 2>>& x, std::string_view /*doc*/) {
    if (auto n = take(key)) {
      if (!n->IsSequence()) fail(*n, key, "expected a list of [a, b], got " + describeNode(*n));
      std::vector<std::array<int, 2>> out;
      for (std::size_t i = 0; i < n->size(); ++i) {
        const YAML::Node p = (*n)[i];
        if (!p.IsSequence() || p.size() != 2) {
          fail(p, key,
               "entry " + std::to_string(i + 1) + " must be [a, b], got " + describeNode(p));
        }
        out.push_back(
            {toInteger(p[0], key, IntBounds{0, 1000}), toInteger(p[1], key, IntBounds{0, 1000})});
      }
      x = std::move(out);
    }
  }

  template <class Sub>
  void section(std::string_view key, Sub& sub, std::string_view /*doc*/) {
    auto n = take(key);
    if (!n) return;
    if constexpr (std::is_same_v<Sub, dynamics::Body>) {
      if (n->IsScalar()) {
        sub = bodyNamed(*n, key, n->Scalar());
        return;
      }
    }
    if (n->IsNull()) return;
    if (!n->IsMap()) fail(*n, key, "expected a mapping of keys, got " + describeNode(*n));
    if constexpr (std::is_same_v<Sub, dynamics::Body>) {
      startBody(*n, key, sub);
    }
    YamlReader child(*n, path(key), file_);
    Sub::describe(sub, child);
    child.rejectUnknownKeys();
  }

  /// Throws for the first key of the mapping that no field took, or that appears twice.
  void rejectUnknownKeys() const {
    std::set<std::string> keys;
    for (auto it = map_.begin(); it != map_.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (!keys.insert(k).second) {
        throw InputError("is given twice in this mapping", path(k), file_, lineOf(it->first));
      }
      if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
      std::string best;
      std::size_t best_d = 3;  // suggest only close matches
      std::string list;
      for (const auto& c : known_) {
        list += (list.empty() ? "" : ", ") + c;
        const std::size_t d = editDistance(k, c);
        if (d < best_d) {
          best_d = d;
          best = c;
        }
      }
      std::string msg = "is not a known key";
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      msg += "; known keys here: " + list;
      throw InputError(msg, path(k), file_, lineOf(it->first));
    }
  }

 private:
  std::string path(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }

  [[noreturn]] void fail(const YAML::Node& n, std::string_view key, const std::string& what) const {
    throw InputError(what, path(key), file_, lineOf(n));
  }

  std::optional<YAML::Node> take(std::string_view key) {
    known_.emplace_back(key);
    if (!map_.IsMap()) return std::nullopt;
    for (auto it = map_.begin(); it != map_.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
    }
    return std::nullopt;
  }

  std::string scalar(const YAML::Node& n, std::string_view key, std::string_view expected) const {
    if (!n.IsScalar()) {
      fail(n, key, "expected " + std::string(expected) + ", got " + describeNode(n));
    }
    return n.Scalar();
  }

  double toNumber(const YAML::Node& n, std::string_view key, const Bounds& b,
                  std::string_view unit) const {
    const std::string s = scalar(n, key, "a number");
    double x = 0.0;
    if (s == ".nan" || s == ".NaN" || s == ".NAN") {
      x = std::numeric_limits<double>::quiet_NaN();
    } else if (s == ".inf" || s == "+.inf" || s == ".Inf" || s == "+.Inf") {
      x = std::numeric_limits<double>::infinity();
    } else if (s == "-.inf" || s == "-.Inf") {
      x = -std::numeric_limits<double>::infinity();
    } else {
      const char* first = s.data();
      const char* last = s.data() + s.size();
      if (first != last && *first == '+') ++first;
      auto [end, ec] = std::from_chars(first, last, x);
      if (ec != std::errc{} || end != last || s.empty()) {
        fail(n, key, "expected a number, got '" + s + "'");
      }
    }
    if (!b.contains(x)) {
      std::string u = (unit == "-" || unit.empty()) ? "" : " " + std::string(unit);
      fail(n, key, "must be " + b.describe() + u + ", got " + s);
    }
    return x;
  }

  int toInteger(const YAML::Node& n, std::string_view key, const IntBounds& b) const {
    const std::string s = scalar(n, key, "a whole number");
    int x = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc{} || end != s.data() + s.size() || s.empty()) {
      fail(n, key, "expected a whole number, got '" + s + "'");
    }
    if (!b.contains(x)) fail(n, key, "must be " + b.describe() + ", got " + s);
    return x;
  }

  dynamics::Body bodyNamed(const YAML::Node& n, std::string_view key,
                           const std::string& name) const {
    if (auto b = dynamics::findBody(name)) return *b;
    fail(n, key,
         "names no known body: '" + name + "' (known: " + dynamics::knownBodyNames() +
             "; give a mapping with name, surface_gravity_m_s2, gm_m3_s2 and "
             "mean_radius_m for another)");
  }

  // A body mapping starts from the preset its name gives; a body of another name must give
  // its gravity, GM and radius, since no default of one planet is right for another.
  void startBody(const YAML::Node& n, std::string_view key, dynamics::Body& body) const {
    const YAML::Node name = n["name"];
    if (!name || !name.IsScalar()) return;
    if (auto preset = dynamics::findBody(name.Scalar())) {
      body = *preset;
      return;
    }
    for (const char* required : {"surface_gravity_m_s2", "gm_m3_s2", "mean_radius_m"}) {
      if (!n[required]) {
        fail(n, key,
             "describes body '" + name.Scalar() + "', which is not a known one (" +
                 dynamics::knownBodyNames() + "), so it must give " + required);
      }
    }
  }

  YAML::Node map_;
  std::string prefix_;
  std::string file_;
  std::vector<std::string> known_;
};

/// Writes the fields of one struct into a JSON object.
class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::ordered_json& out) : out_(out) {}

  void number(std::string_view key, double x, const Bounds&, std::string_view, std::string_view) {
    out_[std::string(key)] = x;
  }
  void integer(std::string_view key, int x, const IntBounds&, std::string_view) {
    out_[std::string(key)] = x;
  }
  void flag(std::string_view key, bool x, std::string_view) { out_[std::string(key)] = x; }
  void text(std::string_view key, const std::string& x, std::string_view) {
    out_[std::string(key)] = x;
  }
  void interval(std::string_view key, const Interval& x, const Bounds&, std::string_view,
                std::string_view) {
    out_[std::string(key)] = {x.lo, x.hi};
  }
  template <class E>
  void choice(std::string_view key, const E& x, std::span<const Choice<E>> names,
              std::string_view) {
    for (const auto& c : names) {
      if (c.value == x) out_[std::string(key)] = std::string(c.name);
    }
  }
  void points(std::string_view key, const std::vector<Eigen::Vector3d>& x, std::string_view,
              std::string_view) {
    auto arr = nlohmann::ordered_json::array();
    for (const auto& p : x) arr.push_back({p.x(), p.y(), p.z()});
    out_[std::string(key)] = arr;
  }
  void pairs(std::string_view key, const std::vector<std::array<int, 2>>& x, std::string_view) {
    auto arr = nlohmann::ordered_json::array();
    for (const auto& p : x) arr.push_back({p[0], p[1]});
    out_[std::string(key)] = arr;
  }
  template <class Sub>
  void section(std::string_view key, const Sub& sub, std::string_view) {
    nlohmann::ordered_json child = nlohmann::ordered_json::object();
    JsonWriter w(child);
    Sub::describe(sub, w);
    out_[std::string(key)] = child;
  }

 private:
  nlohmann::ordered_json& out_;
};

/// Flattens the fields of one struct into table rows (key path, value, unit, doc, and the
/// values the field's declaration allows).
template <class Row>
class TableWriter {
 public:
  TableWriter(std::vector<Row>& rows, std::string prefix)
      : rows_(rows), prefix_(std::move(prefix)) {}

  void number(std::string_view key, double x, const Bounds& b, std::string_view unit,
              std::string_view doc) {
    add(key, formatNumber(x), unit, doc, b.describe());
  }
  void integer(std::string_view key, int x, const IntBounds& b, std::string_view doc) {
    // An integer bounded only below reads ">= 1", not "in [1, 2147483647]".
    const std::string allowed =
        b.max == std::numeric_limits<int>::max() ? ">= " + std::to_string(b.min) : b.describe();
    add(key, std::to_string(x), "-", doc, allowed);
  }
  void flag(std::string_view key, bool x, std::string_view doc) {
    add(key, x ? "true" : "false", "-", doc, "true or false");
  }
  void text(std::string_view key, const std::string& x, std::string_view doc) {
    add(key, x, "-", doc, "-");
  }
  void interval(std::string_view key, const Interval& x, const Bounds& b, std::string_view unit,
                std::string_view doc) {
    add(key, "[" + formatNumber(x.lo) + ", " + formatNumber(x.hi) + "]", unit, doc,
        "[lo, hi], lo <= hi, each " + b.describe());
  }
  template <class E>
  void choice(std::string_view key, const E& x, std::span<const Choice<E>> names,
              std::string_view doc) {
    std::string allowed = "one of: ";
    std::string value;
    for (std::size_t i = 0; i < names.size(); ++i) {
      allowed += (i == 0 ? "" : ", ") + std::string(names[i].name);
      if (names[i].value == x) value = std::string(names[i].name);
    }
    add(key, value, "-", doc, allowed);
  }
  void points(std::string_view key, const std::vector<Eigen::Vector3d>& x, std::string_view unit,
              std::string_view doc) {
    std::string s = "[";
    for (const auto& p : x) {
      if (s.size() > 1) s += ", ";
      s +=
          "[" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + "]";
    }
    add(key, s + "]", unit, doc, "-");
  }
  void pairs(std::string_view key, const std::vector<std::array<int, 2>>& x, std::string_view doc) {
    std::string s = "[";
    for (const auto& p : x) {
      if (s.size() > 1) s += ", ";
      s += "[" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + "]";
    }
    add(key, s + "]", "-", doc, "-");
  }
  template <class Sub>
  void section(std::string_view key, const Sub& sub, std::string_view) {
    TableWriter child(rows_, path(key));
    Sub::describe(sub, child);
  }

 private:
  std::string path(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  void add(std::string_view key, std::string value, std::string_view unit, std::string_view doc,
           std::string allowed) {
    rows_.push_back(
        Row{path(key), std::move(value), std::string(unit), std::string(doc), std::move(allowed)});
  }

  std::vector<Row>& rows_;
  std::string prefix_;
};

/// Writes the fields of one struct as a commented YAML mapping.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  void number(std::string_view key, double x, const Bounds&, std::string_view unit,
              std::string_view doc) {
    scalar(key, formatNumber(x), unit, doc);
  }
  void integer(std::string_view key, int x, const IntBounds&, std::string_view doc) {
    scalar(key, std::to_string(x), "-", doc);
  }
  void flag(std::string_view key, bool x, std::string_view doc) {
    scalar(key, x ? "true" : "false", "-", doc);
  }
  void text(std::string_view key, const std::string& x, std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::DoubleQuoted << x
         << YAML::Comment(std::string(doc));
  }
  void interval(std::string_view key, const Interval& x, const Bounds&, std::string_view unit,
                std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq
         << formatNumber(x.lo) << formatNumber(x.hi) << YAML::EndSeq
         << YAML::Comment(comment(unit, doc));
  }
  template <class E>
  void choice(std::string_view key, const E& x, std::span<const Choice<E>> names,
              std::string_view doc) {
    for (const auto& c : names) {
      if (c.value == x) scalar(key, std::string(c.name), "-", doc);
    }
  }
  void points(std::string_view key, const std::vector<Eigen::Vector3d>& x, std::string_view unit,
              std::string_view doc) {
    out_ << YAML::Comment(comment(unit, doc)) << YAML::Key << std::string(key) << YAML::Value
         << YAML::BeginSeq;
    for (const auto& p : x) {
      out_ << YAML::Flow << YAML::BeginSeq << formatNumber(p.x()) << formatNumber(p.y())
           << formatNumber(p.z()) << YAML::EndSeq;
    }
    out_ << YAML::EndSeq;
  }
  void pairs(std::string_view key, const std::vector<std::array<int, 2>>& x, std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& p : x) out_ << YAML::Flow << YAML::BeginSeq << p[0] << p[1] << YAML::EndSeq;
    out_ << YAML::EndSeq << YAML::Comment(std::string(doc));
  }
  template <class Sub>
  void section(std::string_view key, const Sub& sub, std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Comment(std::string(doc)) << YAML::Value
         << YAML::BeginMap;
    Sub::describe(sub, *this);
    out_ << YAML::EndMap;
  }

 private:
  static std::string comment(std::string_view unit, std::string_view doc) {
    return (unit == "-" || unit.empty()) ? std::string(doc)
                                         : "[" + std::string(unit) + "] " + std::string(doc);
  }
  void scalar(std::string_view key, const std::string& value, std::string_view unit,
              std::string_view doc) {
    out_ << YAML::Key << std::string(key) << YAML::Value << value
         << YAML::Comment(comment(unit, doc));
  }

  YAML::Emitter& out_;
};

}  // namespace cliffhop::planner::detail
