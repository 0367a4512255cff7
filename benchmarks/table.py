#!/usr/bin/env python3
"""The table of benchmarks/run: one run's results, side by side, with the ratios against the
anchors computed from the same run.

Reads the results directory benchmarks/run fills: one Google Benchmark JSON per binary
(bench_*.json, --benchmark_out), the ompl::tools::Benchmark logs of bench_planners
(--planners DIR, *.log) and, when present, climb_cliff.json (climb_cliff --json). Prints, in
order: the machine (CPU model, cores, load), the build (type, compiler, flags, git commit),
every benchmark (time per iteration, the median where repeated, and its counters), the planners
on each climb (success rate, median time, hops and cost), and the ratios:

  hop         Ipopt / NLopt time and propellant on the same hop (bench_hop)
  integrator  ours / Boost.Odeint time at equal error, ours at tol against Odeint at 2 tol, and
              the ratio of their errors (bench_integrator)
  planners    each planner's median time (and hops, cost) / StanceSearch's on the same climb
  montecarlo  trials/s per core of each load model / the shared model's at the same N
  terrain     height field / FCL time of the same query (bench_terrain)

Ratios use CPU time. Nothing is asserted about the values: a missing benchmark leaves its rows
out. --json FILE writes the same content machine-readably.

  table.py --results DIR [--planners DIR] [--arena TEXT] [--build-dir DIR] [--source-dir DIR]
           [--load-start "L1 L5 L15"] [--json FILE]
"""

import argparse
import glob
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys

# ---------------------------------------------------------------------------------------------
# Inputs


def load_google_benchmarks(results):
    """Rows {binary, name, real_time, cpu_time, time_unit, repetitions, counters} from every
    Google Benchmark JSON in results; the median aggregate where a benchmark was repeated (or
    the median of its repetitions when only those were reported)."""
    rows, contexts = [], {}
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "family_index",
            "per_family_instance_index", "aggregate_name", "aggregate_unit", "error_occurred",
            "error_message"}
    for path in sorted(glob.glob(os.path.join(results, "*.json"))):
        try:
            with open(path) as f:
                j = json.load(f)
        except (OSError, ValueError):
            continue
        if "benchmarks" not in j or "context" not in j:
            continue
        binary = os.path.basename(path)[:-5]
        contexts[binary] = j.get("context", {})
        runs, medians, order = {}, {}, []
        for b in j["benchmarks"]:
            key = re.sub(r"/repeats:\d+$", "", b.get("run_name", b["name"]))
            if key not in order:
                order.append(key)
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    medians[key] = b
            else:
                runs.setdefault(key, []).append(b)
        for key in order:
            reps = runs.get(key, [])
            if key in medians:
                b = medians[key]
                n = b.get("repetitions", len(reps))
            elif reps:
                n = len(reps)
                b = dict(reps[0])
                for k in ("real_time", "cpu_time"):
                    b[k] = statistics.median(r[k] for r in reps)
                for k, v in reps[0].items():
                    if k not in skip and isinstance(v, (int, float)):
                        b[k] = statistics.median(r[k] for r in reps if k in r)
            else:
                continue
            if b.get("error_occurred"):
                continue
            rows.append({
                "binary": binary,
                "name": key,
                "real_time": b["real_time"],
                "cpu_time": b["cpu_time"],
                "time_unit": b.get("time_unit", "ns"),
                "repetitions": n,
                "counters": {k: v for k, v in b.items()
                             if k not in skip and isinstance(v, (int, float))},
            })
    return rows, contexts


def parse_ompl_log(path):
    """One ompl::tools::Benchmark log: {experiment, max_time, runs_per_planner, planners: [{name,
    runs: [{property: value}]}]}, values as strings ('' for none), enums by name."""
    with open(path) as f:
        lines = f.read().split("\n")
    exp = {"experiment": "", "max_time": None, "runs_per_planner": None, "planners": []}
    enums = {}
    i = 0

    def take_block(i):  # skip <<<| ... |>>>
        while i < len(lines) and lines[i] != "|>>>":
            i += 1
        return i + 1

    while i < len(lines):
        line = lines[i]
        if line.startswith("Experiment "):
            exp["experiment"] = line[len("Experiment "):]
        elif line == "<<<|":
            i = take_block(i)
            continue
        elif line.endswith(" seconds per run"):
            exp["max_time"] = float(line.split()[0])
        elif line.endswith(" runs per planner"):
            exp["runs_per_planner"] = int(line.split()[0])
        elif re.fullmatch(r"\d+ enum types?", line):
            for k in range(int(line.split()[0])):
                parts = lines[i + 1 + k].split("|")
                enums[parts[0]] = parts[1:]
            i += 1 + int(line.split()[0])
            continue
        elif re.fullmatch(r"\d+ planners", line):
            i += 1
            for _ in range(int(line.split()[0])):
                planner = {"name": lines[i], "runs": []}
                i += 1
                n_common = int(lines[i].split()[0])
                i += 1 + n_common
                n_props = int(lines[i].split()[0])
                props = [lines[i + 1 + k] for k in range(n_props)]
                i += 1 + n_props
                n_runs = int(lines[i].split()[0])
                i += 1
                for _ in range(n_runs):
                    values = [v.strip() for v in lines[i].split(";")]
                    run = {}
                    for p, v in zip(props, values):
                        name, _, kind = p.rpartition(" ")
                        if kind == "ENUM" and v and name in enums and v.isdigit():
                            v = enums[name][int(v)]
                        run[name] = v
                    planner["runs"].append(run)
                    i += 1
                while i < len(lines) and lines[i] != ".":  # progress properties
                    i += 1
                i += 1
                exp["planners"].append(planner)
            continue
        i += 1
    return exp


