// `cliffhop terrain generate | import | crop | info`: cliffs as OctoMap octrees with rated grip
// sites (docs/terrain.md). generate makes a fractal cliff, import a terrain from a point cloud,
// crop cuts a window out of a terrain, info summarises an octree (and its .sites file).

#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/terrain/cliff.hpp"
#include "cliffhop/terrain/scanned_terrain.hpp"
#include "cliffhop/terrain/site_file.hpp"
#include "cliffhop/terrain/terrain.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace cliffhop::app {

namespace {

using Clock = std::chrono::steady_clock;

/// The library's key of a bad value as the option that set it.
InputError asOption(const InputError& e, const std::map<std::string, std::string>& options) {
  const auto it = options.find(e.key());
  if (it == options.end()) return e;
  return InputError(e.detail(), it->second, e.file(), e.line());
}

nlohmann::ordered_json vec(const Eigen::Vector3d& v) {
  return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

nlohmann::ordered_json infoJson(const terrain::Terrain& t, const std::string& file,
                                const std::string& sites_file) {
  const terrain::TerrainStats s = t.stats();
  nlohmann::ordered_json j;
  j["file"] = file;
  j["sites_file"] =
      sites_file.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(sites_file);
  j["bounds_m"] = {{"min", vec(s.bounds_min)}, {"max", vec(s.bounds_max)}};
  j["resolution_m"] = s.resolution;
  j["occupied_voxels"] = s.occupied_voxels;
  j["octree_nodes"] = s.octree_nodes;
  j["grip_sites"] = s.grip_sites;
  j["usable_grip_sites"] = s.usable_grip_sites;
  j["memory_bytes"] = s.memory_bytes;
  j["holding_force_n"] = {{"mean", s.force_mean},
                          {"min", s.force_mean_min},
                          {"max", s.force_mean_max},
                          {"p05_mean", s.force_p05_mean},
                          {"usable_mean", s.usable_force_mean}};
  j["min_holding_force_n"] = t.siteParams().min_holding_force;
  j["site_spacing_m"] = t.siteParams().spacing;
  auto classes = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < t.regionClasses().size(); ++c) {
    const auto& k = t.regionClasses()[c];
    classes.push_back(
        {{"name", k.name},
         {"roughness_m", k.micro.roughness},
         {"fractal_dimension", k.micro.fractal_dimension},
         {"engaged_mean", k.rating.engaged_mean},
         {"force_mean_n", k.rating.force_mean},
         {"force_std_n", k.rating.force_std},
         {"force_p05_n", k.rating.force_p05},
         {"shear_capacity_n", k.rating.shear_capacity},
         {"pull_off_capacity_n", k.rating.pull_off_capacity},
         {"sites", c < s.sites_per_class.size() ? s.sites_per_class[c][0] : 0},
         {"usable_sites", c < s.sites_per_class.size() ? s.sites_per_class[c][1] : 0}});
  }
  j["region_classes"] = classes;
  return j;
}

void printInfo(const terrain::Terrain& t, const std::string& file, const std::string& sites_file) {
  const terrain::TerrainStats s = t.stats();
  std::cout << "Terrain " << file
            << (sites_file.empty() ? " (no site file: sites derived from the voxels)"
                                   : " with sites " + sites_file)
            << "\n\n";
  Table a({"quantity", "value"});
  const auto xyz = [](const Eigen::Vector3d& v) {
    return "[" + formatNumber(v.x(), 5) + ", " + formatNumber(v.y(), 5) + ", " +
           formatNumber(v.z(), 5) + "] m";
  };
  a.add({"bounds min", xyz(s.bounds_min)});
  a.add({"bounds max", xyz(s.bounds_max)});
  a.add({"resolution", formatNumber(s.resolution) + " m"});
  a.add({"occupied voxels", std::to_string(s.occupied_voxels)});
  a.add({"octree nodes", std::to_string(s.octree_nodes)});
  a.add({"grip sites", std::to_string(s.grip_sites)});
  a.add({"usable grip sites", std::to_string(s.usable_grip_sites) + " (>= " +
                                  formatNumber(t.siteParams().min_holding_force) + " N)"});
  a.add({"mean holding force", formatNumber(s.force_mean, 4) + " N (usable sites " +
                                   formatNumber(s.usable_force_mean, 4) + " N)"});
  a.add({"memory", formatNumber(static_cast<double>(s.memory_bytes) / 1e6, 4) + " MB"});
  a.print(std::cout);
  std::cout << "\nRegion classes (each rated once by the microspine model)\n\n";
  Table c({"class", "G [m]", "engaged", "mean [N]", "p05 [N]", "pull-off [N]", "sites", "usable"});
  for (std::size_t i = 0; i < t.regionClasses().size(); ++i) {
    const auto& k = t.regionClasses()[i];
    c.add({k.name, formatNumber(k.micro.roughness, 3), formatNumber(k.rating.engaged_mean, 3),
           formatNumber(k.rating.force_mean, 4), formatNumber(k.rating.force_p05, 4),
           formatNumber(k.rating.pull_off_capacity, 3),
           std::to_string(i < s.sites_per_class.size() ? s.sites_per_class[i][0] : 0),
           std::to_string(i < s.sites_per_class.size() ? s.sites_per_class[i][1] : 0)});
  }
  c.print(std::cout);
}

void report(const terrain::Terrain& t, const std::string& out, bool json, double seconds) {
  if (json) {
    nlohmann::ordered_json j = infoJson(t, out, terrain::siteFilePath(out).string());
    j["wall_time_s"] = seconds;
    printJson(j);
  } else {
    printInfo(t, out, terrain::siteFilePath(out).string());
  }
  std::cerr << "wrote " << out << " and " << terrain::siteFilePath(out).string() << " ("
            << formatNumber(seconds, 3) << " s)\n";
}

struct TerrainOptions {
  CommonOptions common;
  terrain::CliffParams cliff;
  terrain::ImportParams import;
  std::string out;
  std::string cloud;
  std::string info_file;
  std::string crop_file;
  std::vector<double> crop_x;
  std::vector<double> crop_z;
};

/// The fields of a cliff's parameters, as the options of `terrain generate`.
const std::map<std::string, std::string> kGenerateOptions{
    {"width_m", "--width"},
    {"height_m", "--height"},
    {"resolution_m", "--resolution"},
    {"seed", "--seed"},
    {"slope_deg", "--slope-deg"},
    {"relief_m", "--relief"},
    {"ledges_per_1000m2", "--ledges"},
    {"overhangs_per_1000m2", "--overhangs"},
    {"slabs_per_1000m2", "--slabs"},
    {"cracks_per_1000m2", "--cracks"},
    {"sites.spacing_m", "--site-spacing"},
    {"sites.min_holding_force_n", "--min-force"},
    {"sites.rating_spines", "--rating-spines"}};

/// The fields of an import's parameters, as the options of `terrain import`.
const std::map<std::string, std::string> kImportOptions{
    {"resolution_m", "--resolution"},
    {"sites.spacing_m", "--site-spacing"},
    {"micro.roughness_m", "--roughness"},
    {"sites.min_holding_force_n", "--min-force"}};

CLI::App* addGenerateCommand(CLI::App& sub, TerrainOptions& o) {
  CLI::App* gen = sub.add_subcommand(
      "generate",
      "Generate a cliff (wall frame: x along the wall, z up, y out of the wall) with macro "
      "relief, ledges, overhangs, smooth slabs, cracks and patches of differing micro-roughness");
  addCommonOptions(*gen, o.common);
  auto& c = o.cliff;
  gen->add_option("--out", o.out, "octree file to write, .bt or .ot (and its .sites)")->required();
  gen->add_option("--width", c.width_m, "extent along the wall [m]")->capture_default_str();
  gen->add_option("--height", c.height_m, "extent up the wall [m]")->capture_default_str();
  gen->add_option("--resolution", c.resolution_m, "voxel size [m]")->capture_default_str();
  gen->add_option("--seed", c.seed, "seed of the relief and the features")->capture_default_str();
  gen->add_option("--slope-deg", c.slope_deg,
                  "mean wall angle from horizontal: 90 vertical, > 90 overhanging [deg]")
      ->capture_default_str();
  gen->add_option("--relief", c.relief_m, "RMS of the macro relief [m]")->capture_default_str();
  gen->add_option("--ledges", c.ledges_per_1000m2, "ledges per 1000 m^2")->capture_default_str();
  gen->add_option("--overhangs", c.overhangs_per_1000m2, "overhanging bands per 1000 m^2")
      ->capture_default_str();
  gen->add_option("--slabs", c.slabs_per_1000m2, "smooth slabs per 1000 m^2")
      ->capture_default_str();
  gen->add_option("--cracks", c.cracks_per_1000m2, "cracks per 1000 m^2")->capture_default_str();
  gen->add_option("--site-spacing", c.sites.spacing, "distance between grip sites [m]")
      ->capture_default_str();
  gen->add_option("--min-force", c.sites.min_holding_force,
                  "least design capacity of a usable site [N]")
      ->capture_default_str();
  gen->add_option("--rating-spines", c.sites.rating_spines,
                  "spine drags simulated per region-class rating (0: the skin's count)")
      ->capture_default_str();
  return gen;
}

CLI::App* addImportCommand(CLI::App& sub, TerrainOptions& o) {
  CLI::App* imp = sub.add_subcommand(
      "import",
      "Make a terrain from a point cloud (.xyz text, .ply ascii or binary little-endian) given "
      "in the wall frame: voxels, height field, grip sites with PCA normals");
  addCommonOptions(*imp, o.common);
  imp->add_option("cloud", o.cloud, "point cloud file")->required();
  imp->add_option("--out", o.out, "octree file to write, .bt or .ot (and its .sites)")->required();
  auto& ip = o.import;
  imp->add_option("--resolution", ip.resolution, "voxel size [m]")->capture_default_str();
  imp->add_option("--site-spacing", ip.sites.spacing, "distance between grip sites [m]")
      ->capture_default_str();
  imp->add_option("--roughness", ip.micro.roughness,
                  "fractal roughness G assumed for the scanned rock [m]")
      ->capture_default_str();
  imp->add_option("--min-force", ip.sites.min_holding_force,
                  "least design capacity of a usable site [N]")
      ->capture_default_str();
  return imp;
}

CLI::App* addInfoCommand(CLI::App& sub, TerrainOptions& o) {
  CLI::App* info = sub.add_subcommand(
      "info",
      "Summarise an octree (.bt or .ot) and its grip sites: bounds, voxels, sites, holding "
      "forces, memory. Without a .sites file the sites are derived from the voxels.");
  addCommonOptions(*info, o.common);
  info->add_option("file", o.info_file, "octree file, .bt or .ot")->required();
  return info;
}

/// The bounds of a window, as the options of `terrain crop`.
const std::map<std::string, std::string> kCropOptions{
    {"x_min_m", "--x"}, {"x_max_m", "--x"}, {"z_min_m", "--z"}, {"z_max_m", "--z"}};

CLI::App* addCropCommand(CLI::App& sub, TerrainOptions& o) {
  CLI::App* crop = sub.add_subcommand(
      "crop",
      "Cut a window out of a terrain (.bt or .ot with its .sites): the voxels, height field and "
      "rated grip sites with x and z within the bounds, the same rock, written as a terrain of "
      "its own (a part of a big scan or cliff to study, or the same climb on the part and on "
      "the whole)");
  addCommonOptions(*crop, o.common);
  crop->add_option("file", o.crop_file, "octree file to cut from, .bt or .ot")->required();
  crop->add_option("--out", o.out, "octree file to write, .bt or .ot (and its .sites)")->required();
  crop->add_option("--x", o.crop_x, "MIN,MAX along the wall, frame W [m] (default: all of it)")
      ->expected(2)
      ->delimiter(',');
  crop->add_option("--z", o.crop_z, "MIN,MAX up the wall, frame W [m] (default: all of it)")
      ->expected(2)
      ->delimiter(',');
  return crop;
}

terrain::Terrain cropTerrain(const TerrainOptions& o, const planner::Scenario& scenario) {
  const terrain::Terrain from = terrain::Terrain::load(o.crop_file, scenario.microspines);
  // By default all of it: the octree's bounds and the height field's, whichever reach farther.
  const terrain::HeightField& f = from.heightField();
  double lo[3], hi[3];
  from.octree().getMetricMin(lo[0], lo[1], lo[2]);
  from.octree().getMetricMax(hi[0], hi[1], hi[2]);
  const double x_min = o.crop_x.empty() ? std::min(lo[0], f.x0()) : o.crop_x[0];
  const double x_max =
      o.crop_x.empty() ? std::max(hi[0], f.x0() + (f.nx() - 1) * f.spacing()) : o.crop_x[1];
  const double z_min = o.crop_z.empty() ? std::min(lo[2], f.z0()) : o.crop_z[0];
  const double z_max =
      o.crop_z.empty() ? std::max(hi[2], f.z0() + (f.nz() - 1) * f.spacing()) : o.crop_z[1];
  try {
    return from.window(x_min, x_max, z_min, z_max);
  } catch (const InputError& e) {
    throw asOption(e, kCropOptions);
  }
}

terrain::Terrain generate(const TerrainOptions& o, const planner::Scenario& scenario) {
  try {
    o.cliff.validate();
    Progress progress("terrain generate");
    return terrain::generateCliff(o.cliff, scenario.microspines,
                                  [&](double f, const std::string&) { progress(f); });
  } catch (const InputError& e) {
    throw asOption(e, kGenerateOptions);
  }
}

terrain::Terrain importCloud(const TerrainOptions& o, const planner::Scenario& scenario) {
  try {
    o.import.validate();
    Progress progress("terrain import");
    return terrain::importPointCloud(o.cloud, o.import, scenario.microspines,
                                     [&](double f, const std::string&) { progress(f); });
  } catch (const InputError& e) {
    throw asOption(e, kImportOptions);
  }
}

/// Save a generated or imported terrain with its sites, then summarise it.
int saveAndReport(const terrain::Terrain& t, const TerrainOptions& o, Clock::time_point start) {
  t.save(o.out);
  report(t, o.out, o.common.json, std::chrono::duration<double>(Clock::now() - start).count());
  return int{kExitOk};
}

int printTerrainInfo(const TerrainOptions& o, const planner::Scenario& scenario) {
  const std::string sites = terrain::siteFilePath(o.info_file).string();
  std::error_code ec;
  const bool has_sites = std::filesystem::exists(sites, ec);
  terrain::SiteParams sp;
  const terrain::Terrain t = terrain::Terrain::load(o.info_file, scenario.microspines, sp);
  if (o.common.json) {
    printJson(infoJson(t, o.info_file, has_sites ? sites : ""));
  } else {
    printInfo(t, o.info_file, has_sites ? sites : "");
  }
  return int{kExitOk};
}

}  // namespace

