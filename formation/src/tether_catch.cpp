#include "cliffhop/formation/tether_catch.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/dynamics/integrator.hpp"

namespace cliffhop::formation {

namespace {

using State = Eigen::VectorXd;
using Dense = dynamics::DopriDenseOutput<State>;

constexpr int kSamplesPerStep = 8;

/// The equations of motion of the free nodes (falling robots and the light hub), with the
/// anchored robots fixed. State: positions of the free nodes, then their velocities.
class CatchSystem {
 public:
  CatchSystem(const TetherNetwork& net, RobotMask falling, double robot_mass, double gravity,
              double hub_mass, std::vector<Eigen::Vector3d> start_nodes)
      : net_(net), weight_(robot_mass * gravity), nodes_(std::move(start_nodes)) {
    block_of_.assign(static_cast<std::size_t>(net.nodes()), -1);
    auto add = [&](int node, double mass) {
      block_of_[static_cast<std::size_t>(node)] = static_cast<int>(node_of_.size());
      node_of_.push_back(node);
      inv_mass_.push_back(1.0 / mass);
      gravity_.push_back(node == 0 ? 0.0 : gravity);
    };
    if (net.hasHub()) add(0, hub_mass);
    for (int r = 0; r < net.robots(); ++r) {
      if (contains(falling, r))
        add(r + 1, robot_mass);
      else
        anchors_.push_back(r);
    }
    vel_.assign(nodes_.size(), Eigen::Vector3d::Zero());
    force_.assign(nodes_.size(), Eigen::Vector3d::Zero());
    const auto edges = net.edges();
    for (std::size_t e = 0; e < edges.size(); ++e) {
      if (block_of_[static_cast<std::size_t>(edges[e][0])] >= 0 ||
          block_of_[static_cast<std::size_t>(edges[e][1])] >= 0) {
        moving_edges_.push_back(e);
      }
    }
  }

  [[nodiscard]] Eigen::Index size() const { return static_cast<Eigen::Index>(6 * node_of_.size()); }
  [[nodiscard]] const std::vector<int>& anchors() const { return anchors_; }
  [[nodiscard]] const std::vector<std::size_t>& movingEdges() const { return moving_edges_; }

  [[nodiscard]] State initialState() const {
    State x = State::Zero(size());
    for (std::size_t b = 0; b < node_of_.size(); ++b) {
      x.segment<3>(static_cast<Eigen::Index>(3 * b)) =
          nodes_[static_cast<std::size_t>(node_of_[b])];
    }
    return x;
  }

  /// Writes the free nodes' positions and velocities from \p x into the node arrays.
  void unpack(const State& x) {
    const auto f = static_cast<Eigen::Index>(3 * node_of_.size());
    for (std::size_t b = 0; b < node_of_.size(); ++b) {
      const auto i = static_cast<std::size_t>(node_of_[b]);
      nodes_[i] = x.segment<3>(static_cast<Eigen::Index>(3 * b));
      vel_[i] = x.segment<3>(f + static_cast<Eigen::Index>(3 * b));
    }
  }

  /// Tether forces on every node for the unpacked state.
  void tetherForces() {
    for (auto& f : force_) f.setZero();
    const auto edges = net_.edges();
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto a = static_cast<std::size_t>(edges[e][0]);
      const auto b = static_cast<std::size_t>(edges[e][1]);
      const Eigen::Vector3d d = nodes_[b] - nodes_[a];
      const double len = d.norm();
      if (!(len > net_.params().rest_length)) continue;
      const double rate = d.dot(vel_[b] - vel_[a]) / len;
      const double t = net_.tension(len, rate);
      if (t == 0.0) continue;
      const Eigen::Vector3d pull = (t / len) * d;
      force_[a] += pull;
      force_[b] -= pull;
    }
  }

