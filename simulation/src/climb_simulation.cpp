#include "cliffhop/simulation/climb_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/dynamics/integrator.hpp"
#include "cliffhop/dynamics/robot_model.hpp"
#include "cliffhop/dynamics/thrust_follower.hpp"
#include "cliffhop/formation/formation_tethers.hpp"
#include "cliffhop/formation/tether_statics.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/planner/exact_hop.hpp"

namespace cliffhop::simulation {

namespace {

using dynamics::RobotState;
using State = Eigen::VectorXd;
using Dense = dynamics::DopriDenseOutput<State>;
constexpr int kN = RobotState::kSize;
// A hanging robot hops again at an instant of least speed (the turning point of its swing: the
// tethers' dampers act along them only, so a sideways swing hardly decays) when it is slower
// than this [m/s], ...
constexpr double kSettleSpeed = 0.02;
constexpr double kSettleAcceleration = 0.5;  // accelerating at less than this times g [-]
constexpr double kSettleMinTime = 1.0;       // and not before this long after the slip [s]
constexpr int kMaxSegments = 200000;
constexpr double kTautOffset = 1e-6;     // taut/slack events at L0 + this [m]
constexpr int kAimIterations = 5;        // solves of a recovery hop, aiming off by the miss
constexpr double kAimTolerance = 0.01;   // a recovery hop that lands this close is good [m]
constexpr int kCorrections = 3;          // correction hops of one landing at most
constexpr double kCorrectionAim = 0.05;  // a correction hop that lands this close is good [m]
constexpr double kContactSlack = 0.01;   // a hop back may graze the rock at its ends by [m]

enum class Mode { kAnchored, kFlying, kFalling };
// What a flight is: a hop of the plan, a hop of the plan re-solved before take-off from where the
// robot is (its planned profile would miss or make an anchor let go), the hop back after a failed
// grip, or the hop back to the planned site after a landing too far off it.
enum class Flight { kPlanned, kReplanned, kRecovery, kCorrection };
constexpr bool isPlanHop(Flight f) { return f == Flight::kPlanned || f == Flight::kReplanned; }

struct Robot {
  Mode mode{Mode::kAnchored};
  RobotState s{};
  std::optional<dynamics::ThrustFollower> follower;
  std::size_t interval{0};                          // of the profile, for the current segment
  double t0{0.0};                                   // take-off [s]
  double t_end{0.0};                                // touchdown [s]
  Eigen::Vector3d aim{Eigen::Vector3d::Zero()};     // where this flight should land
  Eigen::Vector3d target{Eigen::Vector3d::Zero()};  // the planned site's centre
  Eigen::Vector3d hold_axis{Eigen::Vector3d::UnitZ()};
  int hops{0};            // hops of this robot begun (plan order)
  bool fail_next{false};  // this flight's grip fails
  Flight flight{Flight::kPlanned};
  long site{-1};  // the grip site it holds or flies to (-1: none named)
  double fall_time{0.0};
  std::size_t plan_hop{0};  // the hop of the plan it flies or last flew (1-based; 0: none)
};

enum class Kind { kLetGo, kTaut, kStop, kSettle };
enum class Outcome { kReached, kSettled, kFell };

class Climb {
 public:
  Climb(const planner::Plan& plan, const SimulationOptions& o)
      : plan_(plan),
        o_(o),
        model_(plan.scenario.robot, dynamics::GravityField::of(plan.scenario.body)),
        net_(plan.scenario.tethers, plan.start_W),
        tethers_(net_),
        dopri_(o.integrator) {
    const double spines = plan.wall_spines.value_or(o.default_wall_spines);
    grip_ = formation::GripCapacity::isotropic(spines * plan.scenario.microspines.capacity_mean,
                                               plan.scenario.microspines.pull_off_fraction);
    const auto n = plan.start_W.size();
    robots_.resize(n);
    grips_.assign(n, grip_);
    for (std::size_t r = 0; r < n; ++r) {
      robots_[r].s.p_W = plan.start_W[r];
      robots_[r].s.mass = plan.scenario.robot.mass;
      robots_[r].target = plan.start_W[r];
      robots_[r].site = r < plan.start_sites.size() ? plan.start_sites[r] : -1;
      grips_[r] = gripOf(robots_[r].site);
    }
    pos_.assign(n, Eigen::Vector3d::Zero());
    vel_.assign(n, Eigen::Vector3d::Zero());
    out_.propellant_planned = plan.totals.propellant_used;
    out_.peak_anchor_load_per_robot.assign(n, 0.0);
    out_.grip_capacity = grip_.shear;
    out_.planned_height = plan.totals.height_climbed;
    out_.planned_time = plan.totals.time;
    min_util_inv_ = std::numeric_limits<double>::infinity();
  }

  SimulationResult run();

