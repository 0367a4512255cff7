#pragma once
/// \file scenario.hpp
/// A scenario: every parameter a run uses — the body, the robot, its spines, the tethers, the
/// formation and what to plan (the `plan:` section), so that a run is one file. A scenario file
/// names any subset; the rest keep the defaults, which reproduce the paper (docs/parameters.md
/// lists them all, `cliffhop params` prints them).

#include <filesystem>
#include <string>

#include "cliffhop/dynamics/body.hpp"
#include "cliffhop/dynamics/formation_params.hpp"
#include "cliffhop/dynamics/robot_params.hpp"
#include "cliffhop/dynamics/tether_params.hpp"
#include "cliffhop/planner/plan_request.hpp"
#include "cliffhop/terrain/microspine_params.hpp"

namespace cliffhop::planner {

/// Everything a run is parameterised by.
struct Scenario {
  std::string name{"paper-mars-4"};  ///< short name, echoed in outputs
  std::string description{"The paper's 4 SphereX robots in an X of tethers on a Martian cliff"};
  dynamics::Body body{};                    ///< where the climb happens
  dynamics::RobotParams robot{};            ///< every robot (they are identical)
  terrain::MicrospineParams microspines{};  ///< each robot's spine skin
  dynamics::TetherParams tethers{};         ///< the tether network
  dynamics::FormationParams formation{};    ///< how many robots and where they start
  PlanRequest plan{};                       ///< what `cliffhop plan` plans, and how

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.text("name", s.name, "short name of the scenario, echoed in outputs");
    v.text("description", s.description, "one line saying what the scenario is");
    v.section("body", s.body, "celestial body (or just its name: body: moon)");
    v.section("robot", s.robot, "one SphereX robot (all robots are identical)");
    v.section("microspines", s.microspines, "each robot's microspine skin");
    v.section("tethers", s.tethers, "spring tethers linking the robots");
    v.section("formation", s.formation, "number of robots and their initial positions");
    v.section("plan", s.plan, "what to plan and how (cliffhop plan's defaults; flags override)");
  }

  /// Check every declared field against its range, fill derived defaults (formation
  /// positions) and run every cross-field check. Throws InputError with the dotted key of the
  /// offending field, so a scenario built in code is held to what a file is.
  void resolve();

  /// Read and resolve the scenario file \p path (YAML; scenario_io.hpp's loadScenario).
  [[nodiscard]] static Scenario fromFile(const std::filesystem::path& path);
};

/// The built-in default: the paper's 4-robot climb on Mars, resolved.
[[nodiscard]] Scenario defaultScenario();

}  // namespace cliffhop::planner
