#pragma once
/// \file tether_network.hpp
/// The tether network of a formation (paper Sec. IV, Fig. 7): nodes are the massless hub (node 0,
/// when the topology uses one) and the robots (nodes 1..N, at their centres, where the tethers
/// attach through ball-and-socket joints: a point connection that transmits force and no
/// moment). Each tether is a tension-only spring-damper: along the tether it pulls with
/// max(0, k (L - L0) + c dL/dt) while taut (L > L0) and with nothing while slack, and no stance
/// may stretch it beyond its maximum length (its stop).
///
/// Frame W of the wall: x along the wall, z up, y out of the wall.

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/formation/robot_mask.hpp"
#include "cliffhop/formation/tether_params.hpp"

namespace cliffhop::formation {

/// One tether's state along its length.
struct TetherForce {
  double length{0.0};   ///< current length L [m]
  double tension{0.0};  ///< pull at both ends, >= 0 [N]
  bool taut{false};     ///< L > L0
};

/// A tether between two robots that a stance stretches beyond its maximum length: robots that
/// far apart are no stance of the formation.
struct StretchedTether {
  int a{0};                ///< one robot (1..N)
  int b{0};                ///< the other (1..N)
  double length{0.0};      ///< their distance [m]
  double max_length{0.0};  ///< the tether's maximum length [m]

  /// "put robots a and b d m apart, stretching their tether beyond max_length_m (l m)".
  [[nodiscard]] std::string describe() const;
};

struct StanceNetwork;

/// Tethers, nodes and the stance of a formation. A small value type.
class TetherNetwork {
 public:
  /// The network of \p tethers linking robots at \p robot_positions (wall frame [m], robot r + 1
  /// at index r; 1 to 8 robots). Throws InputError: the tether parameters' own checks (keys of
  /// TetherParams), a bad topology ("edges"), a non-finite position ("positions_m"), and a
  /// stance that stretches a tether between two robots beyond max_length ("positions_m",
  /// naming the tether and its length).
  TetherNetwork(const TetherParams& tethers, std::vector<Eigen::Vector3d> robot_positions);

  /// The network of a candidate stance, which robots too far apart may make no stance: as the
  /// constructor, but a tether between two robots stretched beyond max_length is an outcome
  /// (StanceNetwork::stretched), not an error. Throws InputError for the rest, bad input.
  [[nodiscard]] static StanceNetwork atStance(const TetherParams& tethers,
                                              std::vector<Eigen::Vector3d> robot_positions);

  /// Robots N.
  [[nodiscard]] int robots() const noexcept { return static_cast<int>(stance_.size()); }
  /// Nodes: N + 1; node 0 is the hub, present in the network only when \ref hasHub.
  [[nodiscard]] int nodes() const noexcept { return robots() + 1; }
  /// True when some tether ends at the hub (node 0).
  [[nodiscard]] bool hasHub() const noexcept { return has_hub_; }
  /// Tethers as node pairs (0 the hub, 1..N the robots).
  [[nodiscard]] std::span<const std::array<int, 2>> edges() const noexcept { return edges_; }
  /// Robot centres at the stance [m], robot r + 1 at index r.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& stance() const noexcept { return stance_; }
  /// The tether parameters.
  [[nodiscard]] const TetherParams& params() const noexcept { return params_; }

  /// Node positions at the stance (index = node; the hub at the centroid of the robots, the
  /// start of the hub's equilibrium solve).
  [[nodiscard]] std::vector<Eigen::Vector3d> stanceNodes() const;

  /// Tension of a tether of length \p length [m] lengthening at \p length_rate [m/s]:
  /// max(0, k (L - L0) + c dL/dt) when L > L0, else 0 (slack: no spring, no damper) [N].
  [[nodiscard]] double tension(double length, double length_rate = 0.0) const noexcept {
    if (!(length > params_.rest_length)) return 0.0;
    const double t =
        params_.stiffness * (length - params_.rest_length) + params_.damping * length_rate;
    return t > 0.0 ? t : 0.0;
  }

  /// The state of tether \p e with its nodes at \p nodes (index = node) [m] and, when not
  /// empty, moving at \p velocities [m/s].
  [[nodiscard]] TetherForce tether(std::size_t e, std::span<const Eigen::Vector3d> nodes,
                                   std::span<const Eigen::Vector3d> velocities = {}) const;

  /// Sum of the tether forces on every node (index = node) [N], the tethers' pulls on their
  /// ends; velocities as for \ref tether.
  [[nodiscard]] std::vector<Eigen::Vector3d> nodeForces(
      std::span<const Eigen::Vector3d> nodes,
      std::span<const Eigen::Vector3d> velocities = {}) const;

  /// Tethers (indices into \ref edges) longer than max_length with nodes at \p nodes.
  [[nodiscard]] std::vector<std::size_t> overStretched(
      std::span<const Eigen::Vector3d> nodes) const;

 private:
  struct Unchecked {};
  // Everything the public constructor checks but the stretch of the robot-to-robot tethers.
  TetherNetwork(Unchecked, const TetherParams& tethers,
                std::vector<Eigen::Vector3d> robot_positions);
  // The first robot-to-robot tether the stance stretches beyond max_length.
  [[nodiscard]] std::optional<StretchedTether> stretchedTether() const;

  TetherParams params_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<Eigen::Vector3d> stance_;
  bool has_hub_{false};
};

/// A candidate stance's network, or why it has none.
struct StanceNetwork {
  std::optional<TetherNetwork> network;      ///< when no robot-to-robot tether is over-stretched
  std::optional<StretchedTether> stretched;  ///< otherwise: the first that is
};

}  // namespace cliffhop::formation