 private:
  // What an anchor on site \p site holds: the site's own grip when the options name the
  // plan's sites, else the flat wall's.
  [[nodiscard]] formation::GripCapacity gripOf(long site) const {
    if (o_.sites && site >= 0 && static_cast<std::size_t>(site) < o_.sites->size()) {
      return o_.sites->site(static_cast<std::size_t>(site)).grip;
    }
    return grip_;
  }
  // The formation at (t, x): positions, velocities and the tethers.
  void load(const State& x) {
    if (cache_valid_ && x.size() == cache_x_.size() && x == cache_x_) return;
    cache_x_ = x;
    cache_valid_ = true;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      pos_[r] = robots_[r].s.p_W;
      vel_[r].setZero();
    }
    for (std::size_t j = 0; j < moving_.size(); ++j) {
      const auto r = moving_[j];
      const auto o = static_cast<Eigen::Index>(kN * j);
      pos_[r] = x.segment<3>(o + RobotState::kP);
      vel_[r] = x.segment<3>(o + RobotState::kV);
    }
    tethers_.evaluate(pos_, vel_);
  }
  [[nodiscard]] Eigen::Vector3d weight(std::size_t r, double mass) const {
    return mass * model_.gravity().acceleration(pos_[r]);
  }
  // Acceleration of a falling robot r of mass \p mass, after load().
  [[nodiscard]] Eigen::Vector3d acceleration(std::size_t r, double mass) const {
    return (weight(r, mass) + tethers_.state().on_robot[r] - o_.wall_drag * along_wall_ * vel_[r]) /
           mass;
  }
  // The force anchored robot r puts on the wall, F_g + F_s, after load().
  [[nodiscard]] Eigen::Vector3d wallForce(std::size_t r) const {
    return weight(r, robots_[r].s.mass) + tethers_.state().on_robot[r];
  }
  [[nodiscard]] dynamics::RobotCommand command(const Robot& b, double t,
                                               const RobotState& s) const {
    if (b.mode == Mode::kFlying && b.follower) return b.follower->command(b.interval, t - b.t0, s);
    dynamics::RobotCommand c;
    c.thrust = 0.0;
    c.axis_W = b.hold_axis;
    c.mode = dynamics::AttitudeMode::kHoldAttitude;
    return c;
  }
  void rhs(double t, const State& x, State& dx) {
    load(x);
    for (std::size_t j = 0; j < moving_.size(); ++j) {
      const auto r = moving_[j];
      const auto o = static_cast<Eigen::Index>(kN * j);
      const RobotState::Vector xr = x.segment<kN>(o);
      RobotState::Vector d;
      model_.derivative(xr, command(robots_[r], t, RobotState::unpack(xr)), d);
      Eigen::Vector3d f = tethers_.state().on_robot[r];
      if (robots_[r].mode == Mode::kFalling) f -= o_.wall_drag * along_wall_ * vel_[r];
      d.segment<3>(RobotState::kV) += f / xr(RobotState::kM);
      dx.segment<kN>(o) = d;
    }
  }
  [[nodiscard]] State pack() const {
    State x(static_cast<Eigen::Index>(kN * moving_.size()));
    for (std::size_t j = 0; j < moving_.size(); ++j) {
      x.segment<kN>(static_cast<Eigen::Index>(kN * j)) = robots_[moving_[j]].s.pack();
    }
    return x;
  }
  void unpack(const State& x) {
    cache_valid_ = false;
    for (std::size_t j = 0; j < moving_.size(); ++j) {
      robots_[moving_[j]].s = RobotState::unpack(x.segment<kN>(static_cast<Eigen::Index>(kN * j)));
    }
  }
  void measure(double t, const State& x);
  // Tell the caller how many of the plan's hops are flown.
  void reportProgress() const {
    if (!o_.progress) return;
    const std::size_t total = plan_.hops.size();
    o_.progress(
        total > 0 ? static_cast<double>(out_.hops_simulated) / static_cast<double>(total) : 1.0,
        std::to_string(out_.hops_simulated) + " of " + std::to_string(total) +
            " hops, t = " + formatNumber(t_, 5) + " s");
  }
  void sample(double t, const State& x);
  bool letGo(std::size_t r, double t);
  Outcome advance(double t_end, bool hang);
  // advance()'s parts: let go the anchors already overloaded (false: the formation falls);
  // the events of a segment; the samples and loads of a step; what an event does (empty: go
  // on).
  bool releaseOverloaded(bool& released);
  void segmentEvents(bool hang, std::vector<dynamics::Event<State>>& events,
                     std::vector<std::pair<Kind, std::size_t>>& what);
  void observe(const Dense& step);
  std::optional<Outcome> onEvent(Kind kind, std::size_t index, const State& x);
  [[nodiscard]] int anchoredCount() const {
    int n = 0;
    for (const Robot& b : robots_) n += b.mode == Mode::kAnchored ? 1 : 0;
    return n;
  }
  // Robot r takes off at t0 on \p profile, solved from \p solved_from to \p site.
  void takeOff(std::size_t r, std::vector<dynamics::ThrustNode> profile, double t0,
               const Eigen::Vector3d& solved_from, const Eigen::Vector3d& site, Flight flight);
  void touchdown(std::size_t r, double t);
  bool fly(const std::vector<std::size_t>& group);
  // A profile that takes robot r from where it is (at rest) back to its planned site, solved by
  // the hop optimiser and aimed off by the miss of trial flights; empty (and \p why) when none.
  // \p miss: the best trial's distance from the site [m].
  std::vector<dynamics::ThrustNode> hopBack(std::size_t r, Flight flight, double aim,
                                            std::string& why, double* miss = nullptr);
  bool hangAndRecover(double& delay);
  bool correct(const std::vector<std::size_t>& group, double& delay);
  void fell(double t, const std::string& why) {
    out_.succeeded = false;
    const std::string flying = inFlight();
    out_.message = why + (flying.empty() ? first_let_go_ : flying);
    out_.time = t;
  }
  // What was in flight when the climb ended: "; in flight: robot 4 on hop 701 of the plan
  // (nlopt-slsqp), 2.56 m from its site".
  [[nodiscard]] std::string inFlight() const {
    std::string s;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      const Robot& b = robots_[r];
      if (b.mode != Mode::kFlying) continue;
      s += (s.empty() ? "; in flight: robot " : ", robot ") + std::to_string(r + 1) + " on ";
      if (isPlanHop(b.flight) && b.plan_hop > 0) {
        s += "hop " + std::to_string(b.plan_hop) + " of the plan (" +
             plan_.hops[b.plan_hop - 1].solver +
             (b.flight == Flight::kReplanned ? ", re-solved before take-off)" : ")");
      } else {
        s += b.flight == Flight::kRecovery ? "a recovery hop" : "a correction hop";
      }
      s += ", " + formatNumber((b.s.p_W - b.target).norm(), 3) + " m from its site";
    }
    return s;
  }