def planner_rows(log_dir):
    rows, meta = [], {}
    for path in sorted(glob.glob(os.path.join(log_dir, "*.log"))):
        exp = parse_ompl_log(path)
        meta = {"max_time_s": exp["max_time"], "runs_per_planner": exp["runs_per_planner"]}
        for p in exp["planners"]:
            runs = p["runs"]
            exact = [r for r in runs if r.get("status") == "Exact solution"]

            def med(key, among):
                v = [float(r[key]) for r in among if r.get(key, "") not in ("", "nan", "inf")]
                return statistics.median(v) if v else None

            rows.append({
                "climb": exp["experiment"],
                "planner": p["name"].removeprefix("control_"),
                "runs": len(runs),
                "success": len(exact) / len(runs) if runs else 0.0,
                "time_s": med("time", runs),
                "hops": med("solution segments", exact),
                "cost": med("solution cost", exact),
                "log": os.path.basename(path),
            })
    return rows, meta


# ---------------------------------------------------------------------------------------------
# The machine and the build


def machine(load_start):
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        with open("/proc/loadavg") as f:
            load_end = " ".join(f.read().split()[:3])
    except OSError:
        load_end = ""
    return {"host": platform.node(), "cpu": cpu, "cores": os.cpu_count(),
            "load_start": load_start or "", "load_end": load_end,
            "kernel": platform.release()}


def cmake_cache(build_dir):
    cache = {}
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
            for line in f:
                m = re.match(r"([A-Za-z0-9_]+):[A-Z_]+=(.*)", line.strip())
                if m:
                    cache[m.group(1)] = m.group(2)
    except OSError:
        pass
    return cache


def build_info(build_dir, source_dir, contexts):
    cache = cmake_cache(build_dir) if build_dir else {}
    btype = cache.get("CMAKE_BUILD_TYPE", "")
    compiler = cache.get("CMAKE_CXX_COMPILER", "")
    version = ""
    for path in glob.glob(os.path.join(build_dir or ".", "CMakeFiles", "*", "CMakeCXXCompiler.cmake")):
        with open(path) as f:
            text = f.read()
        cid = re.search(r'set\(CMAKE_CXX_COMPILER_ID "([^"]*)"\)', text)
        ver = re.search(r'set\(CMAKE_CXX_COMPILER_VERSION "([^"]*)"\)', text)
        version = " ".join(x.group(1) for x in (cid, ver) if x)
    flags = " ".join(x for x in (cache.get("CMAKE_CXX_FLAGS", ""),
                                 cache.get("CMAKE_CXX_FLAGS_" + btype.upper(), "")) if x)
    options = {k: v for k, v in cache.items()
               if k.startswith("CLIFFHOP_") and v in ("ON", "OFF") and not k.endswith("_DIR")}
    commit = ""
    if source_dir:
        try:
            commit = subprocess.run(["git", "-C", source_dir, "rev-parse", "--short=12", "HEAD"],
                                    capture_output=True, text=True, check=True).stdout.strip()
            dirty = subprocess.run(["git", "-C", source_dir, "status", "--porcelain",
                                    "--untracked-files=no"],
                                   capture_output=True, text=True, check=True).stdout.strip()
            if dirty:
                commit += " + uncommitted changes"
        except (OSError, subprocess.CalledProcessError):
            pass
    gb = next(iter(contexts.values()), {})
    return {"build_dir": build_dir or "", "build_type": btype, "compiler": compiler,
            "compiler_version": version, "flags": flags, "options": options, "commit": commit,
            "google_benchmark_build": gb.get("library_build_type", ""),
            "date": gb.get("date", "")}


# ---------------------------------------------------------------------------------------------
# Ratios against the anchors, all from this run


