// Cliffs at the scale of real ones: a generated 100 m x 1000 m cliff (1.45 M grip sites) is
// loaded and planned on, against the default 20 m x 300 m cliff and against the big cliff's own
// 20 m x 300 m corner (Terrain::window: the same rock, so the same climb). Targets: the big
// cliff loads in at most 1 s and 300 MB, and the same climb plans on it within 10 % of its time
// on 20 m x 300 m. Each measurement runs in a process of its own (fork), so its peak memory is
// its own (wait4's ru_maxrss), not the generator's. Not a Google Benchmark: one run is a
// minute, most of it generating the big cliff (kept in --dir between runs).
//
//   big_cliff [--dir DIR] [--width M] [--height M] [--goal M] [--runs N] [--json]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cliffhop/cliffhop.hpp"
#include "cliffhop/core/format.hpp"

namespace {

using namespace cliffhop;
namespace fs = std::filesystem;

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What a child process measured, written to the parent through a pipe.
struct Measured {
  double load_s{0.0};  // Terrain::load [s]
  double plan_s{0.0};  // ClimbPlanner construction and plan [s]
  int hops{0};
  int solved{0};
  double peak_mb{0.0};        // the child's peak resident memory [MB]
  double propellant_kg{0.0};  // the plan's, every robot's summed [kg]
};

// Runs \p job in a child process; its peak memory from wait4.
template <class Job>
Measured inChild(Job job) {
  int fd[2];
  if (pipe(fd) != 0) {
    std::perror("big_cliff: pipe");
    std::exit(1);
  }
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("big_cliff: fork");
    std::exit(1);
  }
  if (pid == 0) {
    close(fd[0]);
    int code = 0;
    Measured m;
    try {
      m = job();
    } catch (const std::exception& e) {
      std::cerr << "big_cliff: " << e.what() << "\n";
      code = 1;
    }
    const ssize_t n = write(fd[1], &m, sizeof(m));
    close(fd[1]);
    _exit(n == static_cast<ssize_t>(sizeof(m)) ? code : 1);
  }
  close(fd[1]);
  Measured m;
  const ssize_t n = read(fd[0], &m, sizeof(m));
  close(fd[0]);
  int status = 0;
  rusage u{};
  wait4(pid, &status, 0, &u);
  if (n != static_cast<ssize_t>(sizeof(m)) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "big_cliff: a measurement failed\n";
    std::exit(1);
  }
  m.peak_mb = static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
  return m;
}

// Generates the cliff \p spec into \p path unless it is there (in a child: its memory is not
// the measurements').
void ensureCliff(const fs::path& path, const TerrainSpec& spec) {
  if (fs::exists(path)) return;
  std::cerr << "big_cliff: generating " << spec.width_m << " m x " << spec.height_m << " m into "
            << path << " ...\n";
  (void)inChild([&] {
    const auto t0 = std::chrono::steady_clock::now();
    Terrain t = Terrain::generate(spec);
    t.save(path);
    Measured m;
    m.load_s = since(t0);
    return m;
  });
}

Measured loadOnly(const fs::path& path) {
  return inChild([&] {
    const auto t0 = std::chrono::steady_clock::now();
    const Terrain t = Terrain::load(path);
    Measured m;
    m.load_s = since(t0);
    m.hops = static_cast<int>(t.cliff()->sites().size());
    return m;
  });
}

Measured loadAndPlan(const fs::path& path, double goal) {
  return inChild([&] {
    const planner::Scenario s = planner::defaultScenario();
    auto t0 = std::chrono::steady_clock::now();
    const Terrain t = Terrain::load(path, s.microspines);
    Measured m;
    m.load_s = since(t0);
    t0 = std::chrono::steady_clock::now();
    ClimbPlanner planner(s, t);
    PlanRequest request;
    request.goal_height_m = goal;
    const PlanResult r = planner.plan(request);
    m.plan_s = since(t0);
    m.hops = static_cast<int>(r.plan.hops.size());
    m.solved = r.solved() ? 1 : 0;
    for (const planner::PlannedHop& h : r.plan.hops) m.propellant_kg += h.propellant;
    return m;
  });
}

}  // namespace