  // The state of the climb, to fly a trial and go back. The recorded samples are only ever
  // appended to: a snapshot keeps their count, not a copy.
  struct Snapshot {
    std::vector<Robot> robots;
    double t, next_sample, min_util_inv, landing_sum;
    std::size_t landings;
    SimulationResult out;  // without its samples
    std::size_t samples;
    formation::FormationTethers tethers;
    std::string first_let_go;
  };
  [[nodiscard]] Snapshot snapshot() {
    std::vector<SimulationSample> samples = std::move(out_.samples);
    out_.samples.clear();
    Snapshot s{robots_,   t_,   next_sample_,   min_util_inv_, landing_sum_,
               landings_, out_, samples.size(), tethers_,      first_let_go_};
    out_.samples = std::move(samples);
    return s;
  }
  void restore(const Snapshot& s) {
    cache_valid_ = false;
    robots_ = s.robots;
    t_ = s.t;
    next_sample_ = s.next_sample;
    min_util_inv_ = s.min_util_inv;
    landing_sum_ = s.landing_sum;
    landings_ = s.landings;
    std::vector<SimulationSample> samples = std::move(out_.samples);
    samples.resize(std::min(samples.size(), s.samples));
    out_ = s.out;
    out_.samples = std::move(samples);
    tethers_ = s.tethers;
    first_let_go_ = s.first_let_go;
  }
  // Whether an anchor has let go since \p s was taken.
  [[nodiscard]] bool letGoSince(const Snapshot& s) const {
    return out_.let_go.size() > s.out.let_go.size();
  }
  // Whether robot r's planned flight, flown from \p before, needs re-solving.
  [[nodiscard]] bool needsReplan(std::size_t r, const Snapshot& before, bool flew) const;
  // Fly robot r's hop again from \p before on a profile re-solved from where it took off, when
  // one lands nearer its site without an anchor letting go; else keep the planned flight.
  bool replan(std::size_t r, const Snapshot& before, bool flew, double& delay);

  const planner::Plan& plan_;
  const SimulationOptions& o_;
  dynamics::RobotModel model_;
  formation::TetherNetwork net_;
  formation::FormationTethers tethers_;
  dynamics::Dopri5<State> dopri_;
  formation::GripCapacity grip_{};
  std::vector<formation::GripCapacity> grips_;  // per robot, of the site it holds
  const Eigen::Matrix3d along_wall_{Eigen::Vector3d(1.0, 0.0, 1.0).asDiagonal()};
  std::vector<Robot> robots_;
  std::vector<std::size_t> moving_;
  State cache_x_;            // the state load() last evaluated, with moving_ as it was
  bool cache_valid_{false};  // false after moving_ or a robot's mode or state changed
  std::vector<Eigen::Vector3d> pos_, vel_;
  double t_{0.0};
  double next_sample_{0.0};
  double min_util_inv_{0.0};
  double landing_sum_{0.0};
  std::size_t landings_{0};
  SimulationResult out_;
  std::string first_let_go_;  // the first anchor that let go, and what flew then
};

void Climb::measure(double /*t*/, const State& x) {
  load(x);
  const auto& ts = tethers_.state();
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    if (robots_[r].mode != Mode::kAnchored) continue;
    const double u = grips_[r].utilisation(wallForce(r));
    const double load_n = u * grips_[r].shear;
    out_.peak_anchor_load_per_robot[r] = std::max(out_.peak_anchor_load_per_robot[r], load_n);
    out_.peak_anchor_load = std::max(out_.peak_anchor_load, load_n);
    if (u > 0.0) min_util_inv_ = std::min(min_util_inv_, 1.0 / u);
  }
  for (FailedGripEvent& ev : out_.failed_grips) {
    if (!ev.recovered) {
      ev.lowest_z = std::min(ev.lowest_z, pos_[static_cast<std::size_t>(ev.robot - 1)].z());
    }
  }
  const double l0 = net_.params().rest_length;
  for (std::size_t e = 0; e < ts.length.size(); ++e) {
    out_.max_tether_extension = std::max(out_.max_tether_extension, ts.length[e] - l0);
    out_.max_tether_length = std::max(out_.max_tether_length, ts.length[e]);
    out_.max_tether_tension = std::max(out_.max_tether_tension, ts.tension[e]);
  }
}