def ratios(rows, planners):
    out = []
    by = {(r["binary"], r["name"]): r for r in rows}

    def add(anchor, name, ratio, detail):
        if ratio is not None and math.isfinite(ratio):
            out.append({"anchor": anchor, "name": name, "ratio": ratio, "detail": detail})

    def cpu_us(r):
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[r["time_unit"]]
        return r["cpu_time"] * scale

    # Hop optimisation: Ipopt against NLopt on the same hop.
    for hop in ("Mars127", "MarsSlanted"):
        ip, nl = by.get(("bench_hop", "BM_Ipopt" + hop)), by.get(("bench_hop", "BM_Nlopt" + hop))
        if ip and nl:
            add("hop", f"Ipopt/NLopt time, {hop}", cpu_us(ip) / cpu_us(nl),
                f"{cpu_us(ip) / 1e3:.4g} ms / {cpu_us(nl) / 1e3:.4g} ms")
            pi, pn = ip["counters"].get("propellant_g"), nl["counters"].get("propellant_g")
            if pi and pn:
                add("hop", f"Ipopt/NLopt propellant, {hop}", pi / pn, f"{pi:.6g} g / {pn:.6g} g")
    # The integrator against Boost.Odeint at equal error: ours at tol, Odeint at 2 tol.
    for r in rows:
        m = re.fullmatch(r"(\w+)/Cliffhop/tol([0-9.e+-]+)", r["name"])
        if r["binary"] != "bench_integrator" or not m:
            continue
        tol = float(m.group(2))
        for o in rows:
            mo = re.fullmatch(re.escape(m.group(1)) + r"/OdeintDense/tol([0-9.e+-]+)", o["name"])
            if o["binary"] == "bench_integrator" and mo and math.isclose(float(mo.group(1)),
                                                                           2 * tol, rel_tol=1e-6):
                eo, ec = o["counters"].get("err"), r["counters"].get("err")
                err = f", err {ec:.3g} / {eo:.3g}" if eo and ec else ""
                add("integrator", f"ours/Odeint time, {m.group(1)} tol {tol:g}",
                    cpu_us(r) / cpu_us(o), f"{cpu_us(r):.4g} us / {cpu_us(o):.4g} us{err}")
    # Planners: each against the stance search on the same climb.
    ref = {p["climb"]: p for p in planners if p["planner"] == "StanceSearch"}
    for p in planners:
        s = ref.get(p["climb"])
        if not s or p is s or not p["time_s"] or not s["time_s"]:
            continue
        if not p["success"]:  # its time is the time limit: no ratio
            out.append({"anchor": "planners", "name": f"{p['planner']}/StanceSearch time, "
                        f"{p['climb']}", "ratio": None,
                        "detail": f"no exact solution in {p['runs']} runs ({p['time_s']:.3g} s)"})
            continue
        detail = f"{p['time_s']:.3g} s / {s['time_s']:.3g} s, success {p['success']:.0%}"
        if p["hops"] and s["hops"]:
            detail += f", hops {p['hops']:g} / {s['hops']:g}"
        if p["cost"] and s["cost"]:
            detail += f", cost x{p['cost'] / s['cost']:.3g}"
        add("planners", f"{p['planner']}/StanceSearch time, {p['climb']}",
            p["time_s"] / s["time_s"], detail)
    # Monte Carlo: trials/s per core of each model against the shared model at the same N.
    for r in rows:
        m = re.fullmatch(r"BM_(Tethered|Dynamic)Trials30Spines/(\d+)", r["name"])
        if r["binary"] != "bench_montecarlo" or not m:
            continue
        s = by.get(("bench_montecarlo", f"BM_Trials30Spines/{m.group(2)}"))
        a, b = r["counters"].get("trials/s/core"), s and s["counters"].get("trials/s/core")
        if a and b:
            add("montecarlo", f"{m.group(1).lower()}/shared trials/s, N={m.group(2)}", a / b,
                f"{a / 1e6:.3g} M/s / {b / 1e6:.3g} M/s")
    for r in rows:
        if r["binary"] == "bench_montecarlo" and r["name"].startswith("BM_Trials30Spines/"):
            t = r["counters"].get("trials/s/core")
            if t:
                out.append({"anchor": "montecarlo", "name": f"shared trials/s, {r['name'][3:]}",
                            "ratio": None, "value": t, "detail": f"{t / 1e6:.3g} M trials/s/core"})
    # Terrain queries: the height field against FCL on the same query.
    for q in ("Collision", "Clearance"):
        h, f = by.get(("bench_terrain", f"BM_{q}HeightField")), by.get(("bench_terrain", f"BM_{q}Fcl"))
        if h and f:
            add("terrain", f"height field/FCL time, {q.lower()}", cpu_us(h) / cpu_us(f),
                f"{cpu_us(h):.4g} us / {cpu_us(f):.4g} us")
    return out


