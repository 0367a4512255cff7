#pragma once
/// \file climb_simulation.hpp
/// Proof of a plan by simulation: the whole climb in the inline integrator, every robot and
/// the tethers, the thrust profiles, gripping and releasing (`cliffhop simulate`).
///
/// Modes. A robot is *anchored* (position fixed; its contact force is what the equilibrium of
/// its weight and its tethers' pull requires, F_c = -(F_g + F_s), checked against its grip at
/// every step), *flying* (the 6-DOF model of robot_model.hpp following its hop's thrust
/// profile with the PD attitude loop, as hop_replay.hpp does, the tethers pulling on it too),
/// or *falling* (engine off, attitude held, under gravity and its tethers, after a failed
/// grip or an anchor that let go; its spines drag on the rock, SimulationOptions::wall_drag).
/// The hub is massless and quasi-static
/// (dynamics/formation_tethers.hpp).
///
/// Events, not fixed steps, switch the modes: a hop's touchdown is the end of its profile
/// (the integration stops at it and at every node of the profile, where the thrust has a
/// kink); a tether going taut or slack restarts the integration (a kink of the force law);
/// an anchor whose grip utilisation reaches 1 lets go (it falls); a tether at its stop
/// (max_length) ends the climb as a fall. A robot whose grip fails hangs until it is nearly at
/// rest: an instant of least speed (located as an event, v . a = 0) below 2 cm/s, at least 1 s
/// after the slip and with an acceleration under g/2 (not the bottom of the snatch) — the
/// turning point of its swing, which the tethers' axial dampers hardly damp. It hops from there
/// back to its planned site, the recovery hop solved by the hop optimiser (Ipopt) from rest at
/// that point (its residual speed, < 2 cm/s, is set to zero: it is the spines' last drag); the rest
/// of the plan follows, delayed by the time lost. A robot that grips more than the site
/// tolerance off its planned site hops back to it the same way, a *correction*
/// (SimulationOptions::correct_misses), unless its trial flight makes an anchor let go. Before
/// that, a lone hop whose planned profile, flown from where the robot grips, would land more
/// than the site tolerance off or make an anchor let go is re-solved from there the same way and
/// flown on the new profile when that lands nearer (SimulationOptions::replan_misses): the
/// planned flight is then a prediction the robot discards, not part of the climb.
///
/// Frame W of the wall: x along the wall, z up, y out of the wall.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/core/progress.hpp"
#include "cliffhop/dynamics/integrator_options.hpp"
#include "cliffhop/dynamics/landing_guidance.hpp"
#include "cliffhop/planner/plan.hpp"
#include "cliffhop/planner/site_source.hpp"