void Climb::sample(double t, const State& x) {
  load(x);
  SimulationSample s;
  s.t = t;
  s.robots = pos_;
  for (const auto& p : pos_) s.centre += p;
  s.centre /= static_cast<double>(pos_.size());
  out_.samples.push_back(std::move(s));
}

bool Climb::letGo(std::size_t r, double t) {
  if (first_let_go_.empty()) {
    first_let_go_ = "; it began when robot " + std::to_string(r + 1) +
                    "'s anchor let go at t = " + formatNumber(t, 5) + " s" + inFlight();
  }
  cache_valid_ = false;
  Robot& b = robots_[r];
  b.mode = Mode::kFalling;
  b.hold_axis = b.s.q_WB * Eigen::Vector3d::UnitZ();
  b.fall_time = t;
  out_.let_go.push_back(static_cast<int>(r + 1));
  out_.let_go_times.push_back(t);
  return anchoredCount() > 0;
}

bool Climb::releaseOverloaded(bool& released) {
  released = false;
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    if (robots_[r].mode == Mode::kAnchored && grips_[r].utilisation(wallForce(r)) > 1.0) {
      released = true;
      if (!letGo(r, t_)) {
        fell(t_, "every anchor let go at t = " + formatNumber(t_, 5) + " s: the formation falls");
        return false;
      }
    }
  }
  return true;
}

void Climb::segmentEvents(bool hang, std::vector<dynamics::Event<State>>& events,
                          std::vector<std::pair<Kind, std::size_t>>& what) {
  const double l0 = net_.params().rest_length;
  const double l_max = net_.params().max_length;
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    if (robots_[r].mode != Mode::kAnchored) continue;
    events.push_back({.g =
                          [this, r](double, const State& xs) {
                            load(xs);
                            return grips_[r].utilisation(wallForce(r)) - 1.0;
                          },
                      .direction = dynamics::EventDirection::kRising,
                      .terminal = true,
                      .name = "let go"});
    what.emplace_back(Kind::kLetGo, r);
  }
  for (std::size_t e = 0; e < net_.edges().size(); ++e) {
    // Taut/slack, a micrometre above L0: a massless hub pulled by one tether slides until
    // that tether is just slack, so a hub tether often sits at L0 to the hub solve's
    // tolerance (3e-12 m) and an event at L0 itself would chatter.
    events.push_back({.g =
                          [this, e, l0](double, const State& xs) {
                            load(xs);
                            return tethers_.state().length[e] - (l0 + kTautOffset);
                          },
                      .direction = dynamics::EventDirection::kBoth,
                      .terminal = true,
                      .name = "taut"});
    what.emplace_back(Kind::kTaut, e);
    events.push_back({.g =
                          [this, e, l_max](double, const State& xs) {
                            load(xs);
                            return tethers_.state().length[e] - l_max;
                          },
                      .direction = dynamics::EventDirection::kRising,
                      .terminal = true,
                      .name = "stop"});
    what.emplace_back(Kind::kStop, e);
  }
  if (hang) {
    // The speed of the next robot to recover is least where v . a turns positive.
    events.push_back({.g =
                          [this](double, const State& xs) {
                            load(xs);
                            const std::size_t r = moving_.front();
                            return vel_[r].dot(acceleration(r, xs(RobotState::kM)));
                          },
                      .direction = dynamics::EventDirection::kRising,
                      .terminal = true,
                      .name = "slowest"});
    what.emplace_back(Kind::kSettle, 0);
  }
}

void Climb::observe(const Dense& step) {
  State xe(kN * static_cast<Eigen::Index>(moving_.size()));
  // Times inside the step by 1e-6 of it, and the middle of a step shorter than 1 us (an
  // event's restart): the rounding of t relative to a tiny span would fail the dense
  // output's check at its very ends.
  const double ts = step.tStart(), span = step.tEnd() - step.tStart();
  const auto inside = [&](double t) {
    if (!(span > 1e-6)) return ts + 0.5 * span;
    return ts + std::clamp((t - ts) / span, 1e-6, 1.0 - 1e-6) * span;
  };
  if (o_.sample_interval > 0.0) {
    while (next_sample_ <= step.tEnd() + 1e-12) {
      if (next_sample_ >= step.tStart() - 1e-12) {
        step.evaluate(inside(next_sample_), xe);
        sample(next_sample_, xe);
      }
      next_sample_ += o_.sample_interval;
    }
  }
  step.evaluate(inside(step.tEnd()), xe);
  measure(step.tEnd(), xe);
}

std::optional<Outcome> Climb::onEvent(Kind kind, std::size_t index, const State& x) {
  switch (kind) {
    case Kind::kLetGo:
      if (!letGo(index, t_)) {
        fell(t_, "robot " + std::to_string(index + 1) + ", the last anchor, let go at t = " +
                     formatNumber(t_, 5) + " s: the formation falls");
        return Outcome::kFell;
      }
      break;
    case Kind::kTaut:
      break;
    case Kind::kStop: {
      const auto ed = net_.edges()[index];
      fell(t_, "the tether " + std::to_string(ed[0]) + "-" + std::to_string(ed[1]) +
                   " reached its stop (" + formatNumber(net_.params().max_length, 4) +
                   " m) at t = " + formatNumber(t_, 5) + " s: the formation falls");
      return Outcome::kFell;
    }
    case Kind::kSettle: {
      // At rest enough to hop from: slow, long enough after the slip, and not in the snatch.
      load(x);
      const std::size_t r = moving_.front();
      const double g = model_.gravity().acceleration(pos_[r]).norm();
      if (vel_[r].norm() < kSettleSpeed && t_ - robots_[r].fall_time >= kSettleMinTime &&
          acceleration(r, robots_[r].s.mass).norm() < kSettleAcceleration * g) {
        return Outcome::kSettled;
      }
      break;
    }
  }
  return std::nullopt;
}