  void rhs(const State& x, State& dx) {
    unpack(x);
    tetherForces();
    const auto f = static_cast<Eigen::Index>(3 * node_of_.size());
    for (std::size_t b = 0; b < node_of_.size(); ++b) {
      const auto i = static_cast<std::size_t>(node_of_[b]);
      const auto o = static_cast<Eigen::Index>(3 * b);
      dx.segment<3>(o) = x.segment<3>(f + o);
      Eigen::Vector3d acc = inv_mass_[b] * force_[i];
      acc.z() -= gravity_[b];
      dx.segment<3>(f + o) = acc;
    }
  }

  /// Length and lengthening rate of tether \p e in state \p x.
  std::pair<double, double> lengthAndRate(const State& x, std::size_t e) {
    unpack(x);
    const auto edges = net_.edges();
    const auto a = static_cast<std::size_t>(edges[e][0]);
    const auto b = static_cast<std::size_t>(edges[e][1]);
    const Eigen::Vector3d d = nodes_[b] - nodes_[a];
    const double len = d.norm();
    return {len, len > 0.0 ? d.dot(vel_[b] - vel_[a]) / len : 0.0};
  }

  /// Wall force of every anchor (in anchors() order) and tether tensions, state \p x.
  void loads(const State& x, std::vector<Eigen::Vector3d>& wall, std::vector<double>& tensions) {
    unpack(x);
    tetherForces();
    wall.resize(anchors_.size());
    for (std::size_t j = 0; j < anchors_.size(); ++j) {
      wall[j] =
          force_[static_cast<std::size_t>(anchors_[j] + 1)] + Eigen::Vector3d(0.0, 0.0, -weight_);
    }
    tensions.resize(net_.edges().size());
    for (std::size_t e = 0; e < tensions.size(); ++e) {
      tensions[e] = net_.tether(e, nodes_, vel_).tension;
    }
  }

  [[nodiscard]] const std::vector<Eigen::Vector3d>& nodes() const { return nodes_; }

