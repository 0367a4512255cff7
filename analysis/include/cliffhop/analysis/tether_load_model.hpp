#pragma once
/// \file tether_load_model.hpp
/// The per-anchor load models of the Monte Carlo of formation failure (montecarlo.hpp):
/// `tethered`, each anchor's load from the tether statics (eq. 9), and `dynamic`, the peak of
/// the dynamic catch (the snatch load). Both are built from a Scenario: formation positions,
/// tether parameters, body gravity and robot mass.
///
/// A load is a scalar per anchor because the grip's capacity scales with the drawn spine
/// capacities: a robot whose S engaged spines draw c_1..c_S holds a shear of C = sum c_i along
/// the wall and a pull-off of f C (f = microspines.pull_off_fraction), so it holds the force F
/// it puts on the wall exactly when C >= GripCapacity{1, f, cone}.utilisation(F), the
/// *equivalent shear load* of F (GripCapacity is homogeneous). That is the load this model
/// gives; C is what the Monte Carlo draws.
///
/// Cascade semantics (montecarlo.hpp): an anchor whose capacity is below its load lets go and
/// the loads of the larger failing set are looked up. Here the loads of a failing set are
/// those of that set failing together from the stance — the statics of the larger set (the
/// order of release does not change an equilibrium), or a catch of all of them falling from
/// rest at their stance (an approximation: a robot that lets go mid-catch falls from a stretched
/// state). Loads are computed once per failing set, before the trials.
///
/// Formation size. The Monte Carlo sweeps N: a formation of the scenario's own size uses its
/// positions; any other size uses FormationParams::defaultPositions(N), with the scenario's
/// tethers. An explicit edge list only fits its own N; a stance that stretches a tether beyond
/// max_length is bad input. Both are InputError (key "robots") when that N is asked for.
///
/// A failing set whose equilibrium, or catch, stretches a tether to its stop gets infinite
/// loads (the formation falls: the spring model, and the grip, cannot bear the stop's impact).

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cliffhop/analysis/montecarlo.hpp"
#include "cliffhop/formation/tether_catch.hpp"
#include "cliffhop/formation/tether_network.hpp"
#include "cliffhop/formation/tether_statics.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::analysis {

/// Which directions along the wall a grip holds its shear in.
enum class GripDirections {
  /// Spines all round the sphere: the full shear capacity in any direction along the wall
  /// (some of a SphereX's spines face every direction), pull-off f times it (the default).
  kIsotropic,
  /// Hooks dragged down the wall (terrain's GripRating model): the load along the wall must
  /// point down within the friction cone of microspines.friction's lower end.
  kHooks,
};

/// Names for --grip: "isotropic", "hooks".
[[nodiscard]] const char* toString(GripDirections g) noexcept;

/// Options of the tether load models.
struct TetherLoadOptions {
  GripDirections grip{GripDirections::kIsotropic};
  formation::StaticsOptions statics{};
  /// Options of the catch (dynamic model); its unit_grip is set from the scenario and \ref grip.
  /// The integrator's default tolerance (1e-9) leaves a peak error of order 1e-6 of the load.
  formation::CatchOptions catch_options{.integrator = {.rel_tol = 1e-9, .abs_tol = 1e-11}};
};

/// The `tethered` (statics) or `dynamic` (catch) load model.
class TetherLoadModel final : public LoadModel {
 public:
  enum class Kind { kStatic, kDynamic };

  /// Throws InputError for a scenario whose robot mass or gravity is not positive.
  TetherLoadModel(Kind kind, const planner::Scenario& scenario,
                  const TetherLoadOptions& options = {});

  [[nodiscard]] std::string name() const override {
    return kind_ == Kind::kStatic ? "tethered" : "dynamic";
  }
  [[nodiscard]] bool pooled() const override { return false; }
  /// Equivalent shear loads [N] of the anchors (robots not in \p failing, increasing index).
  /// Throws InputError (key "robots") when the scenario has no valid network of \p robots.
  [[nodiscard]] std::vector<double> anchorLoads(int robots,
                                                formation::RobotMask failing) const override;

  /// The grip of unit shear capacity whose utilisation is the equivalent shear load.
  [[nodiscard]] const formation::GripCapacity& unitGrip() const noexcept { return unit_grip_; }
  /// The network of a formation of \p robots (throws as \ref anchorLoads).
  [[nodiscard]] const formation::TetherNetwork& network(int robots) const;

 private:
  struct Formation {
    std::optional<formation::TetherNetwork> network;
    std::string error;  // why there is none
  };

  Kind kind_;
  double mass_;
  double gravity_;
  formation::GripCapacity unit_grip_;
  TetherLoadOptions options_;
  std::vector<Formation> formations_;  // index N, 0..8
};

/// The tether load model called \p name ("tethered" or "dynamic") for \p scenario; InputError
/// (key "model") for another name.
[[nodiscard]] std::unique_ptr<LoadModel> makeTetherLoadModel(std::string_view name,
                                                             const planner::Scenario& scenario,
                                                             const TetherLoadOptions& options = {});

}  // namespace cliffhop::analysis