Outcome Climb::advance(double t_end, bool hang) {
  for (int seg = 0; seg < kMaxSegments; ++seg) {
    moving_.clear();
    cache_valid_ = false;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      if (robots_[r].mode != Mode::kAnchored) moving_.push_back(r);
    }
    State x = pack();
    // Anchors overloaded already (a load that jumped at a touchdown) let go at once.
    load(x);
    bool released = false;
    if (!releaseOverloaded(released)) return Outcome::kFell;
    if (released) continue;
    if (moving_.empty()) {
      if (o_.sample_interval > 0.0) {
        while (next_sample_ <= t_end + 1e-12) {
          sample(next_sample_, x);
          next_sample_ += o_.sample_interval;
        }
      }
      t_ = std::max(t_, t_end);
      return hang ? Outcome::kSettled : Outcome::kReached;
    }
    if (!(t_end > t_ + 1e-12)) return Outcome::kReached;

    std::vector<dynamics::Event<State>> events;
    std::vector<std::pair<Kind, std::size_t>> what;
    segmentEvents(hang, events, what);
    const auto res =
        dopri_.integrate([this](double t, const State& xs, State& dx) { rhs(t, xs, dx); }, t_, x,
                         t_end, std::span<const dynamics::Event<State>>(events),
                         [this](const Dense& step) { observe(step); });
    out_.steps += res.steps_accepted;
    ++out_.segments;
    unpack(res.x);
    t_ = res.t;
    if (res.status == dynamics::IntegrationStatus::kReachedEnd) return Outcome::kReached;
    if (res.status != dynamics::IntegrationStatus::kEvent || res.events.empty()) {
      fell(t_, std::string("the integration stopped at t = ") + formatNumber(t_, 5) +
                   " s: " + dynamics::toString(res.status));
      return Outcome::kFell;
    }
    const auto [kind, index] = what[res.events.back().index];
    if (const auto outcome = onEvent(kind, index, res.x)) return *outcome;
  }
  fell(t_, "too many integration segments");
  return Outcome::kFell;
}

void Climb::takeOff(std::size_t r, std::vector<dynamics::ThrustNode> profile, double t0,
                    const Eigen::Vector3d& solved_from, const Eigen::Vector3d& site,
                    Flight flight) {
  cache_valid_ = false;
  Robot& b = robots_[r];
  b.mode = Mode::kFlying;
  b.follower.emplace(std::move(profile));
  b.t0 = t0;
  b.t_end = t0 + b.follower->duration();
  b.target = site;
  b.flight = flight;
  b.s.v_W.setZero();
  b.s.w_B.setZero();
  if (o_.guided) {
    // Closed-loop to the site itself, the profile's nominal trajectory starting where it was
    // solved from: a grip off the planned site is corrected on the way.
    b.follower->guide(dynamics::LandingGuidance(model_, b.follower->nodes(), solved_from, b.s.mass,
                                                site, o_.guidance));
    b.aim = site;
  } else {
    // Open-loop: the planned displacement from where the robot actually grips.
    b.aim = b.s.p_W + (site - solved_from);
  }
  // It turns to the first burn's direction while still gripping.
  b.s.q_WB =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b.follower->takeOffAxis(b.s));
}

void Climb::touchdown(std::size_t r, double t) {
  cache_valid_ = false;
  Robot& b = robots_[r];
  const double err = (b.s.p_W - b.aim).norm();
  out_.landing_error_worst = std::max(out_.landing_error_worst, err);
  landing_sum_ += err;
  ++landings_;
  if (isPlanHop(b.flight)) out_.landing_errors.push_back(err);
  if (b.fail_next) {
    b.fail_next = false;
    b.mode = Mode::kFalling;
    b.hold_axis = b.s.q_WB * Eigen::Vector3d::UnitZ();
    b.fall_time = t;
    FailedGripEvent ev;
    ev.robot = static_cast<int>(r + 1);
    ev.hop = b.hops;
    ev.time = t;
    ev.lowest_z = b.s.p_W.z();
    out_.failed_grips.push_back(ev);
    return;
  }
  b.mode = Mode::kAnchored;
  grips_[r] = gripOf(b.site);
  b.s.v_W.setZero();
  b.s.w_B.setZero();
  out_.max_site_offset = std::max(out_.max_site_offset, (b.s.p_W - b.target).norm());
  if (b.flight == Flight::kRecovery) {
    for (auto& ev : out_.failed_grips) {
      if (ev.robot == static_cast<int>(r + 1) && !ev.recovered) {
        ev.recovered = true;
        ev.recovered_time = t;
      }
    }
  }
}