 private:
  const TetherNetwork& net_;
  double weight_;
  std::vector<Eigen::Vector3d> nodes_;
  std::vector<Eigen::Vector3d> vel_;
  std::vector<Eigen::Vector3d> force_;
  std::vector<int> node_of_;
  std::vector<int> block_of_;
  std::vector<double> inv_mass_;
  std::vector<double> gravity_;
  std::vector<int> anchors_;
  std::vector<std::size_t> moving_edges_;
};

/// Largest load of one anchor seen so far, with the step it was seen in.
struct AnchorPeak {
  double load{-1.0};
  double time{0.0};
  Eigen::Vector3d wall{Eigen::Vector3d::Zero()};
  std::optional<Dense> step;  // the step of the largest sample, for the refinement
  bool pending{false};        // the largest sample is in the step being sampled
  double lo{0.0};             // bracket of the largest sample within that step
  double hi{0.0};
};

/// How long a catch is followed when the options leave it open: the fall from the top of the
/// stance to its bottom and a tether's length per free node, and three periods of a robot on
/// one tether.
double defaultCatchDuration(const TetherNetwork& net, std::size_t states, double robot_mass,
                            double gravity) {
  const TetherParams& p = net.params();
  double z_lo = std::numeric_limits<double>::infinity();
  double z_hi = -z_lo;
  for (const auto& s : net.stance()) {
    z_lo = std::min(z_lo, s.z());
    z_hi = std::max(z_hi, s.z());
  }
  const double free_nodes = static_cast<double>(states) / 6.0;  // 6 states per free node
  const double h = (z_hi - z_lo) + p.max_length * free_nodes;
  return std::sqrt(2.0 * h / gravity) + 3.0 * 2.0 * kPi * std::sqrt(robot_mass / p.stiffness);
}

/// What an event of the catch is.
enum class CatchEvent { kTaut, kClamp, kStop };

/// Events: taut/slack, the tension-only clamp (with damping) and the stop, per moving tether.
void addTetherEvents(CatchSystem& sys, const TetherParams& p,
                     std::vector<dynamics::Event<State>>& events, std::vector<CatchEvent>& kinds) {
  for (std::size_t e : sys.movingEdges()) {
    events.push_back(
        {.g = [&sys, e, &p](
                  double, const State& x) { return sys.lengthAndRate(x, e).first - p.rest_length; },
         .direction = dynamics::EventDirection::kBoth,
         .terminal = true,
         .name = "taut/slack"});
    kinds.push_back(CatchEvent::kTaut);
    if (p.damping > 0.0) {
      events.push_back({.g =
                            [&sys, e, &p](double, const State& x) {
                              const auto [len, rate] = sys.lengthAndRate(x, e);
                              return p.stiffness * (len - p.rest_length) + p.damping * rate;
                            },
                        .direction = dynamics::EventDirection::kBoth,
                        .terminal = true,
                        .name = "tension clamp"});
      kinds.push_back(CatchEvent::kClamp);
    }
    events.push_back(
        {.g = [&sys, e, &p](
                  double, const State& x) { return sys.lengthAndRate(x, e).first - p.max_length; },
         .direction = dynamics::EventDirection::kRising,
         .terminal = true,
         .name = "stop"});
    kinds.push_back(CatchEvent::kStop);
  }
}

/// Where \p f is largest in [a, b] (golden-section search; \p f unimodal there).
template <class F>
double goldenSectionMax(F&& f, double a, double b) {
  constexpr double kInvPhi = 0.6180339887498949;
  double c = b - kInvPhi * (b - a);
  double d = a + kInvPhi * (b - a);
  double fc = f(c);
  double fd = f(d);
  for (int it = 0; it < 60 && (b - a) > 1e-13 * std::max(1.0, std::abs(b)); ++it) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - kInvPhi * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + kInvPhi * (b - a);
      fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

/// An anchor's load as CatchOptions::unit_grip measures it: its utilisation times its shear.
double anchorLoad(const GripCapacity& grip, const Eigen::Vector3d& wall) {
  return grip.utilisation(wall) * grip.shear;
}

/// The result before the catch is flown: the per-robot and per-tether arrays zeroed, and each
/// anchor's load in the equilibrium \p settled the catch settles to.
CatchResult startResult(const TetherNetwork& net, RobotMask falling, const StaticsSolution& settled,
                        const GripCapacity& grip) {
  CatchResult out;
  out.falling = falling;
  const auto nr = static_cast<std::size_t>(net.robots());
  out.peak_load.assign(nr, 0.0);
  out.peak_time.assign(nr, 0.0);
  out.peak_wall_force.assign(nr, Eigen::Vector3d::Zero());
  out.static_load.assign(nr, 0.0);
  out.peak_tension.assign(net.edges().size(), 0.0);
  for (int r = 0; r < net.robots(); ++r) {
    if (!contains(falling, r)) {
      out.static_load[static_cast<std::size_t>(r)] =
          anchorLoad(grip, settled.wall_forces[static_cast<std::size_t>(r)]);
    }
  }
  return out;
}

/// The peaks of a catch: every tether's largest tension and every anchor's largest load over
/// kSamplesPerStep samples of each step's dense output, then each anchor's refined by a
/// golden-section search on the step of its largest sample. Counts the steps too.
class PeakTracker {
 public:
  PeakTracker(CatchSystem& sys, const GripCapacity& grip, CatchResult& out)
      : sys_(sys), grip_(grip), out_(out), peaks_(sys.anchors().size()), xs_(sys.size()) {}

  /// The state \p x at time \p t, in \p step (null at the start) within [lo, hi] of it.
  void sample(double t, const State& x, const Dense* step, double lo, double hi) {
    sys_.loads(x, wall_, tensions_);
    for (std::size_t e = 0; e < tensions_.size(); ++e) {
      out_.peak_tension[e] = std::max(out_.peak_tension[e], tensions_[e]);
    }
    for (std::size_t j = 0; j < peaks_.size(); ++j) {
      const double load = anchorLoad(grip_, wall_[j]);
      AnchorPeak& pk = peaks_[j];
      if (load > pk.load) {
        pk.load = load;
        pk.time = t;
        pk.wall = wall_[j];
        pk.pending = step != nullptr;
        pk.lo = lo;
        pk.hi = hi;
        if (!step) pk.step.reset();
      }
    }
  }

  /// An accepted step of the integrator.
  void observe(const Dense& step) {
    const double t0 = step.tStart();
    ++out_.steps;
    // A sliver of a step (next to an event) holds nothing new, and its times are not resolved
    // to the dense output's precision (t / h near 1 / epsilon): skip it.
    if (std::abs(step.tEnd() - t0) <= 1e-6 * std::max(1.0, std::abs(t0))) return;
    const double dt = (step.tEnd() - t0) / kSamplesPerStep;
    for (int j = 1; j <= kSamplesPerStep; ++j) {
      const double t = j == kSamplesPerStep ? step.tEnd() : t0 + j * dt;
      step.evaluate(t, xs_);
      sample(t, xs_, &step, t0 + (j - 1) * dt, j == kSamplesPerStep ? t : t + dt);
    }
    for (auto& pk : peaks_) {
      if (pk.pending) pk.step = step;  // one copy a step, reusing the storage
      pk.pending = false;
    }
  }

  /// Refine each anchor's peak on the dense output of its step and write the peaks into the
  /// result. The refinement unpacks its own states into the system: unpack the final state
  /// again afterwards.
  void finish() {
    const std::vector<int>& anchors = sys_.anchors();
    for (std::size_t j = 0; j < anchors.size(); ++j) {
      AnchorPeak& pk = peaks_[j];
      if (pk.step) refine(j);
      const auto r = static_cast<std::size_t>(anchors[j]);
      out_.peak_load[r] = pk.load;
      out_.peak_time[r] = pk.time;
      out_.peak_wall_force[r] = pk.wall;
    }
  }

 private:
  void refine(std::size_t j) {
    AnchorPeak& pk = peaks_[j];
    const Dense& step = *pk.step;
    auto f = [&](double tt) {
      step.evaluate(tt, xs_);
      sys_.loads(xs_, wall_, tensions_);
      return anchorLoad(grip_, wall_[j]);
    };
    const double tm =
        goldenSectionMax(f, std::max(step.tStart(), pk.lo), std::min(step.tEnd(), pk.hi));
    const double fm = f(tm);
    if (fm > pk.load) {
      pk.load = fm;
      pk.time = tm;
      pk.wall = wall_[j];
    }
  }

  CatchSystem& sys_;
  const GripCapacity& grip_;
  CatchResult& out_;
  std::vector<AnchorPeak> peaks_;  // in sys_.anchors() order
  std::vector<Eigen::Vector3d> wall_;
  std::vector<double> tensions_;
  State xs_;  // scratch state of the samples
};

/// Fly the catch to \p t_end, restarting at every switch of a tether's force law, until a
/// tether reaches its stop or the integration fails; \p peaks sees every step. Sets the
/// status, segments, taut time and duration of \p out and returns the final state.
State integrateCatch(CatchSystem& sys, const TetherParams& p, const CatchOptions& options,
                     double t_end, PeakTracker& peaks, CatchResult& out) {
  std::vector<dynamics::Event<State>> events;
  std::vector<CatchEvent> kinds;
  addTetherEvents(sys, p, events, kinds);
  auto observer = [&peaks](const Dense& step) { peaks.observe(step); };
  auto rhs = [&sys](double, const State& x, State& dx) { sys.rhs(x, dx); };

  dynamics::Dopri5<State> dopri(options.integrator);
  double t = 0.0;
  State x = sys.initialState();
  peaks.sample(0.0, x, nullptr, 0.0, 0.0);
  out.status = CatchStatus::kCaught;
  while (t < t_end) {
    if (out.segments >= options.max_segments) {
      out.status = CatchStatus::kIntegrationFailed;
      break;
    }
    ++out.segments;
    auto res = dopri.integrate(rhs, t, x, t_end, std::span<const dynamics::Event<State>>(events),
                               observer);
    t = res.t;
    x = res.x;
    if (res.status == dynamics::IntegrationStatus::kEvent) {
      const CatchEvent kind = kinds[res.events.back().index];
      if (kind == CatchEvent::kStop) {
        out.status = CatchStatus::kTetherAtStop;
        break;
      }
      if (kind == CatchEvent::kTaut && std::isnan(out.taut_time)) out.taut_time = t;
      continue;
    }
    if (res.status != dynamics::IntegrationStatus::kReachedEnd) {
      out.status = CatchStatus::kIntegrationFailed;
    }
    break;
  }
  out.duration = t;
  return x;
}

}  // namespace

void CatchOptions::validate() const {
  if (!(std::isfinite(hub_mass_fraction) && hub_mass_fraction > 0.0)) {
    throw InputError("must be > 0, got " + formatNumber(hub_mass_fraction), "hub_mass_fraction");
  }
  if (!(std::isfinite(duration) && duration >= 0.0)) {
    throw InputError("must be >= 0 s, got " + formatNumber(duration), "duration");
  }
  if (max_segments < 1) {
    throw InputError("must be > 0, got " + std::to_string(max_segments), "max_segments");
  }
  if (!(unit_grip.shear > 0.0 && std::isfinite(unit_grip.shear))) {
    throw InputError("must be finite and > 0 N, got " + formatNumber(unit_grip.shear),
                     "unit_grip.shear");
  }
  if (!(unit_grip.pull_off > 0.0)) {
    throw InputError("must be > 0 N, got " + formatNumber(unit_grip.pull_off),
                     "unit_grip.pull_off");
  }
  if (!(unit_grip.cone >= 0.0)) {
    throw InputError("must be >= 0, got " + formatNumber(unit_grip.cone), "unit_grip.cone");
  }
  dynamics::validate(integrator);
}

const char* toString(CatchStatus s) noexcept {
  switch (s) {
    case CatchStatus::kCaught:
      return "caught";
    case CatchStatus::kTetherAtStop:
      return "tether_at_stop";
    case CatchStatus::kIntegrationFailed:
      return "integration_failed";
    case CatchStatus::kNoAnchors:
      return "no_anchors";
  }
  return "?";
}

CatchResult simulateCatch(const TetherNetwork& net, RobotMask falling, double robot_mass,
                          double gravity, const CatchOptions& options) {
  options.validate();
  const int robots = net.robots();
  falling &= allRobots(robots);
  // Where the catch starts: the hub at the fully anchored equilibrium; and where it settles.
  const StaticsSolution stance = solveStatics(net, allRobots(robots), robot_mass, gravity);
  const StaticsSolution settled =
      solveStatics(net, allRobots(robots) & ~falling, robot_mass, gravity);
  CatchResult out = startResult(net, falling, settled, options.unit_grip);
  if ((allRobots(robots) & ~falling) == 0) {
    out.status = CatchStatus::kNoAnchors;
    out.final_nodes = stance.nodes;
    return out;
  }

  CatchSystem sys(net, falling, robot_mass, gravity, options.hub_mass_fraction * robot_mass,
                  stance.nodes);
  const double t_end = options.duration > 0.0
                           ? options.duration
                           : defaultCatchDuration(net, sys.size(), robot_mass, gravity);
  PeakTracker peaks(sys, options.unit_grip, out);
  const State x = integrateCatch(sys, net.params(), options, t_end, peaks, out);
  peaks.finish();
  sys.unpack(x);
  out.final_nodes = sys.nodes();
  return out;
}

}  // namespace cliffhop::formation
