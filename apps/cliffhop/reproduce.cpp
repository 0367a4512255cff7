// `cliffhop reproduce`: the paper's results recomputed by the library's models (reproduce.hpp).

#include "reproduce.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "cliffhop/analysis/budget.hpp"
#include "cliffhop/analysis/montecarlo.hpp"
#include "cliffhop/analysis/tether_load_model.hpp"
#include "cliffhop/analysis/trade_study.hpp"
#include "cliffhop/cliffhop.hpp"
#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/dynamics/body.hpp"
#include "cliffhop/dynamics/gravity.hpp"
#include "cliffhop/formation/formation_tethers.hpp"
#include "cliffhop/formation/tether_network.hpp"
#include "cliffhop/formation/tether_statics.hpp"
#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/hop/hop_replay.hpp"
#include "cliffhop/hop/vertical_reach.hpp"
#include "cliffhop/planner/exact_hop.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/simulation/climb_simulation.hpp"
#include "cliffhop/terrain/microspine_model.hpp"
#include "cliffhop/terrain/wm_surface.hpp"

namespace cliffhop::app {
namespace {

using Json = nlohmann::ordered_json;

// ---- The paper's values (inputs of the comparison, not results) ------------------------------
constexpr double kPaperHopRise = 1.27;         // m, Sec. III-B and V
constexpr double kPaperHopTime = 1.5;          // s
constexpr double kPaperHopPropellant = 0.005;  // kg
constexpr double kPaperRoundTime = 6.0;        // s, "four successive hops ... approximately 6 s"
constexpr double kPaperClimb = 254.0;          // m, Sec. V
constexpr double kPaperClimbTime = 1200.0;     // s
constexpr double kPaperThetaMinLow = 81.0;     // deg, mu = 0.25
constexpr double kPaperThetaMinHigh = 86.5;    // deg, mu = 0.15
constexpr double kPaperSpineLoadLow = 1.0;     // N, per spine, Sec. IV
constexpr double kPaperSpineLoadHigh = 2.0;    // N
constexpr double kPaperSpineLoadMean = 1.5;    // N, eq. 8
constexpr int kPaperBestOneAtATime = 4;        // Fig. 14
constexpr int kPaperBestTwoAtOnce = 6;         // Fig. 15
constexpr double kGaitRounds = 4.0;            // rounds of the gait in Figs. 9-11
constexpr double kWallSpines = 30.0;           // engaged spines per grip on the flat wall
// The spine capacities over which the trade study's optimum is traced [N], and the step.
constexpr double kCapacitySweepFrom = 0.8;
constexpr double kCapacitySweepTo = 2.0;
constexpr double kCapacitySweepStep = 0.01;

struct PaperCritical {
  int robots;
  int failing;
  int spines;
};
constexpr PaperCritical kPaperCritical[] = {{2, 1, 14}, {6, 1, 8}, {6, 2, 11}, {3, 2, 22}};

// ---- Small helpers ----------------------------------------------------------------------------

Json num(double x) { return std::isfinite(x) ? Json(x) : Json(); }

std::string fmt(double x, int digits = 4) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return formatNumber(x, digits);
}

std::string signedFmt(double x, int digits) { return (x >= 0.0 ? "+" : "") + fmt(x, digits); }

/// "+0.0004 g (+0.008 %)": ours - paper, in the unit and as a percentage of the paper's.
std::string difference(double paper, double ours, const std::string& unit, int digits = 3) {
  const double d = ours - paper;
  std::string s = signedFmt(d, digits) + (unit.empty() ? "" : " " + unit);
  if (paper != 0.0) s += " (" + signedFmt(100.0 * d / paper, 3) + " %)";
  return s;
}

/// A figure's header: its id, label, one-line title, what the paper shows and how we compute it.
Figure figure(std::string id, std::string label, std::string title, std::string paper,
              std::string method) {
  Figure f;
  f.id = std::move(id);
  f.label = std::move(label);
  f.title = std::move(title);
  f.paper = std::move(paper);
  f.method = std::move(method);
  return f;
}

Dataset dataset(std::string name, std::string file, std::vector<std::string> columns) {
  Dataset d;
  d.name = std::move(name);
  d.file = std::move(file);
  d.columns = std::move(columns);
  return d;
}

/// The paper's gait planned to \p goal_height on the paper's flat wall, each grip holding
/// kWallSpines engaged spines (as `cliffhop plan` does).
planner::Plan planGait(const planner::Scenario& s, double goal_height) {
  ClimbPlanner planner(s, Terrain::flatWall(kWallSpines));
  PlanRequest request;
  request.planner = PlannerKind::fixed_gait;
  request.goal_height_m = goal_height;
  request.hop_rise_m = kPaperHopRise;
  const PlanResult r = planner.plan(request);
  if (!r.solved()) throw std::runtime_error("the paper's gait could not be planned: " + r.reason);
  return r.plan;
}

simulation::SimulationResult simulate(const planner::Plan& plan,
                                      std::vector<simulation::FailGrip> fails,
                                      double sample_interval = 0.05) {
  simulation::SimulationOptions so;
  so.fail_grips = std::move(fails);
  so.sample_interval = sample_interval;
  so.default_wall_spines = kWallSpines;
  return simulation::simulateClimb(plan, so);
}

std::string robotName(std::size_t k) { return "robot " + std::to_string(k + 1); }

/// The sample of \p sim nearest \p t.
const simulation::SimulationSample& sampleAt(const simulation::SimulationResult& sim, double t) {
  const auto it =
      std::lower_bound(sim.samples.begin(), sim.samples.end(), t,
                       [](const simulation::SimulationSample& s, double v) { return s.t < v; });
  if (it == sim.samples.end()) return sim.samples.back();
  if (it != sim.samples.begin() && std::abs(std::prev(it)->t - t) < std::abs(it->t - t)) {
    return *std::prev(it);
  }
  return *it;
}

// ---- The steps --------------------------------------------------------------------------------

class Reproducer {
 public:
  Reproducer(const planner::Scenario& s, const ReproduceOptions& o) : s_(s), o_(o) {
    trials_ = o.trials > 0 ? o.trials : (o.quick ? 2000 : 100000);
  }

  Reproduction run() {
    const std::vector<std::string> steps = reproductionSteps(o_.quick);
    const int total = static_cast<int>(steps.size());
    int step = 0;
    auto next = [&]() {
      if (o_.progress) {
        o_.progress(static_cast<double>(step) / static_cast<double>(total),
                    steps[static_cast<std::size_t>(step)]);
      }
      ++step;
    };
    next();
    fig03();
    next();
    fig04();
    next();
    eq02();
    next();
    eq0304();
    next();
    fig08();
    next();
    fig09();
    next();
    fig10();
    next();
    fig11();
    next();
    monteCarlo(1);
    next();
    monteCarlo(2);
    next();
    tradeStudy(1);
    next();
    tradeStudy(2);
    next();
    budget();
    if (!o_.quick) {
      next();
      wholeClimb();
    }
    finishBudget();
    out_.meta["scenario"] = s_.name;
    out_.meta["body"] = s_.body.name;
    out_.meta["robots"] = s_.formation.robots;
    out_.meta["quick"] = o_.quick;
    out_.meta["seed"] = o_.seed;
    out_.meta["monte_carlo_trials"] = trials_;
    return std::move(out_);
  }

 private:
  void add(Comparison c) { out_.table.push_back(std::move(c)); }

  /// The body's name for people: "Mars".
  [[nodiscard]] std::string bodyName() const {
    std::string n = s_.body.name;
    if (!n.empty()) n[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(n[0])));
    return n;
  }

  hop::HopRequest wallHop(double rise) const {
    const double r = s_.robot.radius();
    return planner::scenarioHop(s_, Eigen::Vector3d(0.0, r, 0.0), Eigen::Vector3d(0.0, r, rise));
  }

  hop::HopRequest groundHop(double across) const {
    hop::HopRequest req = wallHop(0.0);
    const double r = s_.robot.radius();
    req.start_W = Eigen::Vector3d(0.0, 0.0, r);
    req.target_W = Eigen::Vector3d(across, 0.0, r);
    req.terrain = SignedDistance{[](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
      if (grad) *grad = Eigen::Vector3d::UnitZ();
      return p.z();
    }};
    return req;
  }