// Fly the robots in \p group (already taken off) to their touchdowns.
bool Climb::fly(const std::vector<std::size_t>& group) {
  for (;;) {
    double next = std::numeric_limits<double>::infinity();
    bool any = false;
    for (std::size_t r : group) {
      const Robot& b = robots_[r];
      if (b.mode != Mode::kFlying) continue;
      any = true;
      for (const auto& n : b.follower->nodes()) {
        if (b.t0 + n.t > t_ + 1e-12) next = std::min(next, b.t0 + n.t);
      }
      next = std::min(next, b.t_end);
    }
    if (!any) return true;
    if (!(next > t_)) next = t_;
    const double mid = 0.5 * (t_ + next);
    for (Robot& b : robots_) {
      if (b.mode == Mode::kFlying && b.follower) b.interval = b.follower->interval(mid - b.t0);
    }
    if (advance(next, false) == Outcome::kFell) return false;
    for (std::size_t r : group) {
      if (robots_[r].mode == Mode::kFlying && robots_[r].t_end <= t_ + 1e-9) touchdown(r, t_);
    }
    reportProgress();
  }
}

// Solve the hop back with the optimiser, which knows nothing of the tethers; fly it (on a copy
// of the climb); aim off by the miss and solve again, until it lands within \p aim [m].
std::vector<dynamics::ThrustNode> Climb::hopBack(std::size_t r, Flight flight, double aim,
                                                 std::string& why, double* miss_out) {
  Robot& b = robots_[r];
  hop::HopRequest req = planner::scenarioHop(plan_.scenario, b.s.p_W, b.target, b.s.mass);
  if (o_.sites) {
    req.terrain = o_.sites->clearance();  // a plan's terrain, not the plane y = 0
    // It starts where it is, which may overlap the rock's model (a touchdown is the end of a
    // profile, not a contact): by that much and a centimetre more at its ends.
    const double overlap = req.robot.radius() - (*req.terrain)(req.start_W, nullptr);
    req.limits.contact_allowance = std::max(0.0, overlap) + kContactSlack;
  }
  // A correction or a re-solve is optional: an Ipopt solve that stalls is given up where the
  // planner's exact hops give up, the robot staying where it gripped or flying its plan.
  const bool optional = flight == Flight::kCorrection || flight == Flight::kReplanned;
  const hop::HopOptimizerOptions options =
      optional ? planner::exactHopOptions() : hop::HopOptimizerOptions{};
  const Eigen::Vector3d site = b.target;
  std::vector<dynamics::ThrustNode> profile;
  double best = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < kAimIterations; ++attempt) {
    const hop::HopSolution hop = hop::optimizeHop(req, options);
    if (hop.status != hop::HopStatus::kOptimal) {
      if (profile.empty()) why = hop.reason;
      break;
    }
    std::vector<dynamics::ThrustNode> trial = hop.thrustProfile();
    const Snapshot saved = snapshot();
    takeOff(r, trial, t_, b.s.p_W, site, flight);
    bool flew = fly({r});
    // An optional hop that makes an anchor let go is not flown.
    if (optional && letGoSince(saved)) {
      flew = false;
    }
    const Eigen::Vector3d miss = robots_[r].s.p_W - site;
    restore(saved);
    if (!flew) {
      // A recovery that falls is the honest end of the climb; a correction that would make an
      // anchor let go is not flown (the robot stays where it gripped).
      if (profile.empty() && flight == Flight::kRecovery) profile = std::move(trial);
      if (profile.empty()) why = "an anchor lets go while it flies";
      break;
    }
    if (miss.norm() < best) {
      best = miss.norm();
      profile = std::move(trial);
    }
    if (miss.norm() < aim) break;
    req.target_W -= miss;
  }
  if (miss_out) *miss_out = best;
  return profile;
}

bool Climb::needsReplan(std::size_t r, const Snapshot& before, bool flew) const {
  if (!flew || letGoSince(before)) return true;
  const Robot& b = robots_[r];
  return b.mode == Mode::kAnchored && (b.s.p_W - b.target).norm() > o_.site_tolerance;
}

bool Climb::replan(std::size_t r, const Snapshot& before, bool flew, double& delay) {
  const bool clean = flew && !letGoSince(before);
  const double planned_miss = clean ? (robots_[r].s.p_W - robots_[r].target).norm()
                                    : std::numeric_limits<double>::infinity();
  Snapshot flown = snapshot();
  restore(before);
  // From take-off as the plan had it: r at its grip, turned for its planned profile.
  std::string why;
  double miss = std::numeric_limits<double>::infinity();
  std::vector<dynamics::ThrustNode> profile =
      hopBack(r, Flight::kReplanned, kCorrectionAim, why, &miss);
  if (profile.empty() || !(miss < planned_miss)) {
    restore(flown);
    ++out_.replans_failed;
    return flew;
  }
  Robot& b = robots_[r];
  const double planned_duration = b.t_end - b.t0;
  const double t0 = t_;
  takeOff(r, std::move(profile), t_, b.s.p_W, b.target, Flight::kReplanned);
  ++out_.replanned_hops;
  const bool ok = fly({r});
  // The plan's later hops wait for a re-solved hop that takes longer than the planned one.
  delay += std::max(0.0, t_ - t0 - planned_duration);
  return ok;
}

