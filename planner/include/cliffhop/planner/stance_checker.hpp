#pragma once
/// \file stance_checker.hpp
/// When a stance of the formation is valid: the tethers are within their maximum
/// length, the formation is in equilibrium (eq. 9) with every anchor's load within what its
/// site holds in that direction, and the contingency holds: if the robots about to hop fail to
/// grip and hang from the tethers, the anchors still hold (statics, and optionally the peak
/// loads of the dynamic catch).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "cliffhop/formation/tether_network.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"

namespace cliffhop::planner {

/// What a stance check asks.
struct StanceOptions {
  bool dynamic_catch{false};  ///< also require the anchors to hold the snatch of a fall
};

/// What a stance check found: valid, or the first rule the stance breaks, in the order they
/// are checked.
enum class StanceCode {
  kValid,                     ///< every rule holds
  kUnusableSite,              ///< a robot is on a site it cannot grip
  kRobotsOverlap,             ///< two robots' spheres intersect
  kTetherOverStretched,       ///< two robots are farther apart than the tether between them reaches
  kEquilibriumOverStretched,  ///< the equilibrium (the hub's) stretches a tether to its stop
  kStaticsFailed,             ///< the equilibrium was not found (not converged, no anchors)
  kAnchorOverloaded,          ///< an anchor's grip does not hold its load in equilibrium
  /// Contingency: with the hopping robots hanging from the tethers an anchor lets go.
  kContingencyAnchorOverloaded,
  /// Contingency: the hanging robots' equilibrium stretches a tether to its stop.
  kContingencyOverStretched,
  /// Contingency: no equilibrium holds the hanging robots (not converged, nobody anchored).
  kContingencyNoEquilibrium,
  kCatchFailed,            ///< dynamic catch: the fall is not caught (a tether at its stop, ...)
  kCatchAnchorOverloaded,  ///< dynamic catch: the snatch of the fall pulls an anchor off
};

/// Short name: "valid", "unusable_site", "robots_overlap", "tether_over_stretched",
/// "equilibrium_over_stretched", "statics_failed", "anchor_overloaded",
/// "contingency_anchor_overloaded", "contingency_over_stretched",
/// "contingency_no_equilibrium", "catch_failed", "catch_anchor_overloaded".
[[nodiscard]] const char* toString(StanceCode code) noexcept;

/// What \p code means, for people: "a tether stretched beyond max_length_m in equilibrium".
[[nodiscard]] const char* describe(StanceCode code) noexcept;

/// Whether \p code is a failure of the contingency: of the hopping robots' failing to grip,
/// in statics or in the dynamic catch.
[[nodiscard]] constexpr bool isContingency(StanceCode code) noexcept {
  return code == StanceCode::kContingencyAnchorOverloaded ||
         code == StanceCode::kContingencyOverStretched ||
         code == StanceCode::kContingencyNoEquilibrium || code == StanceCode::kCatchFailed ||
         code == StanceCode::kCatchAnchorOverloaded;
}

/// The words that begin the reason of every failure of the contingency's statics
/// (kContingency...), before what failed.
inline constexpr std::string_view kContingencyWords =
    "contingency: if the hopping robots fail to grip";

/// The verdict on a stance.
struct StanceVerdict {
  StanceCode code{StanceCode::kValid};  ///< what failed, kValid when nothing did
  std::string reason;                   ///< why not, in words (naming robots), when not valid
  /// Smallest capacity / load over the anchors in equilibrium (>= 1 holds) [-].
  double equilibrium_margin{0.0};
  /// Smallest capacity / load over the anchors with the hopping robots hanging [-]; +inf when
  /// nobody hops.
  double contingency_margin{0.0};

  [[nodiscard]] bool valid() const noexcept { return code == StanceCode::kValid; }
};

/// Checks stances of one scenario's formation on one set of sites.
class StanceChecker {
 public:
  StanceChecker(const Scenario& scenario, const SiteSource& sites, StanceOptions options = {});

  /// Check the stance with robot r gripping site \p stance[r], robots of mass \p mass [kg], the
  /// robots in \p hopping about to leave (the contingency is their failing to grip).
  [[nodiscard]] StanceVerdict check(std::span<const std::uint32_t> stance, double mass,
                                    formation::RobotMask hopping) const;

  /// Robot centres of a stance [m].
  [[nodiscard]] std::vector<Eigen::Vector3d> centres(std::span<const std::uint32_t> stance) const;

 private:
  const Scenario& scenario_;
  const SiteSource& sites_;
  StanceOptions options_;
};

}  // namespace cliffhop::planner