int main(int argc, char** argv) {
  fs::path dir = fs::temp_directory_path() / "cliffhop-big-cliff";
  TerrainSpec big;
  big.width_m = 100.0;
  big.height_m = 1000.0;
  double goal = 20.0;
  int runs = 3;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto number = [&](double& v) {
      if (i + 1 >= argc || !(std::atof(argv[i + 1]) > 0.0)) {
        std::cerr << "big_cliff: " << a << " needs a number > 0\n";
        std::exit(2);
      }
      v = std::atof(argv[++i]);
    };
    if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--width") {
      number(big.width_m);
    } else if (a == "--height") {
      number(big.height_m);
    } else if (a == "--goal") {
      number(goal);
    } else if (a == "--runs") {
      double r = 0.0;
      number(r);
      runs = static_cast<int>(r);
    } else if (a == "--json") {
      json = true;
    } else {
      std::cerr << "big_cliff: unknown option '" << a
                << "'\nusage: big_cliff [--dir DIR] [--width M] [--height M] [--goal M] "
                   "[--runs N] [--json]\n";
      return 2;
    }
  }
  if (goal > 280.0 || goal > big.height_m - 20.0) {
    std::cerr << "big_cliff: --goal must leave 20 m of both cliffs above it, got " << goal << "\n";
    return 2;
  }
  fs::create_directories(dir);
  const std::string tag =
      formatNumber(big.width_m) + "x" + formatNumber(big.height_m) + "-seed" + "1";
  const fs::path big_path = dir / ("cliff-" + tag + ".bt");
  const fs::path small_path = dir / "cliff-default.bt";
  ensureCliff(big_path, big);
  ensureCliff(small_path, TerrainSpec{});
  // The big cliff's corner the size of the default cliff, where the formation starts.
  const TerrainSpec corner_spec;
  const fs::path corner_path = dir / ("cliff-" + tag + "-corner.bt");
  if (!fs::exists(corner_path)) {
    (void)inChild([&] {
      Terrain::load(big_path)
          .window(0.0, corner_spec.width_m, 0.0, corner_spec.height_m)
          .save(corner_path);
      return Measured{};
    });
  }

  // The best of a few runs of each: the machine is shared.
  const auto best = [&](auto measure) {
    Measured b = measure();
    for (int k = 1; k < runs; ++k) {
      const Measured m = measure();
      if (m.load_s + m.plan_s < b.load_s + b.plan_s) b = m;
    }
    return b;
  };
  const Measured load = best([&] { return loadOnly(big_path); });
  const Measured on_big = best([&] { return loadAndPlan(big_path, goal); });
  const Measured on_small = best([&] { return loadAndPlan(small_path, goal); });
  const Measured on_corner = best([&] { return loadAndPlan(corner_path, goal); });
  const double ratio = on_big.plan_s / on_small.plan_s;
  const double same_rock = on_big.plan_s / on_corner.plan_s;
  const bool same_plan =
      on_big.hops == on_corner.hops && on_big.propellant_kg == on_corner.propellant_kg;

  if (json) {
    nlohmann::ordered_json j;
    j["big_cliff"] = {{"width_m", big.width_m},
                      {"height_m", big.height_m},
                      {"sites", load.hops},
                      {"load_s", load.load_s},
                      {"load_peak_mb", load.peak_mb}};
    const auto climb = [&](const Measured& m) {
      return nlohmann::ordered_json{{"load_s", m.load_s},
                                    {"plan_s", m.plan_s},
                                    {"solved", m.solved != 0},
                                    {"hops", m.hops},
                                    {"peak_mb", m.peak_mb}};
    };
    j["goal_m"] = goal;
    j["on_big"] = climb(on_big);
    j["on_default"] = climb(on_small);
    j["on_corner"] = climb(on_corner);
    j["plan_time_ratio"] = ratio;
    j["same_rock_plan_time_ratio"] = same_rock;
    j["same_plan"] = same_plan;
    j["targets"] = {{"load_s", 1.0}, {"load_peak_mb", 300.0}, {"same_rock_plan_time_ratio", 1.1}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("Cliff of %s m x %s m: %d grip sites\n", formatNumber(big.width_m).c_str(),
              formatNumber(big.height_m).c_str(), load.hops);
  std::printf("  load: %.3f s, peak %.0f MB          (targets: 1 s, 300 MB)\n", load.load_s,
              load.peak_mb);
  std::printf("The default scenario's %s m climb (best of %d):\n", formatNumber(goal).c_str(),
              runs);
  std::printf("  %-22s %8s %8s %6s %9s\n", "cliff", "load [s]", "plan [s]", "hops", "peak [MB]");
  std::printf("  %-22s %8.3f %8.3f %6d %9.0f%s\n", "20 m x 300 m (default)", on_small.load_s,
              on_small.plan_s, on_small.hops, on_small.peak_mb,
              on_small.solved ? "" : "  not solved");
  std::printf("  %-22s %8.3f %8.3f %6d %9.0f%s\n", "its 20 m x 300 m corner", on_corner.load_s,
              on_corner.plan_s, on_corner.hops, on_corner.peak_mb,
              on_corner.solved ? "" : "  not solved");
  std::printf("  %-22s %8.3f %8.3f %6d %9.0f%s\n", (tag + "").c_str(), on_big.load_s, on_big.plan_s,
              on_big.hops, on_big.peak_mb, on_big.solved ? "" : "  not solved");
  std::printf("  plan time on the big cliff / on its corner: %.3f (target: at most 1.1); %s\n",
              same_rock,
              same_plan ? "the same plan"
                        : "not the same plan: the search on the big cliff went beyond the corner");
  std::printf("  plan time on the big cliff / on the default (other rock): %.3f\n", ratio);
  return 0;
}