// The robots of \p group that gripped more than the site tolerance off their planned sites hop
// back to them (at most kCorrections tries each), before the climb goes on.
bool Climb::correct(const std::vector<std::size_t>& group, double& delay) {
  if (!o_.correct_misses) return true;
  for (std::size_t r : group) {
    Robot& b = robots_[r];
    for (int k = 0; k < kCorrections; ++k) {
      if (b.mode != Mode::kAnchored || (b.s.p_W - b.target).norm() <= o_.site_tolerance) break;
      std::string why;
      std::vector<dynamics::ThrustNode> profile =
          hopBack(r, Flight::kCorrection, kCorrectionAim, why);
      if (profile.empty()) {
        ++out_.corrections_failed;
        break;
      }
      const double m0 = b.s.mass;
      const double t_hop = t_;
      takeOff(r, std::move(profile), t_, b.s.p_W, b.target, Flight::kCorrection);
      ++out_.correction_hops;
      if (!fly({r})) return false;
      out_.correction_propellant += m0 - b.s.mass;
      delay += t_ - t_hop;
      if (!hangAndRecover(delay)) return false;  // an anchor that let go meanwhile
    }
  }
  return true;
}

// The robots that failed to grip hang until at rest, then hop back to their sites.
bool Climb::hangAndRecover(double& delay) {
  for (;;) {
    std::vector<std::size_t> hanging;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      if (robots_[r].mode == Mode::kFalling) hanging.push_back(r);
    }
    if (hanging.empty()) return true;
    const double t_start = t_;
    const double t_limit = t_ + o_.hang_time_max;
    const Outcome oc = advance(t_limit, true);
    if (oc == Outcome::kFell) return false;
    if (oc == Outcome::kReached) {
      fell(t_, "a hanging robot did not come to rest within " + formatNumber(o_.hang_time_max, 3) +
                   " s");
      return false;
    }
    // Recover the first hanging robot; the others keep hanging meanwhile.
    const std::size_t r = hanging.front();
    Robot& b = robots_[r];
    for (auto& ev : out_.failed_grips) {
      if (ev.robot == static_cast<int>(r + 1) && !ev.recovered) {
        ev.lowest_z = std::min(ev.lowest_z, b.s.p_W.z());
        ev.drop = b.target.z() - b.s.p_W.z();
        ev.recovery_start = t_;
      }
    }
    std::string why;
    std::vector<dynamics::ThrustNode> profile = hopBack(r, Flight::kRecovery, kAimTolerance, why);
    if (profile.empty()) {
      fell(t_, "robot " + std::to_string(r + 1) + " cannot hop back from where it hangs: " + why);
      return false;
    }
    const double m0 = b.s.mass;
    const double t_hop = t_;
    takeOff(r, std::move(profile), t_, b.s.p_W, b.target, Flight::kRecovery);
    ++out_.recovery_hops;
    if (!fly({r})) return false;
    for (auto& ev : out_.failed_grips) {
      if (ev.robot == static_cast<int>(r + 1) && ev.recovered && ev.recovery_propellant == 0.0)
        ev.recovery_propellant = m0 - robots_[r].s.mass;
    }
    out_.extra_propellant += m0 - robots_[r].s.mass;
    delay += t_ - t_hop + (t_hop - t_start);
  }
}

SimulationResult Climb::run() {
  const std::size_t n = robots_.size();
  // At rest at the start: the anchors' contact forces.
  moving_.clear();
  cache_valid_ = false;
  load(State(0));
  out_.start_contact_forces.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    out_.start_contact_forces[r] = -wallForce(r);
    out_.start_weight += -weight(r, robots_[r].s.mass).z();
  }
  measure(0.0, State(0));
  // Hops in plan order, those starting together flown together.
  double delay = 0.0;
  std::size_t k = 0;
  bool ok = true;
  while (k < plan_.hops.size() && ok) {
    const double start = plan_.hops[k].start_time;
    std::vector<std::size_t> group;
    while (k < plan_.hops.size() && plan_.hops[k].start_time == start) {
      const planner::PlannedHop& h = plan_.hops[k];
      const auto r = static_cast<std::size_t>(h.robot - 1);
      Robot& b = robots_[r];
      b.plan_hop = k + 1;
      ++b.hops;
      for (const FailGrip& f : o_.fail_grips) {
        if (static_cast<std::size_t>(f.robot - 1) == r && f.hop == b.hops) b.fail_next = true;
      }
      std::vector<dynamics::ThrustNode> profile = h.thrust;
      if (advance(start + delay, false) == Outcome::kFell) {
        ok = false;
        break;
      }
      takeOff(r, std::move(profile), start + delay, h.from_W, h.to_W, Flight::kPlanned);
      b.site = h.to_site;
      group.push_back(r);
      ++k;
    }
    if (!ok) break;
    out_.hops_simulated += group.size();
    // A lone hop (not one set to fail) is flown from a snapshot, and flown again re-solved
    // from where it took off if its planned profile misses or makes an anchor let go.
    const bool replannable =
        o_.replan_misses && group.size() == 1 && !robots_[group.front()].fail_next;
    std::optional<Snapshot> before;
    if (replannable) before = snapshot();
    bool flew = fly(group);
    if (replannable && needsReplan(group.front(), *before, flew)) {
      flew = replan(group.front(), *before, flew, delay);
    }
    if (!flew || !hangAndRecover(delay) || !correct(group, delay)) ok = false;
    reportProgress();
  }
  out_.extra_time = delay;
  if (ok) {
    out_.succeeded = true;
    out_.time = t_;
    // Every robot must end on (near) the site the plan put it on.
    for (std::size_t r = 0; r < n && out_.succeeded; ++r) {
      const double off = (robots_[r].s.p_W - robots_[r].target).norm();
      if (off > o_.site_tolerance) {
        out_.succeeded = false;
        out_.message = "robot " + std::to_string(r + 1) + " ends " + formatNumber(off, 3) +
                       " m from its planned site (more than " + formatNumber(o_.site_tolerance, 3) +
                       " m)";
      }
    }
  }
  // Height: the lowest robot's rise (anchored ones; a falling robot counts where it is).
  double z0 = std::numeric_limits<double>::infinity(), z1 = z0;
  for (std::size_t r = 0; r < n; ++r) {
    z0 = std::min(z0, plan_.start_W[r].z());
    z1 = std::min(z1, robots_[r].s.p_W.z());
  }
  out_.height = z1 - z0;
  out_.propellant_used.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    out_.propellant_used[r] = plan_.scenario.robot.mass - robots_[r].s.mass;
  }
  out_.landing_error_mean = landings_ > 0 ? landing_sum_ / static_cast<double>(landings_) : 0.0;
  out_.min_anchor_margin = min_util_inv_;
  if (o_.sample_interval > 0.0) {
    State none(0);
    moving_.clear();
    cache_valid_ = false;
    sample(t_, none);
  }
  return std::move(out_);
}

