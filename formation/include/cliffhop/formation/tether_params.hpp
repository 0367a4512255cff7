#pragma once
/// \file tether_params.hpp
/// The spring tethers that link the robots (paper Sec. IV, Fig. 7): their topology and the
/// tension-only spring-damper of each tether.

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::formation {

/// How the tethers connect the robots.
enum class TetherTopology {
  kStar,   ///< the paper's "X": every robot tethered to one massless hub
  kChain,  ///< robot i to robot i+1
  kRing,   ///< a chain closed from the last robot to the first
  kEdges,  ///< an explicit edge list
};

inline constexpr Choice<TetherTopology> kTetherTopologyNames[] = {
    {"star", TetherTopology::kStar},
    {"chain", TetherTopology::kChain},
    {"ring", TetherTopology::kRing},
    {"edges", TetherTopology::kEdges},
};

/// Tethers: one spring-damper model for all of them.
struct TetherParams {
  TetherTopology topology{TetherTopology::kStar};  ///< how the robots are connected
  /// Explicit edges for topology "edges": node numbers, 0 the hub, 1..N the robots.
  std::vector<std::array<int, 2>> edges{};
  // The paper gives no tether constants. These let its gait work: in the 1.5 m square the
  // robots are 1.06 m from the hub, so 1.75 m leaves the tethers slack at rest (no pretension
  // loading the anchors), a 1.27 m hop of a top robot stays within the 3 m stop, and the fall
  // of a top robot that fails to grip (about 2.8 m before the tether is taut) is caught by
  // 100 N/m within the stop. examples/mars-4-taut-x.yaml is the stiff, pretensioned
  // alternative (docs/formation-failure.md compares them).
  double stiffness{100.0};   ///< spring constant k of one tether [N/m]
  double damping{5.0};       ///< damping coefficient c of one tether [N s/m]
  double rest_length{1.75};  ///< unstretched length [m]; slack (no force) when shorter
  double max_length{3.0};    ///< length the tether cannot exceed (its stop) [m]

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.choice("topology", s.topology, std::span<const Choice<TetherTopology>>(kTetherTopologyNames),
             "star (the paper's X, every robot tethered to a hub), chain, ring or edges");
    v.pairs("edges", s.edges, "for topology edges: pairs of nodes, 0 the hub and 1..N the robots");
    v.number("stiffness_n_m", s.stiffness, Bounds::positive(), "N/m",
             "spring constant of one tether (tension only)");
    v.number("damping_n_s_m", s.damping, Bounds::nonNegative(), "N s/m",
             "damping coefficient of one tether (acts only while taut)");
    v.number("rest_length_m", s.rest_length, Bounds::positive(), "m",
             "unstretched length; a shorter tether is slack");
    v.number("max_length_m", s.max_length, Bounds::positive(), "m",
             "length a tether cannot exceed; no stance may stretch it further");
  }

  /// Cross-field checks that need no formation; throws InputError naming the field.
  void validate() const {
    if (max_length < rest_length) {
      throw InputError("must be at least rest_length_m (" + formatNumber(rest_length) + "), got " +
                           formatNumber(max_length),
                       "max_length_m");
    }
    if (topology == TetherTopology::kEdges && edges.empty()) {
      throw InputError("must list at least one edge when topology is edges", "edges");
    }
    if (topology != TetherTopology::kEdges && !edges.empty()) {
      throw InputError("is only read with topology edges; remove it or set topology: edges",
                       "edges");
    }
  }
};

}  // namespace cliffhop::formation

namespace cliffhop::formation {

/// The tether edges of a formation of \p robots robots under \p tethers' topology, as pairs
/// of nodes (0 the hub, 1..N the robots). Throws InputError (key "edges") for a node out of
/// range, a self-loop, a repeated edge, or a network that leaves a robot unconnected.
[[nodiscard]] std::vector<std::array<int, 2>> resolveTetherEdges(const TetherParams& tethers,
                                                                 int robots);

/// How long the tethers \p edges (as resolveTetherEdges gives them) must be for all to be slack
/// with the robots at \p positions [m]: the largest distance between two tied robots, and the
/// radius of the smallest ball round the robots tied to the hub (the hub at its centre reaches
/// them all) [m].
[[nodiscard]] double slackSpan(const std::vector<Eigen::Vector3d>& positions,
                               const std::vector<std::array<int, 2>>& edges);

/// True when the edges of \p tethers for \p robots robots use the hub (node 0).
[[nodiscard]] bool usesHub(const TetherParams& tethers, int robots);

}  // namespace cliffhop::formation
