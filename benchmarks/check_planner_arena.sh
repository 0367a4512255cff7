#!/usr/bin/env bash
# The planner benchmark's logs load in Planner Arena's ompl_benchmark_statistics (Debian's
# ompl-demos): run bench_planners briefly, build the database, count its runs and planners.
#   check_planner_arena.sh BENCH_PLANNERS OUT_DIR
set -euo pipefail
bench=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
"$bench" --runs 1 --time 1 --out "$out" > "$out/table.txt"
cat "$out/table.txt"
logs=("$out"/*.log)
[ ${#logs[@]} -eq 3 ] || { echo "expected 3 logs, got ${#logs[@]}"; exit 1; }
ompl_benchmark_statistics "${logs[@]}" -d "$out/arena.db" > /dev/null
/usr/bin/python3 - "$out/arena.db" <<'PY'
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
runs = c.execute("select count(*) from runs").fetchone()[0]
planners = {r[0] for r in c.execute("select name from plannerConfigs")}
want = {"control_StanceSearch", "control_RRT", "control_KPIECE1", "control_SST", "control_EST", "control_PDST"}
print(f"arena.db: {runs} runs, planners {sorted(planners)}")
assert runs == 18, runs
assert want <= planners, planners - want
solved = c.execute("select count(*) from runs r join plannerConfigs p on r.plannerid = p.id "
                   "where p.name = 'control_StanceSearch' and r.solved = 1").fetchone()[0]
assert solved == 3, f"the stance search solved {solved} of 3 climbs"
PY