Runner addTerrainCommand(CLI::App& app) {
  auto opts = std::make_shared<TerrainOptions>();
  CLI::App* sub = app.add_subcommand(
      "terrain",
      "Cliffs as OctoMap octrees (.bt, .ot) with grip sites rated by the microspine model, "
      "saved in a .sites file beside the octree: generate a fractal cliff, import a scan, cut "
      "a window out of one, or summarise a terrain.");
  sub->require_subcommand(1);
  CLI::App* gen = addGenerateCommand(*sub, *opts);
  CLI::App* imp = addImportCommand(*sub, *opts);
  CLI::App* info = addInfoCommand(*sub, *opts);
  CLI::App* crop = addCropCommand(*sub, *opts);

  return [opts, gen, imp, info, crop]() {
    const planner::Scenario scenario = resolveScenario(opts->common);
    const auto start = Clock::now();
    if (gen->parsed()) return saveAndReport(generate(*opts, scenario), *opts, start);
    if (imp->parsed()) return saveAndReport(importCloud(*opts, scenario), *opts, start);
    if (info->parsed()) return printTerrainInfo(*opts, scenario);
    if (crop->parsed()) return saveAndReport(cropTerrain(*opts, scenario), *opts, start);
    return int{kExitInternal};
  };
}

}  // namespace cliffhop::app