  // Fig. 3: a hop on level ground (top) and up the wall (bottom), each optimised by Ipopt and
  // replayed in 6-DOF with the PD attitude loop.
  void fig03() {
    const hop::HopRequest wall = wallHop(kPaperHopRise);
    const hop::HopSolution w = hop::optimizeHop(wall);
    if (w.status != hop::HopStatus::kOptimal) {
      throw std::runtime_error("the paper's wall hop could not be optimised: " + w.reason);
    }
    const hop::HopReplay wr = hop::replayHop(w, wall);
    const auto closed =
        hop::burnCoastForRise(wall.takeoffMass(), s_.robot.thruster.thrust_max,
                              s_.robot.thruster.isp, s_.body.surface_gravity, kPaperHopRise);

    // The paper gives no length for the level-ground hop: ours is the farthest one on the wall
    // hop's propellant (bisection on the optimised least-propellant distance).
    double lo = 0.2, hi = 6.0;
    hop::HopSolution g;
    for (int i = 0; i < 14; ++i) {
      const double mid = 0.5 * (lo + hi);
      const hop::HopSolution t = hop::optimizeHop(groundHop(mid));
      if (t.status == hop::HopStatus::kOptimal && t.propellant <= w.propellant) {
        lo = mid;
        g = t;
      } else {
        hi = mid;
      }
    }
    if (g.status != hop::HopStatus::kOptimal) g = hop::optimizeHop(groundHop(lo));
    const hop::HopRequest ground = groundHop(lo);
    const hop::HopReplay gr = hop::replayHop(g, ground);

    Figure f = figure(
        "fig03", "Fig. 3",
        "A rocket hop on level ground (top) and up a vertical wall (bottom), " + bodyName(),
        "Trajectories of the robot's ballistic hop on a horizontal plane and up a vertical wall "
        "on Mars (g = 3.71 m/s^2): 1.27 m up the wall in 1.5 s on 5 g of propellant.",
        "hop::optimizeHop (Ipopt collocation, least propellant) from rest to the target, "
        "then hop::replayHop: the profile flown in the 6-DOF model with the PD attitude "
        "loop of eq. 1 through the reaction wheels. The ground hop's length is the farthest "
        "one on the wall hop's propellant (bisection).");
    Dataset d = dataset("trajectory", "fig03.csv",
                        {"hop", "source", "t_s", "x_m", "y_m", "z_m", "thrust_n", "mass_kg"});
    auto addNodes = [&](const std::string& hop, const hop::HopSolution& sol) {
      for (const auto& n : sol.nodes) {
        d.rows.push_back(Json::array(
            {hop, "optimised", n.t, n.p_W.x(), n.p_W.y(), n.p_W.z(), n.thrust_W.norm(), n.mass}));
      }
    };
    auto addReplay = [&](const std::string& hop, const hop::HopReplay& rep) {
      for (const auto& smp : rep.samples) {
        const auto& x = smp.state;
        d.rows.push_back(Json::array({hop, "6-DOF replay", smp.t, x.p_W.x(), x.p_W.y(), x.p_W.z(),
                                      smp.thrust_W.norm(), x.mass}));
      }
    };
    addNodes("ground", g);
    addReplay("ground", gr);
    addNodes("wall", w);
    addReplay("wall", wr);
    f.data.push_back(std::move(d));
    f.extra["wall"] = {{"rise_m", kPaperHopRise},
                       {"propellant_kg", w.propellant},
                       {"flight_time_s", w.flight_time},
                       {"burn_time_s", w.burn_time},
                       {"landing_error_m", wr.landing_error}};
    f.extra["ground"] = {{"distance_m", lo},
                         {"propellant_kg", g.propellant},
                         {"flight_time_s", g.flight_time},
                         {"landing_error_m", gr.landing_error},
                         {"max_pointing_error_deg", gr.max_pointing_error_deg}};
    f.findings = "Up the wall: " + fmt(kPaperHopRise, 3) + " m in " + fmt(w.flight_time, 4) +
                 " s on " + fmt(w.propellant * 1000.0, 5) + " g (burn " + fmt(w.burn_time, 4) +
                 " s), the 6-DOF replay landing " + fmt(wr.landing_error * 1000.0, 3) +
                 " mm off. On level ground the same propellant carries the robot " + fmt(lo, 3) +
                 " m in " + fmt(g.flight_time, 4) + " s; its replay lands " +
                 fmt(gr.landing_error * 100.0, 3) +
                 " cm off: the optimum tilts the thrust from the start, and the wheels turn the "
                 "body after the command (pointing error up to " +
                 fmt(gr.max_pointing_error_deg, 3) + " deg).";
    out_.figures.push_back(std::move(f));

    add({"Fig. 3", "One hop up the wall on " + bodyName() + ": propellant for 1.27 m",
         fmt(kPaperHopPropellant * 1000.0, 3) + " g", fmt(w.propellant * 1000.0, 5) + " g",
         difference(kPaperHopPropellant * 1000.0, w.propellant * 1000.0, "g"),
         "The paper gives no thrust or Isp, only this hop; our thruster (" +
             fmt(s_.robot.thruster.thrust_max, 4) + " N, " + fmt(s_.robot.thruster.isp, 4) +
             " s) is calibrated so that a vertical full-thrust burn and a coast meet 1.27 m, "
             "1.5 s and 5 g together (docs/physics.md). Ipopt's optimum is the closed-form "
             "burn-coast" +
             (closed ? " (" + fmt(closed->propellant * 1000.0, 5) + " g)" : std::string()) +
             " within the solver's tolerance."});
    add({"Fig. 3", "One hop up the wall on " + bodyName() + ": flight time",
         fmt(kPaperHopTime, 3) + " s", fmt(w.flight_time, 5) + " s",
         difference(kPaperHopTime, w.flight_time, "s"),
         "Same calibration; the hop arrives past its apex, falling at 1 mm/s (spines engage "
         "only under a downward drag)" +
             (closed ? ", " + fmt((w.flight_time - closed->flight_time) * 1000.0, 3) +
                           " ms after the closed-form burn-coast's apex (" +
                           fmt(closed->flight_time, 5) + " s)."
                     : std::string("."))});
    add({"Fig. 3", "Hop on level ground on the same propellant: distance", "not stated",
         fmt(lo, 4) + " m in " + fmt(g.flight_time, 4) + " s", "-",
         "The paper's Fig. 3 (top) has no scale in the text. Ours is the longest least-"
         "propellant ground hop on the wall hop's " +
             fmt(w.propellant * 1000.0, 4) + " g; its 6-DOF replay lands " +
             fmt(gr.landing_error * 100.0, 3) +
             " cm off because the attitude loop lags the tilted thrust (the paper's ground hop "
             "holds a constant attitude, Kd = 0)."});
  }

  // Fig. 4: one vertical full-thrust hop on 5 g on every known body.
  void fig04() {
    Figure f = figure(
        "fig04", "Fig. 4",
        "Height of one vertical hop on 5 g of propellant on Phobos, Ceres, the Moon and Mars",
        "Vertical distance travelled in a single 5 g hop on Phobos, Ceres, the Moon and Mars.",
        "hop::verticalReach: a full-thrust burn of 5 g straight up and a coast to the "
        "apex; uniform gravity on Mars, the Moon and Earth (closed form), inverse-square on "
        "Ceres and Phobos (integrated burn, energy for the coast), escape flagged.");
    Dataset d =
        dataset("reach", "fig04.csv",
                {"body", "surface_gravity_m_s2", "gravity_model", "lifts", "escapes", "rise_m",
                 "flight_time_s", "burn_time_s", "burnout_speed_m_s", "escape_speed_m_s"});
    double body_rise = std::numeric_limits<double>::quiet_NaN();
    std::string summary;
    std::string phobos;
    for (const auto& b : dynamics::knownBodies()) {
      const hop::VerticalReach r =
          hop::verticalReach(s_.robot, dynamics::GravityField::of(b), kPaperHopPropellant);
      const bool uniform = b.gravity_model == dynamics::GravityModel::kUniform;
      d.rows.push_back(Json::array(
          {b.name, b.surface_gravity, uniform ? "uniform" : "inverse-square", r.lifts, r.escapes,
           r.lifts ? num(r.rise) : Json(), r.lifts ? num(r.flight_time) : Json(), r.burn_time,
           r.burnout_speed, num(r.escape_speed)}));
      if (b.name == s_.body.name) body_rise = r.rise;
      if (!uniform && r.lifts && !r.escapes && b.name == "phobos") {
        const hop::VerticalReach flat = hop::verticalReach(
            s_.robot, dynamics::GravityField::uniform(b.surface_gravity), kPaperHopPropellant);
        phobos = " (uniform g would give " + fmt(flat.rise, 4) + " m, inverse-square gives " +
                 fmt(r.rise, 4) + " m)";
      }
      if (!summary.empty()) summary += ", ";
      summary += b.name + " " +
                 (!r.lifts    ? std::string("cannot lift")
                  : r.escapes ? std::string("escapes")
                              : fmt(r.rise, 4) + " m in " + fmt(r.flight_time, 4) + " s");
    }
    f.data.push_back(std::move(d));
    f.findings = "One 5 g hop: " + summary + ".";
    out_.figures.push_back(std::move(f));
    add({"Fig. 4", "One 5 g hop on " + bodyName() + ": height", fmt(kPaperHopRise, 3) + " m",
         fmt(body_rise, 5) + " m", difference(kPaperHopRise, body_rise, "m"),
         "The thruster is calibrated on this hop. The paper plots the other bodies without "
         "numbers; ours integrates Phobos and Ceres in inverse-square gravity, so a hop of "
         "kilometres on Phobos climbs higher than a uniform-g parabola would" +
             phobos + "."});
  }

