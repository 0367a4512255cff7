#!/usr/bin/env bash
# The planner benchmark's logs load in Planner Arena's ompl_benchmark_statistics (Debian's
# ompl-demos): run bench_planners briefly, build the database, count its runs and planners.
#   check_planner_arena.sh BENCH_PLANNERS OUT_DIR
# Or check the logs a run of bench_planners left in LOG_DIR (RUNS runs per planner and climb;
# benchmarks/run): they load, with every run and planner, into LOG_DIR/arena.db.
#   check_planner_arena.sh --logs LOG_DIR RUNS
set -euo pipefail
if [ "$1" = --logs ]; then
  out=$2
  runs=$3
  solved_all=0
else
  bench=$1
  out=$2
  runs=1
  solved_all=1
  rm -rf "$out"
  mkdir -p "$out"
  "$bench" --runs 1 --time 1 --out "$out" > "$out/table.txt"
  cat "$out/table.txt"
fi
logs=("$out"/*.log)
[ ${#logs[@]} -eq 3 ] || { echo "expected 3 logs, got ${#logs[@]}"; exit 1; }
rm -f "$out/arena.db"
ompl_benchmark_statistics "${logs[@]}" -d "$out/arena.db" > /dev/null
/usr/bin/python3 - "$out/arena.db" "$runs" "$solved_all" <<'PY'
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
runs_per = int(sys.argv[2])
runs = c.execute("select count(*) from runs").fetchone()[0]
planners = {r[0] for r in c.execute("select name from plannerConfigs")}
want = {"control_StanceSearch", "control_RRT", "control_KPIECE1", "control_SST", "control_EST", "control_PDST"}
print(f"arena.db: {runs} runs, planners {sorted(planners)}")
assert runs == 3 * len(want) * runs_per, runs
assert want <= planners, planners - want
if sys.argv[3] == "1":
    solved = c.execute("select count(*) from runs r join plannerConfigs p on r.plannerid = p.id "
                       "where p.name = 'control_StanceSearch' and r.solved = 1").fetchone()[0]
    assert solved == 3, f"the stance search solved {solved} of 3 climbs"
PY
