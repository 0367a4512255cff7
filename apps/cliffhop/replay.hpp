#pragma once
// The data of a climb's replay page (`cliffhop simulate --html`): the simulated trajectory of
// every robot and of the tethers' hub, every hop's time window and planned thrust, the events
// (slips, recoveries, anchors letting go) and the cliff's surface, as one JSON object
// ("cliffhop_replay": 1) that web/src/replay.js draws with three.js.
//
// Encoding, to keep a climb of hundreds of metres small: positions are integers of millimetres
// and times integers of milliseconds, each array stored as the differences of consecutive
// values (the first from 0), so a robot at rest costs "0," a coordinate and sample. Frame W of
// the wall: x along the wall, z up, y out of the wall.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "cliffhop/planner/plan.hpp"
#include "cliffhop/simulation/climb_simulation.hpp"

namespace cliffhop::terrain {
class Terrain;
}

namespace cliffhop::app {

/// Limits of a replay's size.
struct ReplayOptions {
  /// At most this many instants; more samples are thinned evenly (the last is kept). 60000 at
  /// the simulation's 20 Hz is 50 minutes of climbing.
  std::size_t max_samples{60000};
  /// At most this many vertices of a terrain's height field (decimated evenly) [-].
  std::size_t max_terrain_vertices{90000};
  /// The cliff drawn reaches this far beyond every position of the climb [m].
  double margin{2.0};
};

/// The replay of \p sim, the simulation of \p plan (from the file \p source, for the title),
/// on \p terrain (the plan's, loaded; null for the flat wall y = 0).
[[nodiscard]] nlohmann::ordered_json replayData(const planner::Plan& plan,
                                                const simulation::SimulationResult& sim,
                                                const terrain::Terrain* terrain,
                                                const std::string& source,
                                                const ReplayOptions& options = {});

}  // namespace cliffhop::app