  // Eq. 2: theta_min = theta_load + acot(mu).
  void eq02() {
    const auto& m = s_.microspines;
    Figure f =
        figure("eq02", "Eq. 2",
               "The smallest surface angle a spine holds on, theta_min = theta_load + acot(mu)",
               "theta_min ranges from 86.5 deg to 81 deg for friction 0.15 to 0.25 at the average "
               "loading angle of 5 deg (spines loaded at 3.5-8 deg).",
               "terrain::minimumSurfaceAngle over the friction interval, at the loading angles "
               "of the skin's interval and its nominal value.");
    Dataset d =
        dataset("theta_min", "eq02.csv", {"loading_angle_deg", "friction", "theta_min_deg"});
    const double loads[] = {m.loading_angle_deg.lo, m.loading_angle_nominal_deg,
                            m.loading_angle_deg.hi};
    for (double load : loads) {
      for (int i = 0; i <= 40; ++i) {
        const double mu = m.friction.lo + (m.friction.hi - m.friction.lo) * i / 40.0;
        d.rows.push_back(Json::array(
            {load, mu, terrain::minimumSurfaceAngle(load * kDegToRad, mu) / kDegToRad}));
      }
    }
    f.data.push_back(std::move(d));
    const double hi =
        terrain::minimumSurfaceAngle(m.loading_angle_nominal_deg * kDegToRad, m.friction.lo) /
        kDegToRad;
    const double lo =
        terrain::minimumSurfaceAngle(m.loading_angle_nominal_deg * kDegToRad, m.friction.hi) /
        kDegToRad;
    f.extra["paper_points"] =
        Json::array({{{"friction", 0.15}, {"theta_min_deg", kPaperThetaMinHigh}},
                     {{"friction", 0.25}, {"theta_min_deg", kPaperThetaMinLow}}});
    f.findings = "At theta_load = " + fmt(m.loading_angle_nominal_deg, 3) + " deg: " + fmt(hi, 4) +
                 " deg at mu = " + fmt(m.friction.lo, 3) + ", " + fmt(lo, 4) +
                 " deg at mu = " + fmt(m.friction.hi, 3) + ".";
    out_.figures.push_back(std::move(f));
    const std::string why =
        "The same equation; the paper rounds to a tenth of a degree (docs/microspines.md "
        "derives it from the friction cone of the contact).";
    add({"Eq. 2", "theta_min at mu = " + fmt(m.friction.lo, 3) + ", theta_load 5 deg",
         fmt(kPaperThetaMinHigh, 3) + " deg", fmt(hi, 5) + " deg",
         difference(kPaperThetaMinHigh, hi, "deg"), why});
    add({"Eq. 2", "theta_min at mu = " + fmt(m.friction.hi, 3) + ", theta_load 5 deg",
         fmt(kPaperThetaMinLow, 3) + " deg", fmt(lo, 5) + " deg",
         difference(kPaperThetaMinLow, lo, "deg"), why});
  }

  // Eqs. 3-4: the Hertz limit of one spine on an asperity, and its holding force.
  void eq0304() {
    const auto& m = s_.microspines;
    Figure f = figure(
        "eq03", "Eqs. 3-4",
        "The load one spine holds on an asperity: f_max of eq. 3 with R of eq. 4",
        "f_max = [(pi sigma_max/(1 - 2 mu))^3 / (2 E^2)] R^2 with 1/R = 1/r_s + 1/r_a: the "
        "largest load of a spine grows with the square of the contact's radius; 1-2 N per "
        "spine, 1.5 N on average (eq. 8).",
        "terrain::effectiveRadius (eq. 4) and terrain::hertzMaxLoad (eq. 3 in its Hertz form, "
        "with Poisson's ratio for the paper's '1 - 2 mu', shared/docs/paper-notes.md), and "
        "terrain::spineHoldingForce (the Hertz limit capped at the skin's 2 N) for tips of "
        "the skin's 12-25 um on asperities of 10 um to 1 mm.");
    Dataset d = dataset(
        "spine_load", "eq03-04.csv",
        {"tip_radius_m", "asperity_radius_m", "effective_radius_m", "f_max_n", "holding_force_n"});
    const double tips[] = {m.tip_radius.lo, 0.5 * (m.tip_radius.lo + m.tip_radius.hi),
                           m.tip_radius.hi};
    for (double rs : tips) {
      for (int i = 0; i <= 40; ++i) {
        const double ra = 10e-6 * std::pow(100.0, i / 40.0);  // 10 um .. 1 mm
        const double R = terrain::effectiveRadius(rs, ra);
        d.rows.push_back(Json::array({rs, ra, R, terrain::hertzMaxLoad(m.material, R),
                                      terrain::spineHoldingForce(m, rs, ra)}));
      }
    }
    f.data.push_back(std::move(d));
    // The range over the skin's tips, from an asperity as sharp as the tip to a flat seat.
    const double f_lo = terrain::hertzMaxLoad(
        m.material, terrain::effectiveRadius(m.tip_radius.lo, m.tip_radius.lo));
    const double f_hi = terrain::hertzMaxLoad(
        m.material,
        terrain::effectiveRadius(m.tip_radius.hi, std::numeric_limits<double>::infinity()));
    const double f10 = terrain::hertzMaxLoad(m.material, 10e-6);
    f.extra["paper_band_n"] = {kPaperSpineLoadLow, kPaperSpineLoadHigh};
    f.findings = "f_max spans " + fmt(f_lo, 3) + " N (a " + fmt(m.tip_radius.lo * 1e6, 3) +
                 " um tip on an asperity as sharp) to " + fmt(f_hi, 3) + " N (a " +
                 fmt(m.tip_radius.hi * 1e6, 3) + " um tip on a flat seat); " + fmt(f10, 3) +
                 " N at R = 10 um. The holding force is capped at " + fmt(m.capacity.hi, 3) +
                 " N (the spine's shaft and suspension).";
    out_.figures.push_back(std::move(f));
    add({"Eqs. 3-4", "Largest load of one spine, tips 12-25 um",
         fmt(kPaperSpineLoadLow, 2) + "-" + fmt(kPaperSpineLoadHigh, 2) + " N",
         fmt(f_lo, 3) + "-" + fmt(f_hi, 3) + " N (Hertz), held " +
             fmt(std::min(f_lo, m.capacity.hi), 3) + "-" + fmt(std::min(f_hi, m.capacity.hi), 3) +
             " N",
         "spans " + fmt(f_hi / f_lo, 3) + "x (the paper's " +
             fmt(kPaperSpineLoadHigh / kPaperSpineLoadLow, 3) + "x)",
         "Eq. 3 as printed mixes friction into Poisson's term and leaves E undefined; in its "
         "Hertz form (sigma_max 2.2 GPa, nu 0.28, E* 43 GPa) it grows as R^2, so the 12-25 um "
         "tips on asperities from their own size to flat span more than the paper's 1-2 N. We "
         "cap a spine at 2 N (its shaft, not the contact) and do not raise weak contacts to 1 N "
         "(docs/microspines.md)."});
  }

  // Fig. 8: a section of the W-M rock at the spines' scale, and a grip rated on it.
  void fig08() {
    terrain::WmParams wp;
    wp.seed = static_cast<int>(o_.seed % 2147483647U);
    const terrain::WmSurface surf(wp);
    Figure f = figure(
        "fig08", "Fig. 8",
        "A section of the rock wall at the micrometre scale (Weierstrass-Mandelbrot)",
        "Terrain of the vertical wall in um scale: a multivariate W-M fractal surface (eqs. 6-7), "
        "on which microspines of 12-25 um tips engage asperities.",
        "terrain::WmSurface (eqs. 6-7 with the notes' corrections: D_s = 2.5, G = 2 um, "
        "L = 10 mm, gamma = 1.5, M = 10, L_s = 2 um) sampled on a 256 um square and along one "
        "drag line down the wall; terrain::rateGrip drags the skin's spines over a 20 mm patch "
        "(eqs. 2-4) and rates the grip.");
    constexpr int kCells = 64;
    constexpr double kSide = 256e-6;
    Dataset grid = dataset("surface", "fig08.csv", {"x_m", "z_m", "height_m"});
    for (int i = 0; i < kCells; ++i) {
      for (int j = 0; j < kCells; ++j) {
        const double u = kSide * (i + 0.5) / kCells;
        const double v = kSide * (j + 0.5) / kCells;
        grid.rows.push_back(Json::array({u, v, surf.height(u, v)}));
      }
    }
    f.data.push_back(std::move(grid));
    f.extra["cell_m"] = kSide / kCells;
    Dataset prof = dataset("profile", "fig08_profile.csv", {"s_m", "height_m", "slope_angle_deg"});
    constexpr std::size_t kProfile = 1024;
    const auto samples = surf.profileWithDerivatives({0.0, 0.0}, -0.5 * kPi, 0.5e-6, kProfile);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      prof.rows.push_back(Json::array({0.5e-6 * static_cast<double>(i), samples[i].z,
                                       std::atan(std::abs(samples[i].dz)) / kDegToRad}));
    }
    f.data.push_back(std::move(prof));

