#pragma once
/// \file terrain.hpp
/// The cliff a climb is planned on, as a user's program names it: a generated cliff, an octree
/// loaded from a file (a generated cliff saved, or a scan), or the paper's idealised flat wall.
/// It hands the planner and the simulation the grip sites they need, rated for the scenario's
/// robots (planner::SiteSource).

#include <filesystem>
#include <memory>
#include <optional>

#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/terrain/cliff.hpp"
#include "cliffhop/terrain/terrain.hpp"

namespace cliffhop {

/// What a generated cliff is made of: its size, seed, relief, features and rock classes.
using TerrainSpec = terrain::CliffParams;

/// A cliff to climb. Cheap to copy: a generated or loaded terrain is shared, never copied.
class Terrain {
 public:
  /// The paper's flat wall (the default): every grip holds 30 engaged spines.
  Terrain() = default;

  /// A generated cliff (Weierstrass-Mandelbrot relief, ledges, slabs, cracks), its grip sites
  /// rated for \p spines. InputError naming the field of \p spec that is out of range.
  [[nodiscard]] static Terrain generate(const TerrainSpec& spec,
                                        const terrain::MicrospineParams& spines = {},
                                        const ProgressFn& progress = {});
  /// The octree in \p path (`.bt` or `.ot`) and its site file beside it; an octree without one
  /// (a scan) has its sites derived from its voxels, rated for \p spines. InputError for a
  /// missing, truncated or corrupt file.
  [[nodiscard]] static Terrain load(const std::filesystem::path& path,
                                    const terrain::MicrospineParams& spines = {});
  /// The flat vertical wall y = 0, every grip holding \p spines_per_grip engaged spines of the
  /// scenario's microspines (each capacity_mean_n), its sites up to \p top_m above the start
  /// (0: 5 m above the goal). InputError naming `terrain.spines_per_grip` or `terrain.top_m`.
  [[nodiscard]] static Terrain flatWall(double spines_per_grip = 30.0, double top_m = 0.0);

  /// The part of a generated or loaded terrain with x in [x_min_m, x_max_m] and z in
  /// [z_min_m, z_max_m], the same rock (terrain::Terrain::window); not saved, so file() is
  /// empty. InputError for the flat wall, or naming the bound at fault.
  [[nodiscard]] Terrain window(double x_min_m, double x_max_m, double z_min_m,
                               double z_max_m) const;

  [[nodiscard]] bool isFlatWall() const { return cliff_ == nullptr; }
  /// The generated or loaded terrain; null for the flat wall.
  [[nodiscard]] const std::shared_ptr<const terrain::Terrain>& cliff() const { return cliff_; }
  /// The file the terrain was loaded from or saved to; empty otherwise.
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  /// Engaged spines of every flat-wall grip [-]; empty for a terrain, whose sites rate their own.
  [[nodiscard]] std::optional<double> wallSpines() const;

  /// Write a generated terrain to \p path (`.bt` or `.ot`, its `.sites` beside it), so that a
  /// plan made on it can name it; remembered as file(). InputError for the flat wall.
  void save(const std::filesystem::path& path);

  /// The grip sites for \p scenario's robots on a climb to \p goal_height_m: a terrain's rated
  /// sites, or the flat wall's grid every \p wall_spacing_m around the formation.
  [[nodiscard]] std::unique_ptr<planner::SiteSource> sites(const planner::Scenario& scenario,
                                                           double goal_height_m,
                                                           double wall_spacing_m = 0.05) const;

 private:
  std::shared_ptr<const terrain::Terrain> cliff_;
  std::filesystem::path file_;
  double wall_spines_{30.0};
  double wall_top_m_{0.0};
};

}  // namespace cliffhop