namespace cliffhop::simulation {

/// A grip to fail: robot \ref robot slips on its \ref hop -th hop (1-based count of that
/// robot's hops in the plan).
struct FailGrip {
  int robot{1};  ///< 1..N
  int hop{1};    ///< 1..(hops of that robot)
};

/// Parse "robot=R,hop=H" (either order); InputError naming \p option otherwise.
[[nodiscard]] FailGrip parseFailGrip(const std::string& spec,
                                     const std::string& option = "fail_grips");

/// Options of a climb simulation.
struct SimulationOptions {
  std::vector<FailGrip> fail_grips;  ///< grips that fail (each once; the retry holds)
  /// Integrator tolerances (positions [m], velocities [m/s], mass [kg], ...).
  dynamics::DopriOptions integrator{.rel_tol = 1e-8, .abs_tol = 1e-10};
  double sample_interval{0.05};  ///< spacing of the recorded trajectory [s]; 0: none
  /// A climb succeeds when every robot ends gripping within this of its planned last site
  /// [m] (the fixed gait's site radius).
  double site_tolerance{0.35};
  double hang_time_max{30.0};  ///< longest wait for a hanging robot to come to rest [s]
  /// Drag along the wall on a falling robot, its spines scraping the rock it slides on
  /// [N s/m]. The tethers' dampers act along the tethers only, so without it the sideways
  /// swing of a hanging robot hardly decays; 3 N s/m is one tether's damping.
  double wall_drag{3.0};
  /// Grip of the flat wall in spines when the plan carries none (cmd plan's default).
  double default_wall_spines{30.0};
  /// The sites the plan was made on (a terrain's): each anchor then holds what its site holds
  /// (the plan's start_sites and to_site), instead of the flat wall's grip. Must outlive the
  /// simulation; null for the flat wall.
  const planner::SiteSource* sites{nullptr};
  /// Fly each hop closed-loop to its planned site (dynamics/landing_guidance.hpp): its profile
  /// is the nominal, corrected by feedback on the robot's state. Open-loop (false), each
  /// profile is flown as planned from wherever the robot gripped, and the misses add up.
  bool guided{true};
  /// A robot that grips more than site_tolerance off its planned site hops back to it (a
  /// correction hop, solved and aimed as a recovery hop is, at most 3 tries) before the climb
  /// goes on, as an operator would have it do; its propellant and time are counted. False: it
  /// stays where it gripped, and only the last grip of each robot is held to the tolerance.
  bool correct_misses{true};
  /// A lone hop of the plan whose planned profile would land more than site_tolerance off its
  /// site, or make an anchor let go, is re-solved before take-off from where the robot grips
  /// (Ipopt, aimed by trial flights as a correction is) and flown on the new profile when that
  /// lands nearer, as the robot's own planner would, knowing the formation's state. False: every
  /// hop is flown on its planned profile.
  bool replan_misses{true};
  dynamics::GuidanceOptions guidance{};  ///< gains of the guidance when guided
  /// Told after each hop: the share of the plan's hops flown, and "12 of 40 hops, t = 61.2 s".
  ProgressFn progress{};
};

/// One recorded instant (Figs. 10-11).
struct SimulationSample {
  double t{0.0};                                    ///< [s]
  std::vector<Eigen::Vector3d> robots;              ///< robot centres [m]
  Eigen::Vector3d centre{Eigen::Vector3d::Zero()};  ///< their mean [m]
};

/// A grip that failed and what followed.
struct FailedGripEvent {
  int robot{1};
  int hop{1};                       ///< the robot's hop count (1-based)
  double time{0.0};                 ///< when it slipped (its touchdown) [s]
  double lowest_z{0.0};             ///< lowest centre height while hanging [m]
  double drop{0.0};                 ///< how far below the planned site it hung at rest [m]
  double recovery_start{0.0};       ///< take-off of the recovery hop [s]
  double recovered_time{0.0};       ///< when it gripped again [s] (0 if never)
  double recovery_propellant{0.0};  ///< propellant of the recovery hop [kg]
  bool recovered{false};
};

/// What the simulation found.
struct SimulationResult {
  /// Every hop flown, every robot gripping at the end within SimulationOptions::site_tolerance
  /// of its planned site.
  bool succeeded{false};
  std::string message;                     ///< why not, when not
  double height{0.0};                      ///< rise of the lowest robot from the start [m]
  double planned_height{0.0};              ///< the plan's height_climbed [m]
  double time{0.0};                        ///< end of the simulation [s]
  double planned_time{0.0};                ///< the plan's [s]
  std::vector<double> propellant_used;     ///< per robot, from the integrated mass [kg]
  std::vector<double> propellant_planned;  ///< per robot, the plan's [kg]
  /// Over hops: the distance of each touchdown from where it should have landed: the planned
  /// site when guided, take-off + the planned hop's displacement when open-loop [m].
  double landing_error_worst{0.0};
  double landing_error_mean{0.0};  ///< [m]
  /// Landing error of each planned hop flown, in plan order (recovery hops not included) [m].
  std::vector<double> landing_errors;
  double max_site_offset{0.0};    ///< largest distance of a grip from its planned site [m]
  double peak_anchor_load{0.0};   ///< largest equivalent shear load of an anchor [N]
  double min_anchor_margin{0.0};  ///< smallest capacity / load of an anchor over the climb [-]
  std::vector<double> peak_anchor_load_per_robot;  ///< [N]
  double max_tether_extension{0.0};                ///< largest L - L0 of a tether [m]
  double max_tether_length{0.0};                   ///< largest L [m]
  double max_tether_tension{0.0};                  ///< [N]
  double grip_capacity{0.0};                       ///< shear capacity of a grip [N]
  /// Contact forces F_c of the anchors at the start, all at rest [N] (sanity: their vertical
  /// components sum to the formation's weight).
  std::vector<Eigen::Vector3d> start_contact_forces;
  double start_weight{0.0};  ///< weight of the formation at the start [N]
  std::vector<FailedGripEvent> failed_grips;
  std::vector<int> let_go;           ///< robots whose anchors let go, in order
  std::vector<double> let_go_times;  ///< when [s]
  double extra_propellant{0.0};      ///< propellant of the recovery hops [kg]
  /// Time lost to failed grips, corrections and re-solved hops that fly longer [s].
  double extra_time{0.0};
  std::size_t hops_simulated{0};  ///< planned hops flown (recoveries not counted)
  std::size_t recovery_hops{0};
  /// Hops back to a planned site after a landing more than the site tolerance off it
  /// (SimulationOptions::correct_misses), their propellant [kg] (not in extra_propellant),
  /// and landings off by more than the tolerance that no correction hop could be solved for.
  std::size_t correction_hops{0};
  double correction_propellant{0.0};
  std::size_t corrections_failed{0};
  /// Hops of the plan flown on a profile re-solved before take-off
  /// (SimulationOptions::replan_misses), and hops that needed one but none was found better.
  std::size_t replanned_hops{0};
  std::size_t replans_failed{0};
  std::int64_t steps{0};     ///< accepted integrator steps
  std::int64_t segments{0};  ///< integrations between events (restarts)
  std::vector<SimulationSample> samples;
};

/// Check \p fail against \p plan; InputError naming \p option for a robot or hop that does
/// not exist.
void validateFailGrips(const planner::Plan& plan, const std::vector<FailGrip>& fail,
                       const std::string& option = "fail_grips");

/// Simulate \p plan. A plan made on a terrain is simulated with its sites' grips when
/// SimulationOptions::sites is given (and default_wall_spines grips otherwise); the relief
/// itself is not a contact surface of the simulation: robots land at their planned times where
/// their profiles take them. Throws InputError for bad options.
[[nodiscard]] SimulationResult simulateClimb(const planner::Plan& plan,
                                             const SimulationOptions& options = {});

/// The trajectory as CSV: t_s, then x,y,z of every robot, then of the centre; header row.
[[nodiscard]] std::string samplesCsv(const SimulationResult& sim);

}  // namespace cliffhop::simulation