    terrain::RatingOptions ro;
    ro.seed = o_.seed;
    if (o_.quick) {
      ro.simulated_spines = 40;
      ro.resamples = 200;
    }
    const terrain::GripRating g = terrain::rateGrip(surf, s_.microspines, {0.0, 0.0}, ro);
    // The same skin on a smoother rock (half the roughness G): how engagement depends on it.
    terrain::WmParams smooth_params = wp;
    smooth_params.roughness = 0.5 * wp.roughness;
    const terrain::GripRating smooth =
        terrain::rateGrip(terrain::WmSurface(smooth_params), s_.microspines, {0.0, 0.0}, ro);
    f.extra["rating_half_roughness"] = {{"roughness_m", smooth_params.roughness},
                                        {"engaged_fraction", smooth.engaged_fraction},
                                        {"engaged_mean", smooth.engaged_mean}};
    f.extra["rating"] = {{"spines", g.spines},
                         {"simulated", g.simulated},
                         {"engaged_fraction", g.engaged_fraction},
                         {"engaged_mean", g.engaged_mean},
                         {"spine_force_mean_n", g.spine_force_mean},
                         {"force_mean_n", g.force_mean},
                         {"force_p05_n", g.force_p05},
                         {"drag_distance_mean_m", g.drag_distance_mean}};
    double zmin = 0.0, zmax = 0.0;
    for (const auto& r : f.data[0].rows) {
      zmin = std::min(zmin, r[2].get<double>());
      zmax = std::max(zmax, r[2].get<double>());
    }
    f.findings = "Heights span " + fmt((zmax - zmin) * 1e6, 3) + " um over the 256 um square. Of " +
                 std::to_string(g.simulated) + " spines dragged up to 3 mm, " +
                 fmt(100.0 * g.engaged_fraction, 3) + " % engage: " + fmt(g.engaged_mean, 3) +
                 " of the skin's " + std::to_string(g.spines) + " per grip, holding " +
                 fmt(g.spine_force_mean, 3) + " N each on average; the grip holds " +
                 fmt(g.force_mean, 4) + " N (5th percentile " + fmt(g.force_p05, 4) + " N).";
    out_.figures.push_back(std::move(f));
    add({"Fig. 8 / eq. 8", "Mean holding force of one engaged spine",
         fmt(kPaperSpineLoadMean, 2) + " N (assumed)",
         fmt(g.spine_force_mean, 4) + " N (on the Fig. 8 rock)",
         difference(kPaperSpineLoadMean, g.spine_force_mean, "N"),
         "The paper assumes 1.5 N per engaged spine; ours comes out of the rock: the asperities "
         "the spines engage (eq. 2, tip access, shaft clearance) set R of eq. 4 and so eq. 3's "
         "load, capped at 2 N. Large tips engage fewer, stronger asperities, so engaged spines "
         "average more than 1.5 N."});
    add({"Fig. 8", "Spines that engage per grip", "an input (Figs. 12-13 sweep 1-40)",
         fmt(g.engaged_mean, 3) + " of " + std::to_string(g.spines) + " (" +
             fmt(100.0 * g.engaged_fraction, 3) + " %)",
         "-",
         "The paper does not model engagement; ours drags every spine of the skin over the W-M "
         "rock (Asbeck et al.'s rules, docs/microspines.md). The count falls steeply on "
         "smoother rock: at G = " +
             fmt(smooth_params.roughness * 1e6, 3) + " um instead of " +
             fmt(wp.roughness * 1e6, 3) + " um, " + fmt(100.0 * smooth.engaged_fraction, 3) +
             " % engage (" + fmt(smooth.engaged_mean, 3) + " a grip)."});
  }

  // Figs. 9-11 share the paper's gait, planned for four rounds.
  const planner::Plan& gaitPlan() {
    if (!plan_) plan_ = std::make_unique<planner::Plan>(planGait(s_, kGaitRounds * kPaperHopRise));
    return *plan_;
  }

  // Fig. 9: the climbing sequence with robot 4 failing to grip, as snapshots.
  void fig09() {
    const planner::Plan& plan = gaitPlan();
    const simulation::SimulationResult sim = simulate(plan, {{4, 1}});
    if (sim.failed_grips.empty() || sim.samples.empty()) {
      throw std::runtime_error("the simulated slip of Fig. 9 did not happen");
    }
    const simulation::FailedGripEvent& slip = sim.failed_grips.front();
    // Snapshot times: the start, each of the first round's hops gripping, robot 4's slip, its
    // lowest point, its hop back and its grip.
    std::vector<std::pair<std::string, double>> shots;
    shots.emplace_back("(a) all four gripping", 0.0);
    const char* names[] = {"(b) robot 1 has hopped", "(c) robot 2 has hopped",
                           "(d) robot 3 has hopped"};
    for (std::size_t k = 0; k < 3 && k < plan.hops.size(); ++k) {
      shots.emplace_back(names[k], plan.hops[k].start_time + plan.hops[k].duration);
    }
    shots.emplace_back("(e) robot 4 lands and slips", slip.time);
    double t_low = slip.time;
    double z_low = std::numeric_limits<double>::infinity();
    for (const auto& smp : sim.samples) {
      if (smp.t < slip.time || smp.t > slip.recovery_start) continue;
      if (smp.robots[3].z() < z_low) {
        z_low = smp.robots[3].z();
        t_low = smp.t;
      }
    }
    shots.emplace_back("(f) robot 4 caught by the tethers", t_low);
    shots.emplace_back("(g) robot 4 at rest, hops back", slip.recovery_start);
    shots.emplace_back("(h) robot 4 grips again", slip.recovered_time);

    const formation::TetherNetwork net(plan.scenario.tethers, plan.start_W);
    formation::FormationTethers ft(net);
    Figure f = figure(
        "fig09", "Fig. 9",
        "The climbing sequence: each robot hops in turn; robot 4 fails to grip and is held",
        "A 3-D dynamics simulation of 4 robots: (a) all gripping; (b)-(e) robots 1-4 hop a "
        "distance d in turn and grip again; (f) robot 4 hops, fails to grip and slips, and the "
        "3 anchored robots hold it up.",
        "planner::planFixedGait (the paper's gait, 1.27 m hops, every stance checked, every hop "
        "by Ipopt) on the flat wall, 30 engaged spines a grip; simulation::simulateClimb with "
        "robot 4 failing its first grip; the hub of the tethers from "
        "formation::FormationTethers at each snapshot.");
    Dataset pos =
        dataset("positions", "fig09.csv", {"snapshot", "t_s", "node", "x_m", "y_m", "z_m"});
    Dataset teth =
        dataset("tethers", "fig09_tethers.csv",
                {"snapshot", "t_s", "tether", "x1_m", "z1_m", "x2_m", "z2_m", "tension_n"});
    const std::vector<Eigen::Vector3d> zero(plan.start_W.size(), Eigen::Vector3d::Zero());
    for (const auto& [label, t] : shots) {
      const simulation::SimulationSample& smp = sampleAt(sim, t);
      const formation::FormationTetherState& st = ft.evaluate(smp.robots, zero);
      for (std::size_t k = 0; k < smp.robots.size(); ++k) {
        const auto& p = smp.robots[k];
        pos.rows.push_back(Json::array({label, smp.t, robotName(k), p.x(), p.y(), p.z()}));
      }
      if (net.hasHub()) {
        pos.rows.push_back(Json::array({label, smp.t, "hub", st.hub.x(), st.hub.y(), st.hub.z()}));
      }
      std::size_t e = 0;
      for (const auto& edge : net.edges()) {
        auto node = [&](int i) {
          return i == 0 ? st.hub : smp.robots[static_cast<std::size_t>(i - 1)];
        };
        const Eigen::Vector3d a = node(edge[0]);
        const Eigen::Vector3d b = node(edge[1]);
        teth.rows.push_back(Json::array(
            {label, smp.t, static_cast<int>(e + 1), a.x(), a.z(), b.x(), b.z(), st.tension[e]}));
        ++e;
      }
    }
    f.data.push_back(std::move(pos));
    f.data.push_back(std::move(teth));
    f.extra["robot_radius_m"] = plan.scenario.robot.radius();
    f.findings = "Robot 4 slips at " + fmt(slip.time, 4) + " s, falls to " + fmt(slip.lowest_z, 3) +
                 " m and hangs " + fmt(slip.drop, 3) +
                 " m below its site; the three anchors hold "
                 "it (peak anchor load " +
                 fmt(sim.peak_anchor_load, 3) + " N of " + fmt(sim.grip_capacity, 3) +
                 " N). It hops back at " + fmt(slip.recovery_start, 4) + " s on " +
                 fmt(slip.recovery_propellant * 1000.0, 3) + " g and grips at " +
                 fmt(slip.recovered_time, 4) + " s; the climb " +
                 (sim.succeeded ? "goes on and succeeds" : "fails: " + sim.message) + ".";
    out_.figures.push_back(std::move(f));
    add({"Fig. 9(f)", "Robot 4 fails to grip: does the formation hold it?", "yes",
         std::string(slip.recovered && sim.succeeded ? "yes" : "no") + ", hung " +
             fmt(slip.drop, 3) + " m below its site, min anchor margin " +
             fmt(sim.min_anchor_margin, 3),
         slip.recovered && sim.succeeded ? "agrees" : "differs",
         "The paper shows the catch; ours simulates it: the robot falls under gravity until "
         "its tether to the hub goes taut, the snatch loads the three anchors (" +
             fmt(sim.peak_anchor_load, 3) + " N peak against " + fmt(sim.grip_capacity, 3) +
             " N of a 30-spine grip), it swings to rest and hops back (Ipopt from where it "
             "hangs). The paper does not say what its robot does after the slip."});
  }

  // Fig. 10: the same climb without a slip: every robot's position and the centre over time.
  void fig10() {
    const planner::Plan& plan = gaitPlan();
    const simulation::SimulationResult sim = simulate(plan, {});
    Figure f = figure(
        "fig10", "Fig. 10", "Position of each robot and of the formation's centre during the climb",
        "Position of each robot and of the instantaneous centre over time; robots 1-4 start at "
        "(1.5, 0, 1.5), (1.5, 0, 0), (0, 0, 1.5) and (0, 0, 0) m and hop one at a time.",
        "simulation::simulateClimb of the plan of Fig. 9 without a failure (samples every "
        "0.05 s).");
    Dataset d = dataset("positions", "fig10.csv", {"t_s", "node", "x_m", "y_m", "z_m"});
    for (const auto& smp : sim.samples) {
      for (std::size_t k = 0; k < smp.robots.size(); ++k) {
        const auto& p = smp.robots[k];
        d.rows.push_back(Json::array({smp.t, robotName(k), p.x(), p.y(), p.z()}));
      }
      d.rows.push_back(
          Json::array({smp.t, "centre", smp.centre.x(), smp.centre.y(), smp.centre.z()}));
    }
    f.data.push_back(std::move(d));
    const double round_time = plan.hops.size() >= 4
                                  ? plan.hops[3].start_time + plan.hops[3].duration
                                  : std::numeric_limits<double>::quiet_NaN();
    f.findings = std::string(sim.succeeded ? "The climb succeeds: " : "The climb fails: ") +
                 fmt(sim.height, 4) + " m (planned " + fmt(sim.planned_height, 4) + ") in " +
                 fmt(sim.time, 4) + " s, " + std::to_string(sim.hops_simulated) +
                 " hops, landing within " + fmt(sim.landing_error_worst * 1000.0, 3) +
                 " mm; the first round of four hops takes " + fmt(round_time, 4) + " s.";
    out_.figures.push_back(std::move(f));
    std::string starts;
    for (const auto& p : s_.formation.positions) {
      if (!starts.empty()) starts += ", ";
      starts += "(" + fmt(p.x(), 3) + ", " + fmt(p.y(), 3) + ", " + fmt(p.z(), 3) + ")";
    }
    add({"Fig. 10", "Initial positions of robots 1-4 [m]",
         "(1.5, 0, 1.5), (1.5, 0, 0), (0, 0, 1.5), (0, 0, 0)", starts,
         starts == "(1.5, 0, 1.5), (1.5, 0, 0), (0, 0, 1.5), (0, 0, 0)" ? "none" : "differs",
         "The scenario's default formation is the paper's square of side 1.5 m (the robots' "
         "centres sit one radius out of the wall in the simulation)."});
    add({"Fig. 10 / Sec. V", "Four successive hops climb 1.27 m in",
         "about " + fmt(kPaperRoundTime, 2) + " s", fmt(round_time, 4) + " s",
         difference(kPaperRoundTime, round_time, "s"),
         "Four hops of " + fmt(round_time / 4.0, 5) +
             " s on average, one robot after the other, as the paper says (each arrives just "
             "past its apex, Fig. 3); later rounds are quicker as the robots burn propellant."});
  }

  // Fig. 11: z of each robot and the centre when robot 1 fails its 2nd hop (the text), on the
  // default tethers and on the softer ones of docs/simulation.md.
  void fig11() {
    planner::Scenario soft = s_;
    soft.name = "soft-tethers";
    soft.tethers.rest_length = 1.5;
    soft.tethers.stiffness = 30.0;
    soft.tethers.max_length = 3.0;
    soft.resolve();
    struct Case {
      std::string label;
      const planner::Plan* plan;
    };
    const planner::Plan soft_plan = planGait(soft, kGaitRounds * kPaperHopRise);
    const std::string def_label = "default tethers (" + fmt(s_.tethers.stiffness, 3) + " N/m, " +
                                  fmt(s_.tethers.rest_length, 3) + " m)";
    const std::string soft_label = "soft tethers (" + fmt(soft.tethers.stiffness, 3) + " N/m, " +
                                   fmt(soft.tethers.rest_length, 3) + " m)";
    const Case cases[] = {{def_label, &gaitPlan()}, {soft_label, &soft_plan}};
    Figure f = figure(
        "fig11", "Fig. 11", "Height of each robot when robot 1 fails to grip after its second hop",
        "The z-coordinate of each robot and of the instantaneous centre when robot 1 fails to "
        "grip after its second hop (the caption says robot 4): it slips, the other 3 hold it, "
        "and it hops again to the desired height.",
        "simulation::simulateClimb of the paper's gait (four rounds) with robot 1 failing its 2nd "
        "grip, on the scenario's tethers and on the softer, longer ones of docs/simulation.md "
        "(re-planned: the stances depend on the tethers).");
    Dataset d = dataset("heights", "fig11.csv", {"tethers", "t_s", "node", "z_m"});
    Json outcomes = Json::array();
    std::string findings;
    for (const Case& c : cases) {
      const simulation::SimulationResult sim = simulate(*c.plan, {{1, 2}});
      for (const auto& smp : sim.samples) {
        for (std::size_t k = 0; k < smp.robots.size(); ++k) {
          d.rows.push_back(Json::array({c.label, smp.t, robotName(k), smp.robots[k].z()}));
        }
        d.rows.push_back(Json::array({c.label, smp.t, "centre", smp.centre.z()}));
      }
      const simulation::FailedGripEvent* slip =
          sim.failed_grips.empty() ? nullptr : &sim.failed_grips.front();
      // How far it fell: from the site of its 2nd hop to its lowest point.
      double fall = std::numeric_limits<double>::quiet_NaN();
      int count = 0;
      for (const auto& h : c.plan->hops) {
        if (h.robot == 1 && ++count == 2) {
          if (slip) fall = h.to_W.z() - slip->lowest_z;
          break;
        }
      }
      std::string what = c.label + ": ";
      if (slip) {
        what += "robot 1 slips at " + fmt(slip->time, 4) + " s and falls to " +
                fmt(slip->lowest_z, 3) + " m; ";
      }
      if (!sim.let_go.empty()) {
        what += "the snatch reaches the grips' " + fmt(sim.grip_capacity, 3) + " N and robot " +
                std::to_string(sim.let_go.front()) + "'s anchor lets go at " +
                fmt(sim.let_go_times.front(), 4) + " s; ";
      }
      if (sim.let_go.empty()) {
        what += "the anchors hold (peak load " + fmt(sim.peak_anchor_load, 3) + " of " +
                fmt(sim.grip_capacity, 3) + " N); ";
      }
      what += sim.succeeded ? "the climb recovers and succeeds (" + fmt(sim.extra_time, 3) +
                                  " s and " + fmt(sim.extra_propellant * 1000.0, 3) + " g extra)"
                            : "the climb fails (" + sim.message + ")";
      findings += (findings.empty() ? "" : " ") + what + ".";
      outcomes.push_back({{"tethers", c.label},
                          {"succeeded", sim.succeeded},
                          {"let_go", sim.let_go},
                          {"peak_anchor_load_n", sim.peak_anchor_load},
                          {"extra_time_s", sim.extra_time}});
      // The row says what the simulation found: held by all three, held after an anchor let
      // go, or lost.
      const std::string fell = slip ? fmt(fall, 3) + " m" : std::string("-");
      const std::string peak = " (peak " + fmt(sim.peak_anchor_load, 3) + " N)";
      const std::string grip =
          fmt(sim.grip_capacity, 3) + " N that a " + fmt(kWallSpines, 3) + "-spine grip holds";
      const std::string no_snatch =
          " The paper's static model (eq. 9) has no snatch load; its tether constants are not "
          "given.";
      std::string ours, diff, why;
      if (sim.succeeded && sim.let_go.empty()) {
        ours = "held, recovers (+" + fmt(sim.extra_time, 3) + " s)";
        diff = "agrees";
        why = "With these tethers the top robot falls " + fell;
        why += " before it is caught, and the snatch stays within the ";
        why += grip;
        why += peak;
        why += ".";
      } else if (!sim.let_go.empty()) {
        const std::string who = "robot " + std::to_string(sim.let_go.front()) + "'s anchor";
        ours = sim.succeeded ? "recovers (+" + fmt(sim.extra_time, 3) + " s), but " : "not held: ";
        ours += who;
        ours += " lets go";
        diff = "differs";
        why =
            "A top robot falling from its second hop drops past the others; with these "
            "tethers the snatch reaches the ";
        why += grip;
        why += peak;
        why += " and tears ";
        why += who;
        why += " off at " + fmt(sim.let_go_times.front(), 4) + " s";
        why += sim.succeeded ? "; the anchors left hold, and the climb recovers and succeeds " +
                                   fmt(sim.extra_time, 3) + " s late."
                             : "; the climb fails (" + sim.message + ").";
        why += no_snatch;
      } else {
        ours = "not held: " + sim.message;
        diff = "differs";
        why = "The climb fails without an anchor letting go." + no_snatch;
      }
      add({"Fig. 11", "Robot 1 fails its 2nd grip, " + c.label, "held, recovers", ours, diff, why});
    }
    f.data.push_back(std::move(d));
    f.extra["outcomes"] = outcomes;
    f.findings = findings;
    out_.figures.push_back(std::move(f));
  }

  // Figs. 12-13: P(formation falls) against engaged spines, k robots failing.
  void monteCarlo(int failing) {
    analysis::MonteCarloOptions mc = analysis::monteCarloOptionsFor(s_);
    mc.robots = {2, 3, 4, 5, 6};
    mc.failing = {failing};
    mc.spines = {};
    mc.trials = trials_;
    mc.seed = o_.seed;
    mc.threads = o_.threads;
    const auto shared = analysis::makeLoadModel("shared", s_);
    const auto tethered = analysis::makeTetherLoadModel("tethered", s_);
    const analysis::MonteCarloResult rs = analysis::runMonteCarlo(mc, *shared);
    const analysis::MonteCarloResult rt = analysis::runMonteCarlo(mc, *tethered);
    // The snatch of the catch needs many more spines: the dynamic model over 1-80 (not with
    // --quick: its catches take longer).
    std::optional<analysis::MonteCarloResult> rd;
    if (!o_.quick) {
      analysis::MonteCarloOptions md = mc;
      md.spines.clear();
      for (int k = 1; k <= 80; ++k) md.spines.push_back(k);
      const auto dynamic = analysis::makeTetherLoadModel("dynamic", s_);
      rd = analysis::runMonteCarlo(md, *dynamic);
    }
    Figure f = figure(
        failing == 1 ? "fig12" : "fig13", failing == 1 ? "Fig. 12" : "Fig. 13",
        std::string("Probability that the formation falls when ") +
            (failing == 1 ? "one robot fails" : "two robots fail") +
            " to grip, against the spines each anchored robot engages",
        failing == 1 ? "P(failure) against engaged spines per robot when one robot fails to grip, "
                       "2-6 robots: at least 8 spines for 6 robots and 14 for 2."
                     : "P(failure) against engaged spines per robot when two robots fail to grip: "
                       "at least 11 spines for 6 robots and 22 for 3.",
        "analysis::runMonteCarlo over spine capacities uniform on 1-2 N, " +
            std::to_string(trials_) +
            " trials a row, with the paper's shared load model (the anchors share N m g), "
            "our tethered one (each anchor's load from the tether statics, with the "
            "cascade of anchors letting go) and, without --quick, our dynamic one (the peak "
            "loads of the tethers' catch of the fall, spines 1-80).");
    Dataset d = dataset("p_fail", f.id + ".csv",
                        {"model", "robots", "failing", "spines", "trials", "failures", "p_fail",
                         "ci_low", "ci_high"});
    Json critical = Json::array();
    for (const analysis::MonteCarloResult* r :
         std::initializer_list<const analysis::MonteCarloResult*>{&rs, &rt, rd ? &*rd : nullptr}) {
      if (r == nullptr) continue;
      for (const auto& row : r->rows) {
        d.rows.push_back(Json::array({r->model, row.robots, row.failing, row.spines, row.trials,
                                      row.failures, row.p_fail, row.ci_low, row.ci_high}));
      }
      for (const auto& c : r->critical) {
        critical.push_back({{"model", r->model},
                            {"robots", c.robots},
                            {"failing", c.failing},
                            {"spines", c.spines},
                            {"bracketed", c.bracketed}});
      }
    }
    f.data.push_back(std::move(d));
    f.extra["critical"] = critical;
    auto find = [](const analysis::MonteCarloResult& r, int robots) {
      for (const auto& c : r.critical) {
        if (c.robots == robots) return c.spines;
      }
      return -1;
    };
    std::string shared_list, tethered_list, dynamic_list;
    for (int n : mc.robots) {
      if (n <= failing) continue;
      shared_list += (shared_list.empty() ? "" : ", ") + std::to_string(n) + ": " +
                     std::to_string(find(rs, n));
      tethered_list += (tethered_list.empty() ? "" : ", ") + std::to_string(n) + ": " +
                       std::to_string(find(rt, n));
      if (rd) {
        dynamic_list += (dynamic_list.empty() ? "" : ", ") + std::to_string(n) + ": " +
                        std::to_string(find(*rd, n));
      }
    }
    f.findings =
        "Critical spines (largest S with P(fail) >= 0.5) by formation size, shared "
        "model: " +
        shared_list + "; tethered: " + tethered_list +
        (rd ? "; dynamic (the snatch of the catch): " + dynamic_list : std::string()) + ".";
    out_.figures.push_back(std::move(f));
    for (const PaperCritical& p : kPaperCritical) {
      if (p.failing != failing) continue;
      const int ours = find(rs, p.robots);
      const int teth = find(rt, p.robots);
      const std::string dyn =
          rd ? " The snatch of the catch (our dynamic model) raises it to " +
                   std::to_string(find(*rd, p.robots)) +
                   ": the paper's static model (eq. 9) leaves out the tethers' peak load."
             : std::string();
      add({failing == 1 ? "Fig. 12" : "Fig. 13",
           "Critical spines per robot, " + std::to_string(p.robots) + " robots, " +
               std::to_string(p.failing) + " failing",
           std::to_string(p.spines),
           std::to_string(ours) + " (tethered model: " + std::to_string(teth) + ")",
           ours == p.spines ? "0" : signedFmt(ours - p.spines, 3),
           std::string(ours == p.spines ? "Same model as the paper's: " : "The paper's model: ") +
               (p.robots - p.failing == 1
                    ? std::string("the one anchor holds")
                    : "the " + std::to_string(p.robots - p.failing) + " anchors share") +
               " the weight N m g = " + fmt(p.robots * s_.robot.mass * s_.body.surface_gravity, 4) +
               " N, spines uniform on 1-2 N; the count is where P(fail) crosses 0.5 (" +
               std::to_string(trials_) + " trials a row). " +
               (p.robots - p.failing == 1
                    ? "With one anchor the tether statics load it with the same weight, so our "
                      "tethered model gives " +
                          std::to_string(teth) + " too."
                    : "With each anchor's load from the tether statics the anchors nearest the "
                      "fallen robot carry more than their share, which raises it to " +
                          std::to_string(teth) + " (docs/formation-failure.md).") +
               dyn});
    }
  }

  // Figs. 14-15: the trade study's formula fitness against N.
  void tradeStudy(int hop_at_once) {
    analysis::TradeStudyOptions opts;
    opts.seed = o_.seed;
    opts.threads = o_.threads;
    const int robots[] = {2, 3, 4, 5, 6, 7, 8};
    const analysis::FormulaStudy st = analysis::runFormulaStudy(s_, opts, robots, hop_at_once);
    Figure f = figure(
        hop_at_once == 1 ? "fig14" : "fig15", hop_at_once == 1 ? "Fig. 14" : "Fig. 15",
        std::string("Fitness of the formation against its size, ") +
            (hop_at_once == 1 ? "one robot hopping at a time" : "two robots hopping at once"),
        hop_at_once == 1
            ? "Overall fitness (product of normalised spines, distance, time, area "
              "coverage and links, eqs. 10-14) against N when one robot hops at a time: "
              "the 4-robot system is the fittest, the 8-robot the least."
            : "The same when two robots hop at once: the 6-robot system is the fittest, "
              "the 2-robot the least.",
        "analysis::runFormulaStudy: eq. 10 rounded up to whole spines, eqs. 11-12 from "
        "analysis::fixedGaitBudget (the paper's count), eq. 13 with M = N + floor(N/2) - 2 "
        "overlaps of r = 1 m discs 1.5 m apart, eq. 14; min-max normalisation over the feasible "
        "systems, fitness the product (docs/trade-study.md).");
    Dataset d = dataset(
        "fitness", f.id + ".csv",
        {"robots", "feasible", "spines", "distance_m", "time_s", "area_m2", "links", "spines_norm",
         "distance_norm", "time_norm", "area_norm", "links_norm", "fitness"});
    for (const auto& r : st.rows) {
      d.rows.push_back(Json::array({r.robots, r.feasible, num(r.raw.spines), num(r.raw.distance),
                                    num(r.raw.time), num(r.raw.area), num(r.raw.links),
                                    r.normalised.spines, r.normalised.distance, r.normalised.time,
                                    r.normalised.area, r.normalised.links, r.fitness}));
    }
    f.data.push_back(std::move(d));
    f.extra["best"] = st.best;
    f.extra["lead"] = st.lead;

    // How much the optimum rests on rounding: eq. 10 unrounded, and the spine capacities c over
    // which each N is the fittest.
    const double c = s_.microspines.capacity_mean;
    analysis::TradeStudyOptions unrounded = opts;
    unrounded.spines = analysis::SpineCountSource::kFormula;
    const analysis::FormulaStudy raw =
        analysis::runFormulaStudy(s_, unrounded, robots, hop_at_once);
    const auto intervals = analysis::capacityIntervals(
        s_, opts, robots, hop_at_once, kCapacitySweepFrom, kCapacitySweepTo, kCapacitySweepStep);
    Dataset cd =
        dataset("capacity", f.id + "-capacity.csv", {"capacity_from_n", "capacity_to_n", "robots"});
    Json ivs = Json::array();
    std::string sweep;
    const analysis::CapacityInterval* own = nullptr;
    for (const auto& iv : intervals) {
      cd.rows.push_back(Json::array({iv.from, iv.to, iv.best}));
      ivs.push_back({{"capacity_from_n", iv.from}, {"capacity_to_n", iv.to}, {"best", iv.best}});
      sweep += (sweep.empty() ? "" : ", ") + std::string("N = ") + std::to_string(iv.best) +
               " for c = " + fmt(iv.from, 4) + "-" + fmt(iv.to, 4) + " N";
      if (c >= iv.from && c <= iv.to && own == nullptr) own = &iv;
    }
    f.data.push_back(std::move(cd));
    f.extra["capacity_n"] = c;
    f.extra["capacity_intervals"] = ivs;
    auto bestAt = [&](double x) {
      for (const auto& iv : intervals) {
        if (x >= iv.from && x <= iv.to) return iv.best;
      }
      return 0;
    };
    // The runner-up and the spines of both, unrounded and whole.
    int runner_up = 0;
    double runner_fit = -1.0;
    for (const auto& r : st.rows) {
      if (r.feasible && r.robots != st.best && r.fitness > runner_fit) {
        runner_fit = r.fitness;
        runner_up = r.robots;
      }
    }
    auto spinesOf = [](const analysis::FormulaStudy& fs, int n) {
      for (const auto& r : fs.rows) {
        if (r.robots == n) return r.raw.spines;
      }
      return std::numeric_limits<double>::quiet_NaN();
    };
    std::string rounding;
    if (runner_up > 0) {
      const double whole_best = spinesOf(st, st.best), whole_runner = spinesOf(st, runner_up);
      rounding = "Eq. 10 asks " + fmt(spinesOf(raw, st.best), 3) +
                 " spines of each anchor for N = " + std::to_string(st.best) + " and " +
                 fmt(spinesOf(raw, runner_up), 3) +
                 " for the runner-up N = " + std::to_string(runner_up) +
                 (whole_best == whole_runner
                      ? ", both rounded up to " + fmt(whole_best, 3)
                      : ", rounded up to " + fmt(whole_best, 3) + " and " + fmt(whole_runner, 3)) +
                 "; unrounded the best is N = " + std::to_string(raw.best) + ". ";
    }
    // How much of the sweep each N wins, in how many pieces.
    std::map<int, std::pair<int, double>> share;  // N -> (intervals, total width [N])
    for (const auto& iv : intervals) {
      auto& [pieces, width] = share[iv.best];
      ++pieces;
      width += iv.to - iv.from;
    }
    std::string shares;
    for (const auto& [n, sw] : share) {
      shares += (shares.empty() ? "" : ", ") + std::string("N = ") + std::to_string(n) + " on " +
                std::to_string(sw.first) + (sw.first == 1 ? " interval" : " intervals") + " (" +
                fmt(sw.second, 3) + " N)";
    }
    const bool whole_sweep = intervals.size() == 1;
    const std::string swept =
        "c = " + fmt(kCapacitySweepFrom, 3) + "-" + fmt(kCapacitySweepTo, 3) + " N";
    const std::string capacity_text =
        rounding + "The study rerun over spine capacities " + swept + " (eq. 10; the scenario's " +
        fmt(c, 3) + " N, analysis::capacityIntervals): " +
        (whole_sweep ? "N = " + std::to_string(intervals.front().best) + " throughout."
                     : shares + ": " + sweep + ".");
    std::string capacity_why;
    if (own != nullptr && whole_sweep) {
      capacity_why = " N = " + std::to_string(own->best) +
                     " is the best for every spine capacity " + swept + ".";
    } else if (own != nullptr) {
      capacity_why =
          " N = " + std::to_string(own->best) + " is the best only for c = " + fmt(own->from, 4) +
          "-" + fmt(own->to, 4) + " N (of " + swept + ": " + shares + "); c = " + fmt(c - 0.1, 3) +
          " N gives N = " + std::to_string(bestAt(c - 0.1)) + ", c = " + fmt(c + 0.1, 3) +
          " N gives N = " + std::to_string(bestAt(c + 0.1)) +
          (raw.best != st.best ? ", and eq. 10 unrounded gives N = " + std::to_string(raw.best)
                               : std::string()) +
          ".";
    }
    std::string why =
        "The paper does not say how it normalises, what M, r and D of eq. 13 are, nor whether "
        "spines are whole; with min-max normalisation, whole spines, only feasible systems in "
        "the ranges, M of the two-row grid, r = " +
        fmt(opts.instrument_range, 3) + " m and D = " + fmt(opts.separation, 3) +
        " m the optima are ";
    if (paper_check_.empty()) {
      const analysis::PaperCheck pc = analysis::paperCheck(s_, opts);
      f.extra["paper_check"] = {{"combinations", pc.combinations},
                                {"matching", pc.matching},
                                {"best_one", pc.best_one},
                                {"best_two", pc.best_two}};
      paper_check_ = std::to_string(pc.matching.size()) + " of " + std::to_string(pc.combinations) +
                     " combinations of normalisation, spine count, range and overlap model give "
                     "both of the paper's optima";
    }
    const int paper_best = hop_at_once == 1 ? kPaperBestOneAtATime : kPaperBestTwoAtOnce;
    const std::string label = f.label;
    f.findings = "Best N = " + std::to_string(st.best) +
                 (st.lead > 0 ? " (" + fmt(100.0 * st.lead, 3) + " % ahead of the runner-up)"
                              : std::string(" (tied)")) +
                 (paper_check_.empty() || hop_at_once != 2 ? std::string() : "; " + paper_check_) +
                 ". " + capacity_text;
    out_.figures.push_back(std::move(f));
    why += std::string(st.best == paper_best ? "the paper's" : "not the paper's") +
           "; other choices move them (" + paper_check_ + "; docs/trade-study.md)." + capacity_why;
    add({label,
         std::string("Fittest formation size, ") +
             (hop_at_once == 1 ? "one hopping at a time" : "two hopping at once"),
         "N = " + std::to_string(paper_best), "N = " + std::to_string(st.best),
         st.best == paper_best ? "0" : signedFmt(st.best - paper_best, 3), why});
  }

  // Sec. V: how far 1 kg of propellant per robot takes the paper's gait.
  void budget() {
    analysis::GaitOptions gait;
    gait.hop_rise = kPaperHopRise;
    gait.accounting = analysis::PropellantAccounting::kFirstHop;
    first_hop_ = analysis::fixedGaitBudget(s_, s_.robot.propellant, gait);
    gait.accounting = analysis::PropellantAccounting::kMassAware;
    mass_aware_ = analysis::fixedGaitBudget(s_, s_.robot.propellant, gait);
  }

  // Sec. V: the whole 254 m climb planned (800 hops by Ipopt) and simulated.
  void wholeClimb() {
    const planner::Plan plan = planGait(s_, kPaperClimb);
    const simulation::SimulationResult sim = simulate(plan, {}, 0.0);
    whole_ = Json{
        {"planned_height_m", plan.totals.height_climbed},
        {"planned_time_s", plan.totals.time},
        {"hops", plan.hops.size()},
        {"simulated_height_m", sim.height},
        {"simulated_time_s", sim.time},
        {"succeeded", sim.succeeded},
        {"landing_error_worst_m", sim.landing_error_worst},
        {"propellant_used_kg", sim.propellant_used.empty() ? 0.0 : sim.propellant_used.front()}};
  }

  void finishBudget() {
    Figure f = figure(
        "sec5", "Sec. V", "The headline: how far and how fast 1 kg of propellant per robot climbs",
        "Each hop climbs 1.27 m in 1.5 s on 5 g; four successive hops climb 1.27 m in about 6 s, "
        "so with 1 kg per robot the 4-robot system climbs at most 254 m in 1200 s.",
        "analysis::fixedGaitBudget counted as the paper does (every hop at the first hop's 5 g) "
        "and at each hop's actual mass; without --quick also planner::planFixedGait to 254 m "
        "(800 hops, each by Ipopt) and simulation::simulateClimb of that plan.");
    Dataset d = dataset("budget", "sec5.csv", {"count", "climb_m", "time_s", "hops_per_robot"});
    d.rows.push_back(Json::array({"paper's count (5 g every hop)", first_hop_.climb,
                                  first_hop_.time, first_hop_.hops_per_robot}));
    d.rows.push_back(Json::array({"each hop at the robot's mass", mass_aware_.climb,
                                  mass_aware_.time, mass_aware_.hops_per_robot}));
    if (!whole_.is_null()) {
      const double hops = whole_["hops"].get<double>() / s_.formation.robots;
      d.rows.push_back(Json::array({"planned to 254 m (Ipopt hops)", whole_["planned_height_m"],
                                    whole_["planned_time_s"], hops}));
      d.rows.push_back(
          Json::array({"that plan simulated (6-DOF, tethers)", whole_["simulated_height_m"],
                       whole_["simulated_time_s"], hops}));
      f.extra["whole_climb"] = whole_;
    }
    f.data.push_back(std::move(d));
    f.findings =
        "Counted as the paper does: " + fmt(first_hop_.climb, 4) + " m in " +
        fmt(first_hop_.time, 5) + " s (" + std::to_string(first_hop_.hops_per_robot) +
        " hops a robot). Counting each hop at the robot's mass, which falls from " +
        fmt(s_.robot.mass, 3) + " to " + fmt(mass_aware_.final_mass, 3) +
        " kg: " + fmt(mass_aware_.climb, 4) + " m in " + fmt(mass_aware_.time, 5) + " s." +
        (whole_.is_null()
             ? std::string(" (The 254 m plan and its simulation are skipped with --quick.)")
             : " The 254 m climb planned hop by hop takes " +
                   fmt(whole_["planned_time_s"].get<double>(), 5) + " s and its simulation " +
                   (whole_["succeeded"].get<bool>() ? "succeeds" : "fails") + ", " +
                   fmt(whole_["simulated_height_m"].get<double>(), 5) + " m in " +
                   fmt(whole_["simulated_time_s"].get<double>(), 5) + " s.");
    out_.figures.push_back(std::move(f));

    add({"Sec. V", "Climb on 1 kg per robot, the paper's count", fmt(kPaperClimb, 4) + " m",
         fmt(first_hop_.climb, 5) + " m", difference(kPaperClimb, first_hop_.climb, "m"),
         "Same count: 1 kg / 5 g = 200 hops a robot of 1.27 m each."});
    add({"Sec. V", "Time of that climb", fmt(kPaperClimbTime, 4) + " s",
         fmt(first_hop_.time, 5) + " s", difference(kPaperClimbTime, first_hop_.time, "s"),
         "4 robots x 200 hops x the hop's " + fmt(first_hop_.hop_time, 4) +
             " s, one robot at a time."});
    add({"Sec. V", "Climb on 1 kg per robot, each hop at the robot's mass",
         fmt(kPaperClimb, 4) + " m (not counted so)", fmt(mass_aware_.climb, 5) + " m",
         difference(kPaperClimb, mass_aware_.climb, "m"),
         "The paper keeps 5 g a hop although each robot burns " +
             fmt(100.0 * (s_.robot.mass - mass_aware_.final_mass) / s_.robot.mass, 3) +
             " % of its mass; a lighter "
             "robot needs less for the same 1.27 m (the last hop " +
             fmt(mass_aware_.last_hop_propellant * 1000.0, 3) +
             " g), so the same gait climbs farther (docs/budget.md)."});
    if (!whole_.is_null()) {
      const double t = whole_["simulated_time_s"].get<double>();
      add({"Sec. V", "The 254 m climb planned hop by hop and simulated: time",
           fmt(kPaperClimbTime, 4) + " s", fmt(t, 5) + " s", difference(kPaperClimbTime, t, "s"),
           "Every one of the " + std::to_string(whole_["hops"].get<int>()) +
               " hops solved by Ipopt at the robot's mass: as it burns, a lighter robot reaches "
               "1.27 m sooner than the first hop's 1.5 s. The simulation " +
               (whole_["succeeded"].get<bool>() ? "succeeds" : "fails") + " (worst landing " +
               fmt(whole_["landing_error_worst_m"].get<double>() * 1000.0, 3) + " mm)."});
    }
  }

  const planner::Scenario& s_;
  const ReproduceOptions& o_;
  std::int64_t trials_{0};
  Reproduction out_;
  std::unique_ptr<planner::Plan> plan_;
  analysis::ClimbBudget first_hop_;
  analysis::ClimbBudget mass_aware_;
  Json whole_;
  std::string paper_check_;
};

