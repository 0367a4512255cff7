#!/usr/bin/env bash
# benchmarks/run's table (table.py) on a few tiny real runs: one hop of bench_hop (Ipopt and
# NLopt), one pair of bench_integrator (ours at tol, Odeint at 2 tol), one row of Monte Carlo
# per load model, and the planner logs of the planner_arena test when it has left them. Checks
# the sections, rows and ratio columns are there; never the values (no timing asserts).
#   test_table.sh BENCH_DIR SOURCE_DIR BUILD_DIR OUT_DIR
set -euo pipefail
bench=$1
src=$2
build=$3
out=$4
rm -rf "$out"
mkdir -p "$out"
q=(--benchmark_min_time=0.001 --benchmark_out_format=json)
"$bench/bench_hop" "${q[@]}" --benchmark_filter='^BM_(Ipopt|Nlopt)Mars127/' \
  --benchmark_out="$out/bench_hop.json" >/dev/null
"$bench/bench_integrator" "${q[@]}" --benchmark_filter='^Hop/(Cliffhop/tol1e-09|OdeintDense/tol2e-09)$' \
  --benchmark_out="$out/bench_integrator.json" >/dev/null
"$bench/bench_montecarlo" "${q[@]}" --benchmark_filter='^BM_(Tethered)?Trials30Spines/2$' \
  --benchmark_out="$out/bench_montecarlo.json" >/dev/null
planners=()
arena=$bench/planner-arena-test
if compgen -G "$arena/*.log" >/dev/null; then planners=(--planners "$arena" --arena "test"); fi
python3 "$src/benchmarks/table.py" --results "$out" --build-dir "$build" --source-dir "$src" \
  --load-start "$(cut -d' ' -f1-3 /proc/loadavg)" ${planners[@]+"${planners[@]}"} \
  --json "$out/table.json" | tee "$out/table.txt"
python3 - "$out/table.json" "$out/table.txt" "${#planners[@]}" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
text = open(sys.argv[2]).read()
for section in ("== machine:", "== build:", "== benchmarks", "== ratios against the anchors"):
    assert section in text, section
for key in ("cpu", "cores", "load_start", "load_end"):
    assert j["machine"][key] not in (None, ""), key
for key in ("build_type", "compiler", "flags", "commit"):
    assert j["build"][key], key
names = {(r["binary"], r["name"]) for r in j["benchmarks"]}
for want in [("bench_hop", "BM_IpoptMars127"), ("bench_hop", "BM_NloptMars127"),
             ("bench_integrator", "Hop/Cliffhop/tol1e-09"),
             ("bench_integrator", "Hop/OdeintDense/tol2e-09"),
             ("bench_montecarlo", "BM_Trials30Spines/2"),
             ("bench_montecarlo", "BM_TetheredTrials30Spines/2")]:
    assert want in names, want
ratios = {r["name"]: r for r in j["ratios"]}
for want in ("Ipopt/NLopt time, Mars127", "Ipopt/NLopt propellant, Mars127",
             "ours/Odeint time, Hop tol 1e-09", "tethered/shared trials/s, N=2"):
    assert want in ratios and ratios[want]["ratio"] > 0, want
    assert want in text, want
assert "err" in ratios["ours/Odeint time, Hop tol 1e-09"]["detail"]
if sys.argv[3] != "0":
    assert "== planners" in text
    climbs = {p["climb"] for p in j["planners"]}
    assert len(climbs) == 3, climbs
    assert {p["planner"] for p in j["planners"]} >= {"StanceSearch", "RRT", "KPIECE1", "SST", "EST", "PDST"}
    assert any(r["anchor"] == "planners" for r in j["ratios"])
    for p in j["planners"]:
        assert 0.0 <= p["success"] <= 1.0 and p["runs"] > 0, p
print("table: %d benchmarks, %d planner rows, %d ratios" % (len(j["benchmarks"]), len(j["planners"]), len(j["ratios"])))
PY
