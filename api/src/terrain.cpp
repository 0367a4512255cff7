#include "cliffhop/api/terrain.hpp"

#include <algorithm>
#include <cmath>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/planner/terrain_sites.hpp"

namespace cliffhop {

Terrain Terrain::generate(const TerrainSpec& spec, const terrain::MicrospineParams& spines,
                          const ProgressFn& progress) {
  Terrain t;
  t.cliff_ =
      std::make_shared<const terrain::Terrain>(terrain::generateCliff(spec, spines, progress));
  return t;
}

Terrain Terrain::load(const std::filesystem::path& path, const terrain::MicrospineParams& spines) {
  Terrain t;
  t.cliff_ = std::make_shared<const terrain::Terrain>(terrain::Terrain::load(path, spines));
  t.file_ = path;
  return t;
}

Terrain Terrain::window(double x_min_m, double x_max_m, double z_min_m, double z_max_m) const {
  if (isFlatWall()) {
    throw InputError("the flat wall has no window: generate or load a terrain", "terrain");
  }
  Terrain t;
  t.cliff_ =
      std::make_shared<const terrain::Terrain>(cliff_->window(x_min_m, x_max_m, z_min_m, z_max_m));
  return t;
}

Terrain Terrain::flatWall(double spines_per_grip, double top_m) {
  if (!(spines_per_grip > 0.0) || !std::isfinite(spines_per_grip)) {
    throw InputError("must be > 0, got " + formatNumber(spines_per_grip),
                     "terrain.spines_per_grip");
  }
  if (!(top_m >= 0.0) || !std::isfinite(top_m)) {
    throw InputError("must be >= 0 m (0: 5 m above the goal), got " + formatNumber(top_m),
                     "terrain.top_m");
  }
  Terrain t;
  t.wall_spines_ = spines_per_grip;
  t.wall_top_m_ = top_m;
  return t;
}

std::optional<double> Terrain::wallSpines() const {
  if (!isFlatWall()) return std::nullopt;
  return wall_spines_;
}

void Terrain::save(const std::filesystem::path& path) {
  if (isFlatWall()) {
    throw InputError("the flat wall is not a terrain file; generate or load a terrain to save",
                     "terrain");
  }
  cliff_->save(path);
  file_ = path;
}

std::unique_ptr<planner::SiteSource> Terrain::sites(const planner::Scenario& s,
                                                    double goal_height_m,
                                                    double wall_spacing_m) const {
  if (!isFlatWall()) {
    return std::make_unique<planner::TerrainSites>(cliff_, s.robot.mass, s.robot.radius(),
                                                   s.body.surface_gravity);
  }
  const double top = wall_top_m_ > 0.0 ? wall_top_m_ : goal_height_m + 5.0;
  return std::make_unique<planner::FlatWallSites>(
      planner::flatWallFor(s, wall_spines_, top, wall_spacing_m));
}

}  // namespace cliffhop