std::string csvCell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return formatNumber(v.get<double>());
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

std::vector<std::string> reproductionSteps(bool quick) {
  std::vector<std::string> s = {
      "Fig. 3: a hop on level ground and one up the wall (Ipopt, 6-DOF replay)",
      "Fig. 4: one 5 g hop on every body",
      "Eq. 2: the smallest surface angle a spine holds on",
      "Eqs. 3-4: the load one spine holds",
      "Fig. 8: the W-M rock and a grip rated on it",
      "Fig. 9: the paper's gait planned, robot 4 slipping simulated",
      "Fig. 10: the same climb without a slip",
      "Fig. 11: robot 1 slipping on its 2nd hop, two sets of tethers",
      std::string("Fig. 12: Monte Carlo, one robot failing (shared, tethered") +
          (quick ? " loads)" : ", dynamic loads)"),
      std::string("Fig. 13: Monte Carlo, two robots failing (shared, tethered") +
          (quick ? " loads)" : ", dynamic loads)"),
      "Fig. 14: trade study, one robot hopping at a time",
      "Fig. 15: trade study, two at once, and the choices that give the paper's optima",
      "Sec. V: the budget of 1 kg per robot"};
  if (!quick) s.emplace_back("Sec. V: the 254 m climb planned (800 hops) and simulated");
  return s;
}