int parseInt(const std::string& text, const std::string& spec, const std::string& option,
             const char* key) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw InputError("'" + spec + "': " + key + " must be a whole number, got '" + text + "'",
                     option);
  }
  return v;
}

}  // namespace

FailGrip parseFailGrip(const std::string& spec, const std::string& option) {
  FailGrip f;
  bool robot = false, hop = false;
  std::stringstream in(spec);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError("'" + spec + "' must be robot=R,hop=H", option);
    }
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "robot") {
      f.robot = parseInt(value, spec, option, "robot");
      robot = true;
    } else if (key == "hop") {
      f.hop = parseInt(value, spec, option, "hop");
      hop = true;
    } else {
      std::string what = "'";
      what += spec;
      what += "': unknown key '";
      what += key;
      what += "' (robot=R,hop=H)";
      throw InputError(what, option);
    }
  }
  if (!robot || !hop) throw InputError("'" + spec + "' must be robot=R,hop=H", option);
  return f;
}

void validateFailGrips(const planner::Plan& plan, const std::vector<FailGrip>& fail,
                       const std::string& option) {
  const int n = plan.scenario.formation.robots;
  for (const FailGrip& f : fail) {
    if (f.robot < 1 || f.robot > n) {
      throw InputError("robot=" + std::to_string(f.robot) +
                           " does not exist: the plan has robots 1.." + std::to_string(n),
                       option);
    }
    int hops = 0;
    for (const planner::PlannedHop& h : plan.hops) hops += h.robot == f.robot ? 1 : 0;
    if (f.hop < 1 || f.hop > hops) {
      throw InputError("hop=" + std::to_string(f.hop) + " does not exist: robot " +
                           std::to_string(f.robot) + " has " + std::to_string(hops) +
                           " hops in the plan",
                       option);
    }
  }
}

SimulationResult simulateClimb(const planner::Plan& plan, const SimulationOptions& options) {
  validateFailGrips(plan, options.fail_grips);
  dynamics::validate(options.integrator);
  if (!(options.wall_drag >= 0.0) || !std::isfinite(options.wall_drag)) {
    throw InputError("must be >= 0 N s/m, got " + formatNumber(options.wall_drag), "wall_drag");
  }
  if (!(options.site_tolerance > 0.0)) {
    throw InputError("must be > 0 m, got " + formatNumber(options.site_tolerance),
                     "site_tolerance");
  }
  if (!(options.sample_interval >= 0.0) || !std::isfinite(options.sample_interval)) {
    throw InputError("must be >= 0 s, got " + formatNumber(options.sample_interval),
                     "sample_interval");
  }
  if (static_cast<int>(plan.start_W.size()) != plan.scenario.formation.robots) {
    throw InputError("lists " + std::to_string(plan.start_W.size()) + " robots, the scenario has " +
                         std::to_string(plan.scenario.formation.robots),
                     "start");
  }
  Climb climb(plan, options);
  return climb.run();
}

std::string samplesCsv(const SimulationResult& sim) {
  std::ostringstream out;
  out.precision(9);
  out << "t_s";
  const std::size_t n = sim.samples.empty() ? 0 : sim.samples.front().robots.size();
  for (std::size_t r = 0; r < n; ++r) {
    out << ",r" << r + 1 << "_x_m,r" << r + 1 << "_y_m,r" << r + 1 << "_z_m";
  }
  out << ",centre_x_m,centre_y_m,centre_z_m\n";
  for (const SimulationSample& s : sim.samples) {
    out << s.t;
    for (const auto& p : s.robots) out << ',' << p.x() << ',' << p.y() << ',' << p.z();
    out << ',' << s.centre.x() << ',' << s.centre.y() << ',' << s.centre.z() << '\n';
  }
  return out.str();
}

}  // namespace cliffhop::simulation