# ---------------------------------------------------------------------------------------------
# Output


def fmt_time(r):
    return f'{r["real_time"]:.4g} {r["time_unit"]}', f'{r["cpu_time"]:.4g} {r["time_unit"]}'


def fmt_counters(c):
    return ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in c.items())


def print_table(cols, rows, file):
    w = [max([len(c)] + [len(r[i]) for r in rows]) for i, c in enumerate(cols)]
    print("  ".join(c.ljust(w[i]) for i, c in enumerate(cols)).rstrip(), file=file)
    for r in rows:
        print("  ".join(v.ljust(w[i]) for i, v in enumerate(r)).rstrip(), file=file)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--results", required=True)
    ap.add_argument("--planners")
    ap.add_argument("--arena", default="")
    ap.add_argument("--build-dir")
    ap.add_argument("--source-dir")
    ap.add_argument("--load-start")
    ap.add_argument("--json")
    a = ap.parse_args()

    rows, contexts = load_google_benchmarks(a.results)
    planners, pmeta = planner_rows(a.planners) if a.planners else ([], {})
    mach = machine(a.load_start)
    build = build_info(a.build_dir, a.source_dir, contexts)
    rat = ratios(rows, planners)
    climb = None
    try:
        with open(os.path.join(a.results, "climb_cliff.json")) as f:
            climb = json.load(f)
    except (OSError, ValueError):
        pass

    o = sys.stdout
    print(f"== machine: {mach['host']}, {mach['cpu']}, {mach['cores']} cores, load "
          f"{mach['load_start']} at the start, {mach['load_end']} at the end", file=o)
    opts = " ".join(f"{k}={v}" for k, v in build["options"].items())
    print(f"== build: {build['build_type']} in {build['build_dir']}, {build['compiler']} "
          f"({build['compiler_version']}), flags '{build['flags']}', {opts}; commit "
          f"{build['commit']}; {build['date']}", file=o)
    print("\n== benchmarks (Google Benchmark; per iteration, the median where repeated)", file=o)
    print_table(["binary", "benchmark", "real", "cpu", "reps", "counters"],
                [[r["binary"], r["name"], *fmt_time(r), str(r["repetitions"]),
                  fmt_counters(r["counters"])] for r in rows], o)
    if planners:
        print(f"\n== planners (bench_planners, ompl::tools::Benchmark: {pmeta['runs_per_planner']} "
              f"runs of at most {pmeta['max_time_s']:g} s; logs in {a.planners}; Planner Arena: "
              f"{a.arena or 'not checked'})", file=o)
        ref = {p["climb"]: p for p in planners if p["planner"] == "StanceSearch"}

        def vs(p):
            s = ref.get(p["climb"])
            ok = s and p["success"] and p["time_s"] and s["time_s"]
            return f"{p['time_s'] / s['time_s']:.3g}" if ok else "-"

        print_table(["climb", "planner", "success", "time [s]", "hops", "cost [kg]",
                     "time/StanceSearch"],
                    [[p["climb"], p["planner"], f"{p['success']:.0%}",
                      f"{p['time_s']:.3g}" if p["time_s"] is not None else "-",
                      f"{p['hops']:g}" if p["hops"] is not None else "-",
                      f"{p['cost']:.4g}" if p["cost"] is not None else "-", vs(p)]
                     for p in planners], o)
    if climb:
        print(f"\n== climb_cliff (one run, {climb.get('goal_m')} m on the default cliff): "
              f"{climb.get('height_climbed_m', 0):.4g} m planned, validated "
              f"{climb.get('validated')} (simulated to {climb.get('simulated_height_m', 0):.4g} m), "
              f"{climb.get('total_wall_s', 0):.3g} s wall, {climb.get('total_cpu_s', 0):.3g} s CPU "
              f"(target {climb.get('target_s')} s)", file=o)
        print_table(["phase", "wall [s]", "cpu [s]", "result"],
                    [[p["name"], f"{p['wall_s']:.3g}", f"{p['cpu_s']:.3g}", p["result"]]
                     for p in climb.get("phases", [])], o)
    print("\n== ratios against the anchors (this run, CPU time)", file=o)
    print_table(["anchor", "ratio", "what", "detail"],
                [[r["anchor"], f"{r['ratio']:.3f}" if r["ratio"] is not None else "-", r["name"],
                  r["detail"]] for r in rat], o)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"machine": mach, "build": build, "benchmarks": rows,
                       "planners": planners, "planner_runs": pmeta, "planner_arena": a.arena,
                       "climb_cliff": climb, "ratios": rat}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