Reproduction reproduce(const planner::Scenario& scenario, const ReproduceOptions& options) {
  if (scenario.formation.robots != 4) {
    throw InputError("has " + std::to_string(scenario.formation.robots) +
                         " robots; the paper's figures are of 4 (Figs. 9-11)",
                     "formation.robots");
  }
  Reproducer r(scenario, options);
  return r.run();
}

std::string datasetCsv(const Dataset& d) {
  std::ostringstream out;
  for (std::size_t c = 0; c < d.columns.size(); ++c) out << (c ? "," : "") << d.columns[c];
  out << '\n';
  for (const auto& row : d.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csvCell(row[c]);
    out << '\n';
  }
  return out.str();
}

nlohmann::ordered_json reportJson(const Reproduction& r) {
  Json j;
  j["cliffhop_report"] = 1;
  j["meta"] = r.meta;
  j["figures"] = Json::array();
  for (const auto& f : r.figures) {
    Json jf;
    jf["id"] = f.id;
    jf["label"] = f.label;
    jf["title"] = f.title;
    jf["paper"] = f.paper;
    jf["method"] = f.method;
    jf["findings"] = f.findings;
    jf["extra"] = f.extra;
    jf["data"] = Json::array();
    for (const auto& d : f.data) {
      // Column by column: a name once, not once a row.
      Json cols = Json::object();
      for (std::size_t c = 0; c < d.columns.size(); ++c) {
        Json col = Json::array();
        for (const auto& row : d.rows) col.push_back(row[c]);
        cols[d.columns[c]] = std::move(col);
      }
      jf["data"].push_back({{"name", d.name},
                            {"file", d.file},
                            {"columns", d.columns},
                            {"rows", d.rows.size()},
                            {"values", std::move(cols)}});
    }
    j["figures"].push_back(std::move(jf));
  }
  j["table"] = Json::array();
  for (const auto& c : r.table) {
    j["table"].push_back({{"figure", c.figure},
                          {"quantity", c.quantity},
                          {"paper", c.paper},
                          {"ours", c.ours},
                          {"difference", c.difference},
                          {"why", c.why}});
  }
  return j;
}

}  // namespace cliffhop::app
