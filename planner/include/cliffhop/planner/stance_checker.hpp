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

#include "cliffhop/dynamics/tether_network.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"

namespace cliffhop::planner {

/// What a stance check asks.
struct StanceOptions {
  bool dynamic_catch{false};  ///< also require the anchors to hold the snatch of a fall
};

/// The verdict on a stance.
struct StanceVerdict {
  bool valid{false};
  std::string reason;  ///< why not, when not valid
  /// Smallest capacity / load over the anchors in equilibrium (>= 1 holds) [-].
  double equilibrium_margin{0.0};
  /// Smallest capacity / load over the anchors with the hopping robots hanging [-]; +inf when
  /// nobody hops.
  double contingency_margin{0.0};
};

/// Checks stances of one scenario's formation on one set of sites.
class StanceChecker {
 public:
  StanceChecker(const Scenario& scenario, const SiteSource& sites, StanceOptions options = {});

  /// Check the stance with robot r gripping site \p stance[r], robots of mass \p mass [kg], the
  /// robots in \p hopping about to leave (the contingency is their failing to grip).
  [[nodiscard]] StanceVerdict check(std::span<const std::uint32_t> stance, double mass,
                                    dynamics::RobotMask hopping) const;

  /// Robot centres of a stance [m].
  [[nodiscard]] std::vector<Eigen::Vector3d> centres(std::span<const std::uint32_t> stance) const;

 private:
  const Scenario& scenario_;
  const SiteSource& sites_;
  StanceOptions options_;
};

}  // namespace cliffhop::planner
