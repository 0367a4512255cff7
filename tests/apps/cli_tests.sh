#!/usr/bin/env bash
# The cliffhop command as a user and a script see it: help, version, exit codes, messages that
# name file, line and key, the JSON round trip, and output files that are never half-written.
# Usage: CLIFFHOP=path/to/cliffhop cli_tests.sh SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/test_env.sh"

check() {  # check NAME COMMAND...: the command must succeed
  local name=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
# run EXPECTED_CODE ARGS...: runs cliffhop, stores stdout/stderr in $tmp/out, $tmp/err
run() {
  local want=$1; shift
  "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "  cliffhop $* exited $got, expected $want; stderr: $(head -c 400 "$tmp/err")"
    return 1
  fi
}
has() { grep -qF -- "$1" "$2" || { echo "  '$1' not in $2: $(head -c 400 "$2")"; return 1; }; }

# Help and version.
check "help" run 0 --help
check "help lists params" has "params" "$tmp/out"
check "help explains exit codes" has "2 bad input" "$tmp/out"
check "params help" run 0 params --help
check "params help explains --scenario" has "--scenario" "$tmp/out"
check "version" run 0 --version
check "version text" has "cliffhop 0." "$tmp/out"
check "no subcommand is bad usage" run 2
check "unknown subcommand" run 2 fly
check "unknown option" run 2 params --jsn
check "unknown option named" has "--jsn" "$tmp/err"

# The parameter table and the JSON round trip.
check "params table" run 0 params
check "table has units" has "robot.thruster.isp_s" "$tmp/out"
check "params json" run 0 params --json
cp "$tmp/out" "$tmp/p1.json"
check "json is one object" python3 -c "import json,sys; d=json.load(open('$tmp/p1.json')); assert d['robot']['mass_kg']==3.0 and d['body']['name']=='mars'"
check "json fed back" run 0 params --scenario "$tmp/p1.json" --json
check "json round trip identical" cmp -s "$tmp/p1.json" "$tmp/out"
check "yaml out" run 0 params --yaml --out "$tmp/p.yaml"
check "yaml fed back" run 0 params --scenario "$tmp/p.yaml" --json
check "yaml round trip identical" cmp -s "$tmp/p1.json" "$tmp/out"
check "params markdown" run 0 params --markdown
check "markdown row: unit, bounds, default" has '| `robot.thruster.isp_s` | s | > 0 | `340.2` |' "$tmp/out"
check "markdown choice lists its names" has 'one of: uniform, inverse_square' "$tmp/out"
check "markdown of a scenario" run 0 params --markdown --scenario "$src/examples/phobos-3.yaml"
check "markdown of a scenario shows its values" has '| `body.name` | - | - | `phobos` |' "$tmp/out"
check "markdown excludes json" run 2 params --markdown --json
for f in "$src"/examples/*.yaml; do
  check "example $(basename "$f")" run 0 params --scenario "$f" --json
done

# Bad input: exit 2, a message naming file, line and key, nothing written.
printf 'robot:\n  diameter_m: 0.3\n  mass_kgg: 3\n' >"$tmp/typo.yaml"
check "typo exits 2" run 2 params --scenario "$tmp/typo.yaml"
check "typo names file:line and key" has "typo.yaml:3: 'robot.mass_kgg' is not a known key (did you mean 'mass_kg'?)" "$tmp/err"
printf 'robot:\n  mass_kg: -3\n' >"$tmp/neg.yaml"
check "negative mass exits 2" run 2 params --scenario "$tmp/neg.yaml"
check "negative mass message" has "neg.yaml:2: 'robot.mass_kg' must be > 0 kg, got -3" "$tmp/err"
printf 'microspines:\n  friction: [0.2, .nan]\n' >"$tmp/nan.yaml"
check "nan exits 2" run 2 params --scenario "$tmp/nan.yaml"
check "nan message" has "'microspines.friction' must be in (0, 1]" "$tmp/err"
printf 'robot: {mass_kg: [1, 2\n' >"$tmp/broken.yaml"
check "broken yaml exits 2" run 2 params --scenario "$tmp/broken.yaml"
check "broken yaml message" has "is not valid YAML" "$tmp/err"
check "missing file exits 2" run 2 params --scenario "$tmp/none.yaml"
check "missing file message" has "none.yaml: no such scenario file" "$tmp/err"
check "bad scenario writes nothing" run 2 params --scenario "$tmp/neg.yaml" --out "$tmp/never.yaml"
check "no file left" test ! -e "$tmp/never.yaml"
check "unwritable out exits 2" run 2 params --yaml --out "$tmp/no/such/dir/p.yaml"
check "unwritable out message" has "does not exist" "$tmp/err"

# Monte Carlo probability of formation failure (Figs. 12-13).
check "help lists montecarlo" run 0 --help
check "help names montecarlo" has "montecarlo" "$tmp/out"
check "montecarlo help" run 0 montecarlo --help
check "montecarlo help explains --spines" has "--spines" "$tmp/out"
check "montecarlo table" run 0 montecarlo --robots 2 --failing 1 --spines 12-16 --trials 20000 --seed 5
check "montecarlo table has critical" has "Critical spines" "$tmp/out"
check "montecarlo json" run 0 montecarlo --robots 2,6 --failing 1 --spines 1-40 --trials 20000 --seed 5 --threads 2 --json --csv "$tmp/mc.csv"
cp "$tmp/out" "$tmp/mc1.json"
check "montecarlo json keys and critical 14" python3 -c "
import json
d = json.load(open('$tmp/mc1.json'))
assert set(['rows', 'critical_spines', 'model', 'seed', 'capacity_distribution', 'body']) <= set(d), d.keys()
assert d['model'] == 'shared' and d['seed'] == 5 and d['body'] == 'mars'
assert d['capacity_distribution']['name'] == 'uniform'
assert len(d['rows']) == 80
for r in d['rows']:
    assert set(['robots', 'failing', 'spines', 'trials', 'p_fail', 'ci_low', 'ci_high']) <= set(r)
    assert 0 <= r['ci_low'] <= r['p_fail'] <= r['ci_high'] <= 1
crit = {(c['robots'], c['failing']): c['spines'] for c in d['critical_spines']}
assert crit == {(2, 1): 14, (6, 1): 8}, crit
"
check "montecarlo csv written" has "robots,failing,spines,trials,failures,p_fail,ci_low,ci_high" "$tmp/mc.csv"
check "montecarlo csv rows" test "$(wc -l <"$tmp/mc.csv")" -eq 81
check "montecarlo same counts on 1 thread" run 0 montecarlo --robots 2,6 --failing 1 --spines 1-40 --trials 20000 --seed 5 --threads 1 --json
check "montecarlo thread count does not change the answer" cmp -s "$tmp/mc1.json" "$tmp/out"
check "montecarlo json stdout only json" python3 -c "import json; json.load(open('$tmp/out'))"
check "montecarlo bad range exits 2" run 2 montecarlo --spines 40-1
check "montecarlo bad range message" has "'--spines' range '40-1' runs backwards" "$tmp/err"
check "montecarlo bad list exits 2" run 2 montecarlo --robots 2,x
check "montecarlo bad list message" has "'--robots' must be a range a-b or a list" "$tmp/err"
check "montecarlo robots out of range" run 2 montecarlo --robots 2-9
check "montecarlo robots message" has "'--robots' must be in 2-8, got 9" "$tmp/err"
check "montecarlo failing too many" run 2 montecarlo --robots 2 --failing 2
check "montecarlo failing message" has "'--failing' must be less than the number of robots" "$tmp/err"
check "montecarlo zero trials" run 2 montecarlo --trials 0
check "montecarlo trials message" has "'--trials'" "$tmp/err"
check "montecarlo unknown model" run 2 montecarlo --model sharde
check "montecarlo unknown model message" has "got 'sharde'" "$tmp/err"
check "montecarlo unknown body" run 2 montecarlo --body pluto
check "montecarlo unknown body message" has "'--body'" "$tmp/err"
check "montecarlo moon" run 0 montecarlo --body moon --robots 2 --spines 5-10 --trials 2000 --json
check "montecarlo moon echoed" has '"body": "moon"' "$tmp/out"
check "montecarlo unwritable csv exits 2" run 2 montecarlo --robots 2 --spines 14 --trials 100 --csv "$tmp/no/such/dir/mc.csv"

# cliffhop hop: the headline hop against the closed form, JSON keys, exit codes.
check "hop help" run 0 hop --help
check "hop help has units" has "[m]" "$tmp/out"
check "hop json" run 0 hop --rise 1.27 --json
check "hop json keys" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ["body", "rise_m", "propellant_kg", "flight_time_s", "burn_time_s", "impulsive_bound_kg",
          "solver", "status", "wall_time_s", "cross_check", "validation"]:
    assert k in d, k
assert d["status"] == "optimal" and d["body"] == "mars"
assert abs(d["propellant_kg"] - 0.005) < 5e-5, d["propellant_kg"]        # the paper's 5 g
assert abs(d["flight_time_s"] - 1.5) < 0.01, d["flight_time_s"]          # in 1.5 s
assert abs(d["closed_form"]["difference_percent"]) < 0.5
assert d["propellant_kg"] > d["impulsive_bound_kg"]
assert abs(d["cross_check"]["difference_percent"]) < 0.5
assert d["validation"]["landing_error_m"] < 0.01
PY
check "hop trajectory csv" run 0 hop --rise 1.0 --across 0.5 --trajectory "$tmp/traj.csv"
check "trajectory header" has "t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,mass_kg,thrust_x_n" "$tmp/traj.csv"
check "trajectory has quaternion and wheels" has "qw,qx,qy,qz,wheel_x_rad_s" "$tmp/traj.csv"
check "hop along the ground (Fig. 3 top)" run 0 hop --ground --across 2 --touchdown-speed 3 --json
check "ground hop agrees and lands" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['surface']=='ground' and abs(d['cross_check']['difference_percent'])<0.5 and d['validation']['landing_error_m']<0.01 and d['propellant_kg']>d['impulsive_bound_kg'], d"
check "hop with nlopt primary" run 0 hop --rise 1.27 --solver nlopt --json
check "nlopt primary named" has '"solver": "nlopt-slsqp"' "$tmp/out"
check "hop weak thruster exits 3" run 3 hop --rise 1.0 --thrust-max 10 --json
check "weak thruster says why" has "thrust-to-weight" "$tmp/out"
check "hop bad solver exits 2" run 2 hop --rise 1 --solver cplex
check "hop missing rise exits 2" run 2 hop
check "hop negative mass exits 2" run 2 hop --rise 1 --mass -3
check "hop negative mass named" has "'--mass' must be > 0 kg, got -3" "$tmp/err"
check "hop nan rise exits 2" run 2 hop --rise nan
check "hop unknown body exits 2" run 2 hop --rise 1 --body vulcan
check "hop unknown body named" has "'--body' names no known body: 'vulcan'" "$tmp/err"

# cliffhop reach: Fig. 4, every body, escape flagged.
check "reach json" run 0 reach --json
check "reach every body" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
names = [b["body"] for b in d["bodies"]]
assert names == ["mars", "moon", "ceres", "phobos", "earth"], names
mars = d["bodies"][0]
assert abs(mars["rise_m"] - 1.27) < 0.005 and abs(mars["flight_time_s"] - 1.5) < 0.01
assert all(not b["escapes"] for b in d["bodies"])
PY
check "reach phobos escape" run 0 reach --body phobos --propellant-kg 0.05 --json
check "escape flagged" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['escapes'] and d['rise_m'] is None"
check "reach too much propellant exits 2" run 2 reach --propellant-kg 5

# cliffhop budget: the paper's 254 m in 1200 s, then the mass-aware count.
check "budget json" run 0 budget --json
check "budget is the paper's" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['climb_m']==254.0 and abs(d['time_s']-1200)<1 and d['hops_per_robot']==200, d; assert d['mass_aware']['climb_m']>d['climb_m']"
check "budget two at once" run 0 budget --hop-at-once 2 --json
check "budget two at once halves time" python3 -c "import json; d=json.load(open('$tmp/out')); assert abs(d['time_s']-600)<1, d['time_s']"
check "budget all hopping exits 2" run 2 budget --hop-at-once 4
check "budget all hopping named" has "'--hop-at-once' must be in [1, 3]" "$tmp/err"
check "budget weak throttle exits 3" run 3 budget --throttle 0.5
check "budget bad accounting exits 2" run 2 budget --accounting optimistic

# cliffhop budget, optimised (analysis/gait_optimizer.hpp): longer hops at full thrust climb
# farther on the same propellant, up to the longest hop whose stances hold; what binds.
check "budget optimised json" run 0 budget --json
cp "$tmp/out" "$tmp/budget.json"
check "budget optimised beats the paper's gait" python3 - "$tmp/out" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
assert d["climb_m"] == 254.0 and abs(d["time_s"] - 1200) < 1, d["climb_m"]  # the paper's, unchanged
o, aware = d["optimised"], d["mass_aware"]["climb_m"]
assert d["given_gait_valid"] and o["feasible"] and o["throttle"] == 1.0, o
assert 1.27 < o["hop_rise_m"] <= o["rise_bound_m"] + 1e-12, o
assert o["climb_m"] > 1.2 * aware and o["contingency_margin"] >= 1.0, o
assert abs(d["gain_m"] - (o["climb_m"] - aware)) < 1e-9 and abs(d["gain_percent"] - 100 * d["gain_m"] / aware) < 1e-9
assert abs(d["gain_over_first_hop_count_m"] - (o["climb_m"] - 254.0)) < 1e-9
assert "thrust_limit" in o["binding"] and o["rise_bound_limit"] in o["binding"], o["binding"]
assert len(o["binding_text"]) == len(o["binding"])
# Every hop-at-once tried; the chosen one climbs highest.
per = d["optimised_per_gait"]
assert [g["hop_at_once"] for g in per] == [1, 2, 3]
assert all(g["climb_m"] <= o["climb_m"] + 1e-9 for g in per if g["feasible"])
# The climb lasts as long as the propellant, whatever the hop: (Isp g0 / g) ln(m0 / m_end) a group.
groups = math.ceil(4 / o["hop_at_once"])
assert abs(o["time_s"] - groups * 340.2 * 9.80665 / 3.71 * math.log(3.0 / o["final_mass_kg"])) < 1e-6 * o["time_s"]
PY
check "budget optimised text" run 0 budget
check "budget text shows the paper's gait first" has "first hop (paper)  254" "$tmp/out"
check "budget text shows the optimum" has "farther than the given gait counted the same way" "$tmp/out"
check "budget text names what binds" has "thrust limit: full thrust" "$tmp/out"
check "budget no-optimise" run 0 budget --no-optimise --json
check "budget no-optimise has only the paper's gait" python3 -c "import json; d=json.load(open('$tmp/out')); assert 'optimised' not in d and 'gain_m' not in d and d['climb_m']==254.0"
check "budget bad wall spines exits 2" run 2 budget --wall-spines 0
check "budget bad wall spines named" has "--wall-spines" "$tmp/err"
check "budget bad contingency margin exits 2" run 2 budget --contingency-margin 0.5
check "budget bad contingency margin named" has "--contingency-margin" "$tmp/err"
check "budget careful" run 0 budget --contingency-margin 1.5 --json
check "budget careful keeps the margin and climbs no higher" python3 - "$tmp/out" "$tmp/budget.json" <<'PY'
import json, sys
d, free = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
o = d["optimised"]
assert o["contingency_margin"] >= 1.5 and o["climb_m"] <= free["optimised"]["climb_m"], o
assert all(g["contingency_margin"] >= 1.5 for g in d["optimised_per_gait"] if g["feasible"])
PY
check "budget weak grips" run 0 budget --wall-spines 20 --json
check "budget weak grips: the contingency binds" python3 -c "import json; d=json.load(open('$tmp/out')); o=d['optimised']; assert o['rise_bound_limit']=='contingency' and 'contingency' in o['binding'] and o['hop_at_once']==1, o"
# The fixed-gait planner (its own stances on a 1 cm grid, every hop by Ipopt) agrees with the
# bound: a centimetre inside it climbs, a centimetre beyond it is stuck (exit 3).
read -r rise_in rise_out k_best < <(python3 -c "import json, math; o=json.load(open('$tmp/budget.json'))['optimised']; b=o['rise_bound_m']; print(math.floor(b*100)/100 - 0.01, math.ceil(b*100)/100 + 0.01, o['hop_at_once'])")
check "plan inside the optimised bound climbs" run 0 plan --planner fixed-gait --hop-rise "$rise_in" --hop-at-once "$k_best" --goal-height 5
check "plan beyond the optimised bound is stuck" run 3 plan --planner fixed-gait --hop-rise "$rise_out" --hop-at-once "$k_best" --goal-height 5

# cliffhop montecarlo --model tethered|dynamic: per-anchor loads from the tether statics and
# the dynamic catch, with the cascade; on the stiff pretensioned X of the example.
taut="$src/examples/mars-4-taut-x.yaml"
check "montecarlo tethered" run 0 montecarlo --scenario "$taut" --model tethered --robots 2-4 --failing 1,2 --spines 1-40 --trials 4000 --json
check "montecarlo tethered answer" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["model"] == "tethered" and d["grip"] == "isotropic", d["model"]
crit = {(c["robots"], c["failing"]): c["spines"] for c in d["critical_spines"]}
assert crit[(2, 1)] == 14, crit  # two robots: one anchor holds 2 m g, as in the shared model
assert crit[(4, 1)] > 9 and crit[(3, 2)] >= 22, crit  # unequal loads need more than shared
PY
cp "$tmp/out" "$tmp/tethered.json"
check "montecarlo tethered on 1 thread" run 0 montecarlo --scenario "$taut" --model tethered --robots 2-4 --failing 1,2 --spines 1-40 --trials 4000 --json --threads 1
check "montecarlo tethered thread count does not change the answer" cmp -s "$tmp/tethered.json" "$tmp/out"
check "montecarlo dynamic" run 0 montecarlo --scenario "$taut" --model dynamic --robots 2,4 --spines 10,40,80,120 --trials 2000 --json
check "montecarlo dynamic needs more spines" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["model"] == "dynamic"
p = {(r["robots"], r["spines"]): r["p_fail"] for r in d["rows"]}
# Two robots: 101 N of snatch on robot 2 when robot 1 falls, 53 N the other way round.
assert p[(2, 10)] == 1.0 and p[(2, 40)] == 0.5 and p[(2, 80)] == 0.0, p
assert p[(4, 10)] == 1.0 and p[(4, 120)] == 0.0, p
PY
check "montecarlo hooks" run 0 montecarlo --scenario "$taut" --model tethered --grip hooks --robots 4 --spines 40 --trials 1000 --json
check "montecarlo hooks let go of the X" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['rows'][0]['p_fail'] > 0.2 and d['grip'] == 'hooks', d['rows']"
check "montecarlo isotropic" run 0 montecarlo --scenario "$taut" --model tethered --robots 4 --spines 40 --trials 1000 --json
check "montecarlo isotropic holds the X" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['rows'][0]['p_fail'] == 0.0, d['rows']"
check "montecarlo bad grip exits 2" run 2 montecarlo --model tethered --grip velcro
check "montecarlo bad grip named" has "'--grip' must be isotropic or hooks, got 'velcro'" "$tmp/err"
cat >"$tmp/ring.yaml" <<'YAML'
tethers:
  topology: ring
YAML
check "montecarlo over-stretched ring exits 2" run 2 montecarlo --model tethered --scenario "$tmp/ring.yaml" --robots 6 --trials 100
check "montecarlo over-stretched ring named" has "'--robots' the scenario has no tether network of 6 robots" "$tmp/err"

# Terrain: generate, import, info; bad octrees, clouds and sizes exit 2 and write nothing.
check "help lists terrain" run 0 --help
check "help names terrain" has "terrain" "$tmp/out"
check "terrain needs a subcommand" run 2 terrain
check "terrain generate help" run 0 terrain generate --help
check "terrain generate help explains --resolution" has "--resolution" "$tmp/out"
check "terrain generate small" run 0 terrain generate --out "$tmp/c.bt" --width 6 --height 12 --rating-spines 24 --seed 3 --json
cp "$tmp/out" "$tmp/gen.json"
check "terrain generate wrote octree and sites" test -s "$tmp/c.bt" -a -s "$tmp/c.sites"
check "terrain generate json" python3 -c "
import json
d = json.load(open('$tmp/gen.json'))
assert d['resolution_m'] == 0.1 and d['grip_sites'] > 300 and 0 < d['usable_grip_sites'] <= d['grip_sites']
assert [round(v, 6) for v in d['bounds_m']['min']][0::2] == [0, 0] and round(d['bounds_m']['max'][2], 6) == 12
assert len(d['region_classes']) == 4 and d['region_classes'][3]['name'] == 'slab'
"
check "terrain octree is an OctoMap file" has "# Octomap OcTree binary file" "$tmp/c.bt"
check "terrain info" run 0 terrain info "$tmp/c.bt"
check "terrain info table" has "usable grip sites" "$tmp/out"
check "terrain info json" run 0 terrain info "$tmp/c.bt" --json
check "terrain info json keys" python3 -c "
import json
d = json.load(open('$tmp/out'))
for k in ['bounds_m', 'resolution_m', 'occupied_voxels', 'grip_sites', 'usable_grip_sites', 'memory_bytes', 'holding_force_n']:
    assert k in d, k
assert set(d['bounds_m']) == {'min', 'max'} and len(d['bounds_m']['min']) == 3
g = json.load(open('$tmp/gen.json'))
assert d['grip_sites'] == g['grip_sites'] and d['occupied_voxels'] == g['occupied_voxels']
assert d['holding_force_n']['mean'] > 0 and d['memory_bytes'] > 0
"
check "terrain same seed same file" run 0 terrain generate --out "$tmp/c2.bt" --width 6 --height 12 --rating-spines 24 --seed 3
check "terrain generation is deterministic" cmp -s "$tmp/c.bt" "$tmp/c2.bt"
check "terrain crop" run 0 terrain crop "$tmp/c.bt" --x 1,4 --z 2,9 --out "$tmp/crop.bt" --json
check "terrain crop json" python3 -c "
import json
d = json.load(open('$tmp/out'))
g = json.load(open('$tmp/gen.json'))
lo, hi = d['bounds_m']['min'], d['bounds_m']['max']
assert 1 - 0.1 <= lo[0] and hi[0] <= 4 + 0.1 and 2 - 0.1 <= lo[2] and hi[2] <= 9 + 0.1, d['bounds_m']
assert 0 < d['grip_sites'] < g['grip_sites'] and 0 < d['occupied_voxels'] < g['occupied_voxels'], d
"
check "terrain crop reads back" run 0 terrain info "$tmp/crop.bt" --json
check "terrain crop whole is the terrain" run 0 terrain crop "$tmp/c.bt" --out "$tmp/whole.bt" --json
check "terrain crop whole keeps every site" python3 -c "
import json
d = json.load(open('$tmp/out')); g = json.load(open('$tmp/gen.json'))
assert d['grip_sites'] == g['grip_sites'] and d['occupied_voxels'] == g['occupied_voxels'], (d, g)
"
check "terrain crop inverted exits 2" run 2 terrain crop "$tmp/c.bt" --x 4,1 --out "$tmp/bad.bt"
check "terrain crop inverted names --x" has "--x" "$tmp/err"
check "terrain crop inverted writes nothing" test ! -e "$tmp/bad.bt" -a ! -e "$tmp/bad.sites"
check "terrain crop outside exits 2" run 2 terrain crop "$tmp/c.bt" --z 40,50 --out "$tmp/bad.bt"
check "terrain crop outside names --z" has "--z" "$tmp/err"
check "terrain generate .ot" run 0 terrain generate --out "$tmp/c.ot" --width 4 --height 6 --rating-spines 8
check "terrain info .ot" run 0 terrain info "$tmp/c.ot" --json
check "terrain info real scan" run 0 terrain info "$src/tests/data/octomap-fr079-corridor.bt" --json
check "terrain real scan resolution" has '"resolution_m": 0.08' "$tmp/out"
{ echo "# a wall"; for i in $(seq 0 59); do for k in $(seq 0 79); do echo "0.$((i % 10))$i $(( (i * k) % 7 ))e-3 $k.$((i % 10))"; done; done; } >"$tmp/wall.xyz"
check "terrain import xyz" run 0 terrain import "$tmp/wall.xyz" --out "$tmp/w.bt" --resolution 0.2 --json
check "terrain import json" python3 -c "import json; d = json.load(open('$tmp/out')); assert d['resolution_m'] == 0.2 and d['grip_sites'] > 0, d"
python3 -c "
import struct
n = 400
with open('$tmp/wall.ply', 'wb') as f:
    f.write(b'ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nend_header\n' % n)
    for i in range(n):
        f.write(struct.pack('<fff', (i % 20) * 0.1, 0.0, (i // 20) * 0.1))
with open('$tmp/short.ply', 'wb') as f:
    f.write(b'ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nend_header\n' % n)
    f.write(struct.pack('<fff', 1, 2, 3) * 10)
"
check "terrain import binary ply" run 0 terrain import "$tmp/wall.ply" --out "$tmp/p.bt"
# Bad input: exit 2, a clear message, no file.
check "terrain zero resolution exits 2" run 2 terrain generate --out "$tmp/bad.bt" --resolution 0
check "terrain zero resolution message" has "'--resolution' must be in (0, 10] m, got 0" "$tmp/err"
check "terrain negative width exits 2" run 2 terrain generate --out "$tmp/bad.bt" --width -5
check "terrain negative width message" has "'--width' must be in [0.5, 10000] m, got -5" "$tmp/err"
check "terrain too fine exits 2" run 2 terrain generate --out "$tmp/bad.bt" --resolution 0.001
check "terrain too fine message" has "surface columns" "$tmp/err"
check "terrain bad extension exits 2" run 2 terrain generate --out "$tmp/bad.png" --width 2 --height 2 --rating-spines 4
check "terrain unwritable exits 2" run 2 terrain generate --out "$tmp/no/dir/bad.bt" --width 2 --height 2 --rating-spines 4
check "terrain bad input wrote nothing" test ! -e "$tmp/bad.bt" -a ! -e "$tmp/bad.sites" -a ! -e "$tmp/bad.png"
head -c 300 "$tmp/c.bt" >"$tmp/trunc.bt"
check "terrain truncated bt exits 2" run 2 terrain info "$tmp/trunc.bt"
check "terrain truncated bt message" has "trunc.bt: is truncated" "$tmp/err"
head -c 2000 "$tmp/c.ot" >"$tmp/trunc.ot"
check "terrain truncated ot exits 2" run 2 terrain info "$tmp/trunc.ot"
check "terrain truncated ot message" has "is truncated" "$tmp/err"
{ head -c 200 "$tmp/c.bt" | sed '/^data$/q'; head -c 3000 /dev/zero | tr '\0' '\377'; } >"$tmp/corrupt.bt"
check "terrain corrupt bt exits 2" run 2 terrain info "$tmp/corrupt.bt"
check "terrain corrupt bt message" has "corrupt" "$tmp/err"
echo "not an octree" >"$tmp/text.bt"
check "terrain non-octree exits 2" run 2 terrain info "$tmp/text.bt"
check "terrain non-octree message" has "is not an OctoMap octree file" "$tmp/err"
cp "$tmp/c.bt" "$tmp/badsites.bt"; head -c 1000 "$tmp/c.sites" >"$tmp/badsites.sites"
check "terrain truncated sites exits 2" run 2 terrain info "$tmp/badsites.bt"
check "terrain truncated sites message" has "badsites.sites: is truncated" "$tmp/err"
check "terrain missing octree exits 2" run 2 terrain info "$tmp/none.bt"
check "terrain truncated ply exits 2" run 2 terrain import "$tmp/short.ply" --out "$tmp/bad.bt"
check "terrain truncated ply message" has "ends after 10 of 400 vertices" "$tmp/err"
printf '# empty\n\n' >"$tmp/empty.xyz"
check "terrain empty cloud exits 2" run 2 terrain import "$tmp/empty.xyz" --out "$tmp/bad.bt"
check "terrain empty cloud message" has "contains no points" "$tmp/err"
printf '1 2 3\n4 nan 6\n' >"$tmp/nan.xyz"
check "terrain nan cloud exits 2" run 2 terrain import "$tmp/nan.xyz" --out "$tmp/bad.bt"
check "terrain nan cloud message" has "nan.xyz:2: has a coordinate that is not finite" "$tmp/err"
check "terrain import zero resolution exits 2" run 2 terrain import "$tmp/wall.xyz" --out "$tmp/bad.bt" --resolution 0
check "terrain import zero resolution message" has "'--resolution'" "$tmp/err"
check "terrain bad clouds wrote nothing" test ! -e "$tmp/bad.bt" -a ! -e "$tmp/bad.sites"

# cliffhop simulate: a plan's whole climb, a failed grip and its recovery, a fall, bad input.
cat >"$tmp/gait.yaml" <<'EOF'
name: gait-x
tethers:
  rest_length_m: 1.5
  stiffness_n_m: 30
  max_length_m: 3.0
EOF
check "simulate: plan to 2.5 m" run 0 plan --planner fixed-gait --scenario "$tmp/gait.yaml" --goal-height 2.5 --out "$tmp/sim-plan.json"
check "simulate plain" run 0 simulate "$tmp/sim-plan.json" --json --csv "$tmp/sim.csv"
check "simulate json keys" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("succeeded", "height_m", "time_s", "propellant_used_kg", "peak_anchor_load_n",
          "min_anchor_margin", "max_tether_extension_m", "landing_error_m", "failed_grips",
          "hops_simulated"):
    assert k in d, k
assert d["succeeded"] and d["hops_simulated"] == 8 and d["failed_grips"] == [], d
assert abs(d["height_m"] - d["planned_height_m"]) < 0.15, d
# Guided to each site: the corrections cost a few per cent of propellant either way.
assert d["guided"] and len(d["landing_errors_m"]) == 8, d
assert all(abs(u - p) < 0.05 * p for u, p in zip(d["propellant_used_kg"], d["propellant_planned_kg"])), d
assert d["min_anchor_margin"] > 1 and d["landing_error_m"] < 0.03, d
PY
check "simulate open-loop" run 0 simulate "$tmp/sim-plan.json" --open-loop --json
check "simulate open-loop burns the plan's propellant" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["succeeded"] and not d["guided"], d
assert all(abs(u - p) < 1e-6 * p for u, p in zip(d["propellant_used_kg"], d["propellant_planned_kg"])), d
assert d["landing_error_m"] > 0.05, d
PY
# The last hop's thrust turned 20 degrees about the wall's normal, flown open-loop: the robot
# grips decimetres off its site; without corrections the climb ends off it (exit 3), with them
# it hops back (a correction hop, its propellant counted).
python3 - "$tmp/sim-plan.json" "$tmp/turned-plan.json" <<'PY'
import json, math, sys
p = json.load(open(sys.argv[1]))
c, s = math.cos(math.radians(20)), math.sin(math.radians(20))
for n in p["hops"][-1]["thrust_profile"]:
    x, y, z = n["thrust_n"]
    n["thrust_n"] = [c * x + s * z, y, -s * x + c * z]
json.dump(p, open(sys.argv[2], "w"))
PY
check "simulate --no-corrections ends off its site (exit 3)" run 3 simulate "$tmp/turned-plan.json" --open-loop --no-corrections --no-replan --json
check "simulate --no-corrections says which robot" python3 -c "import json; d=json.load(open('$tmp/out')); assert not d['succeeded'] and ' ends ' in d['reason'] and d['correction_hops'] == 0, d"
check "simulate corrects a landing off its site" run 0 simulate "$tmp/turned-plan.json" --open-loop --no-replan --json
check "simulate correction counted" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['succeeded'] and d['correction_hops'] >= 1 and d['correction_propellant_kg'] > 0 and d['corrections_failed'] == 0 and d['replanned_hops'] == 0, d"
# By default the hop that would miss is re-solved before take-off: no correction needed.
check "simulate re-solves a hop that would miss" run 0 simulate "$tmp/turned-plan.json" --open-loop --no-corrections --json
check "simulate re-solved hop counted" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['succeeded'] and d['replanned_hops'] == 1 and d['replans_failed'] == 0 and d['correction_hops'] == 0 and d['landing_errors_m'][-1] < 0.05, d"
check "simulate --help names --no-corrections" run 0 simulate --help
check "simulate --help text" has "--no-corrections" "$tmp/out"
check "simulate --help names --no-replan" has "--no-replan" "$tmp/out"
check "simulate csv header" has "t_s,r1_x_m,r1_y_m,r1_z_m" "$tmp/sim.csv"
check "simulate csv centre" has "centre_z_m" "$tmp/sim.csv"
check "simulate summary" run 0 simulate "$tmp/sim-plan.json"
check "simulate summary says succeeded" has "succeeded" "$tmp/out"
check "simulate fail-grip recovers" run 0 simulate "$tmp/sim-plan.json" --fail-grip robot=1,hop=2 --json
check "simulate fail-grip json" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
f = d["failed_grips"]
assert d["succeeded"] and len(f) == 1 and f[0]["robot"] == 1 and f[0]["hop"] == 2, d
assert f[0]["recovered"] and f[0]["drop_m"] > 0.1 and d["extra_propellant_kg"] > 0 and d["extra_time_s"] > 1, d
PY
python3 - "$tmp/sim-plan.json" "$tmp/weak-plan.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["wall_spines"] = 10
json.dump(d, open(sys.argv[2], "w"))
PY
check "simulate weak grips fall exits 3" run 3 simulate "$tmp/weak-plan.json" --fail-grip robot=1,hop=1 --json
check "simulate fall reported" python3 -c "import json; d=json.load(open('$tmp/out')); assert not d['succeeded'] and d['let_go'] and 'falls' in d['reason'], d"
check "simulate missing plan exits 2" run 2 simulate "$tmp/none.json"
check "simulate missing plan message" has "none.json: no such plan file" "$tmp/err"
echo '{"cliffhop_plan": 1, "planner": ' >"$tmp/corrupt-plan.json"
check "simulate corrupt plan exits 2" run 2 simulate "$tmp/corrupt-plan.json"
check "simulate corrupt plan message" has "is not valid JSON" "$tmp/err"
check "simulate bad robot exits 2" run 2 simulate "$tmp/sim-plan.json" --fail-grip robot=7,hop=1
check "simulate bad robot message" has "robot=7 does not exist" "$tmp/err"
check "simulate bad robot names option" has "--fail-grip" "$tmp/err"
check "simulate bad hop exits 2" run 2 simulate "$tmp/sim-plan.json" --fail-grip robot=1,hop=9
check "simulate bad hop message" has "hop=9 does not exist: robot 1 has 2 hops" "$tmp/err"
check "simulate malformed spec exits 2" run 2 simulate "$tmp/sim-plan.json" --fail-grip robot1
check "simulate malformed spec message" has "must be robot=R,hop=H" "$tmp/err"
check "simulate bad csv dir exits 2" run 2 simulate "$tmp/sim-plan.json" --csv "$tmp/no/dir/x.csv"
check "simulate bad csv wrote nothing" test ! -e "$tmp/no/dir/x.csv"

# cliffhop simulate --html: one self-contained replay page (the browser test, tests/web, opens it).
check "simulate help names --html" run 0 simulate --help
check "simulate help explains --html" has "--html" "$tmp/out"
check "simulate html" run 0 simulate "$tmp/sim-plan.json" --html "$tmp/replay.html" --csv "$tmp/replay.csv" --json
check "simulate html page" python3 - "$tmp/replay.html" "$tmp/out" "$tmp/replay.csv" <<'PY'
import json, re, sys
page = open(sys.argv[1], encoding="utf-8").read()
assert json.load(open(sys.argv[2]))["html_file"] == sys.argv[1]
assert page.startswith("<!DOCTYPE html>") and "<title>cliffhop replay: sim-plan.json</title>" in page
assert not re.search(r"<script[^>]+src=|<link[^>]+href=", page), "the page loads something"
m = re.search(r'<script type="application/json" id="cliffhop-data">(.*?)</script>', page, re.S)
d = json.loads(m.group(1))
assert d["cliffhop_replay"] == 1 and d["robots"] == 4 and d["terrain"]["kind"] == "wall", d.keys()
assert len([f for f in d["flights"] if f["kind"] == "hop"]) == 8 and d["events"] == []
rows = open(sys.argv[3]).read().split()[1:]
assert d["samples"] == len(rows) == len(d["t_ms"]), (d["samples"], len(rows))
z = 0
for row, dz in zip(rows, d["robot_tracks"][0]["z_mm"]):  # robot 1's height, in mm
    z += dz
    assert abs(z / 1000 - float(row.split(",")[3])) <= 5e-4, (z, row)
assert len(page) < 2_000_000, len(page)
PY
check "simulate html to a missing dir exits 2" run 2 simulate "$tmp/sim-plan.json" --html "$tmp/no/dir/r.html"
check "simulate html missing dir names the path" has "$tmp/no/dir/r.html: '--html' cannot be written: directory '$tmp/no/dir' does not exist" "$tmp/err"
check "simulate html to a missing dir wrote nothing" test ! -e "$tmp/no/dir/r.html"
mkdir -p "$tmp/adir"
check "simulate html onto a directory exits 2" run 2 simulate "$tmp/sim-plan.json" --html "$tmp/adir"
check "simulate html onto a directory message" has "'--html' cannot be written: it is a directory" "$tmp/err"
check "simulate html onto a directory left no temporary" test -z "$(ls -A "$tmp/adir")"
python3 - "$tmp/sim-plan.json" "$tmp/lost-terrain-plan.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["terrain"] = "gone.bt"
json.dump(d, open(sys.argv[2], "w"))
PY
check "simulate html of a plan whose terrain is gone exits 2" run 2 simulate "$tmp/lost-terrain-plan.json" --html "$tmp/lost.html"
check "simulate html terrain message" has "'terrain' names the terrain 'gone.bt', which does not exist" "$tmp/err"
check "simulate html terrain wrote nothing" test ! -e "$tmp/lost.html"
# Without --html too: the simulation needs the terrain's sites, and does not fall back silently.
check "simulate of a plan whose terrain is gone exits 2" run 2 simulate "$tmp/lost-terrain-plan.json"
check "simulate terrain message names what it needs" has "the simulation needs its grip sites and rock" "$tmp/err"

# cliffhop tradestudy: the formation-size trade study (eqs. 10-14, Figs. 14-15), its open
# choices, and the measured fitness.
check "help lists tradestudy" run 0 --help
check "help names tradestudy" has "tradestudy" "$tmp/out"
check "tradestudy help" run 0 tradestudy --help
check "tradestudy help explains normalisation" has "--normalisation NAME" "$tmp/out"
check "tradestudy help gives units and ranges" has "--instrument-range-m NUMBER r of eq. 13" "$tmp/out"
check "tradestudy help gives the overlap models" has "ladder (N + floor(N/2) - 2" "$tmp/out"
check "tradestudy formula json" run 0 tradestudy --no-measured --json --threads 1
check "tradestudy gives the paper's 4 and 6 with its defaults" python3 - "$tmp/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
f = {s["hop_at_once"]: s for s in d["formula"]}
assert f[1]["best_robots"] == 4 and f[2]["best_robots"] == 6, (f[1]["best_robots"], f[2]["best_robots"])
rows = {r["robots"]: r for r in f[1]["rows"]}
assert rows[4]["raw"]["distance_m"] == 254.0 and abs(rows[4]["raw"]["time_s"] - 1200) < 1
assert [rows[n]["raw"]["spines"] for n in range(2, 9)] == [15, 12, 10, 10, 9, 9, 9]
for s in d["formula"]:
    for r in s["rows"]:
        assert all(0 <= v <= 1 for v in r["normalised"].values()), r
two = {r["robots"]: r for r in f[2]["rows"]}
assert not two[2]["feasible"] and two[2]["raw"]["spines"] is None and two[2]["fitness"] == 0
assert d["paper_check"]["reproduces_paper"] and d["paper_check"]["combinations"] == 90
assert "min-max, whole, feasible, ladder" in d["paper_check"]["matching"]
sens = {(r["choice"], r["value"]): r["best"] for r in d["formula_sensitivity"]}
assert sens[("spines", "formula")]["1"] == 5 and sens[("range_over", "all")]["2"] == 4, sens
assert d["options"]["normalisation"] == "min-max" and d["options"]["instrument_range_m"] == 1
assert "measured" not in d
PY
check "tradestudy the notes' choices" run 0 tradestudy --no-measured --no-sensitivity --json --spines formula --overlaps none --range-over all
check "tradestudy the notes' 5 and 4" python3 -c "import json; d=json.load(open('$tmp/out')); assert [s['best_robots'] for s in d['formula']]==[5,4], d['formula']"
check "tradestudy table" run 0 tradestudy --no-measured --robots 2-6 --hop-at-once 1
check "tradestudy table has the equations' columns" has "area [m^2]" "$tmp/out"
check "tradestudy table shows where the optimum moves" has "How the formula optimum moves" "$tmp/out"
check "tradestudy table has the paper check" has "The paper's optima" "$tmp/out"
check "tradestudy measured on the budget" run 0 tradestudy --climb budget --engaged-spines 12 --robots 2-8 --json --no-sensitivity --seed 3 --threads 1
cp "$tmp/out" "$tmp/ts1.json"
check "tradestudy measured answer" python3 - "$tmp/ts1.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
m = {s["hop_at_once"]: s for s in d["measured"]}
one = {r["robots"]: r for r in m[1]["rows"]}
assert one[2]["p_loss"] > 0.99 and one[8]["p_loss"] < 0.01, (one[2]["p_loss"], one[8]["p_loss"])
assert m[1]["best_robots"] > 2 and m[2]["best_robots"] > 3, (m[1]["best_robots"], m[2]["best_robots"])
assert abs(one[4]["time_s"] - 1200) < 1 and abs(one[4]["propellant_kg"] - 4 * 1.0) < 0.01, one[4]
assert m[1]["why"] and d["seed"] == 3
PY
check "tradestudy same seed same answer" run 0 tradestudy --climb budget --engaged-spines 12 --robots 2-8 --json --no-sensitivity --seed 3 --threads 2
check "tradestudy thread count does not change the answer" cmp -s "$tmp/ts1.json" "$tmp/out"
check "tradestudy planned" run 0 tradestudy --robots 2-3 --hop-at-once 1 --plan-rounds 1 --no-sensitivity --json --threads 1
check "tradestudy planned answer" python3 -c "import json; d=json.load(open('$tmp/out')); r=d['measured'][0]['rows']; assert all(x['feasible'] and x['worst_contingency_margin']>=1 for x in r), r; assert d['measured'][0]['best_robots']==2"
printf 'overlaps: fixed\noverlap_count: 3\nseparation_m: 1\n' >"$tmp/study.yaml"
check "tradestudy study file" run 0 tradestudy --study "$tmp/study.yaml" --separation-m 2 --no-measured --no-sensitivity --json
check "tradestudy study file read, command line wins" python3 -c "import json; d=json.load(open('$tmp/out')); o=d['options']; assert o['overlaps']=='fixed' and o['overlap_count']==3 and o['separation_m']==2, o"
printf 'overlaps: fixed\ninstrument_range_mm: 2\n' >"$tmp/study-typo.yaml"
check "tradestudy study typo exits 2" run 2 tradestudy --study "$tmp/study-typo.yaml"
check "tradestudy study typo names file:line and key" has "study-typo.yaml:2: 'instrument_range_mm' is not a known key (did you mean 'instrument_range_m'?)" "$tmp/err"
check "tradestudy robots out of range" run 2 tradestudy --robots 2-9
check "tradestudy robots message" has "'--robots' must be in 2-8, got 9" "$tmp/err"
check "tradestudy robots backwards" run 2 tradestudy --robots 8-2
check "tradestudy robots backwards message" has "'--robots' range '8-2' runs backwards" "$tmp/err"
check "tradestudy robots not a number" run 2 tradestudy --robots 2,x
check "tradestudy robots not a number message" has "'--robots' must be a range a-b or a list a,b,c of whole numbers, got '2,x'" "$tmp/err"
check "tradestudy one size" run 2 tradestudy --robots 4
check "tradestudy one size message" has "'--robots' must name at least two formation sizes" "$tmp/err"
check "tradestudy hop at once" run 2 tradestudy --hop-at-once 0
check "tradestudy hop at once message" has "'--hop-at-once' must be in 1-7" "$tmp/err"
check "tradestudy bad normalisation" run 2 tradestudy --normalisation minmax
check "tradestudy bad normalisation message" has "'--normalisation' must be one of min-max, divide-by-max, ratio-to-best, got 'minmax'" "$tmp/err"
check "tradestudy negative range" run 2 tradestudy --instrument-range-m -1
check "tradestudy negative range message" has "'--instrument-range-m' must be > 0 m, got -1" "$tmp/err"
check "tradestudy overlap count without fixed" run 2 tradestudy --overlap-count 3
check "tradestudy overlap count message" has "'--overlap-count' is only read with overlaps: fixed" "$tmp/err"

# The planners on OMPL: our stance search, OMPL's control planners, the objectives.
check "plan stance-search json" run 0 plan --planner stance-search --goal-height 2 --json
check "plan stance-search solved" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['succeeded'] and d['status']=='solved' and d['planner']=='stance-search' and d['totals']['height_climbed_m']>=2"
check "plan stance-search says where the time went" python3 -c "import json; d=json.load(open('$tmp/out')); assert 0 < d['search_s'] and 0 < d['exact_hops_s'] and d['search_s'] + d['exact_hops_s'] <= d['wall_time_s'], d; assert d['exact_solves'] >= d['totals']['hops'] > 0, d"
check "plan fixed-gait json" run 0 plan --planner fixed-gait --goal-height 1 --json
check "plan fixed-gait has no search times" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['search_s'] is None and d['exact_hops_s'] is None and d['exact_solves'] is None, d"
check "plan rrt (OMPL) json" run 0 plan --planner rrt --goal-height 1 --time-limit 20 --json
check "plan rrt solved" python3 -c "import json; d=json.load(open('$tmp/out')); assert d['succeeded'] and d['planner']=='rrt'"
check "plan rrt seeded" run 0 plan --planner rrt --goal-height 1 --time-limit 20 --seed 3 --out "$tmp/rrt-a.json"
check "plan rrt seeded again" run 0 plan --planner rrt --goal-height 1 --time-limit 20 --seed 3 --out "$tmp/rrt-b.json"
check "plan rrt: the same seed, the same plan" cmp -s "$tmp/rrt-a.json" "$tmp/rrt-b.json"
check "plan seed 0 exits 2" run 2 plan --seed 0
check "plan weighted objective" run 0 plan --planner stance-search --objective weighted --weights 1,0.001,0.01 --goal-height 1.5
check "plan two at once" run 0 plan --planner stance-search --hop-at-once 2 --goal-height 1.5
check "plan weighted without weights exits 2" run 2 plan --planner stance-search --objective weighted
check "plan weighted without weights message" has "--weights" "$tmp/err"
check "plan weights without weighted exits 2" run 2 plan --planner stance-search --weights 1,2,3
check "plan bad heuristic weight exits 2" run 2 plan --planner stance-search --heuristic-weight 0.5
check "plan bad heuristic weight named" has "--heuristic-weight" "$tmp/err"
check "plan unknown planner exits 2" run 2 plan --planner prm
# A run in one file: the scenario's plan: section is the request, a flag overrides its key, and
# the plan file records the request it was made with.
check "plan from the scenario's plan: section" run 0 plan --scenario "$src/examples/mars-4-run.yaml" --goal-height 2 --out "$tmp/run-plan.json" --json
check "plan: section planned, flag overrides, request recorded" python3 -c "
import json
d = json.load(open('$tmp/out')); r = json.load(open('$tmp/run-plan.json'))['scenario']['plan']
assert d['succeeded'] and d['status'] == 'solved' and d['planner'] == 'stance-search', d
assert 2 <= d['totals']['height_climbed_m'] < 6, d['totals']
assert r['goal_height_m'] == 2 and r['objective'] == 'time' and r['horizon_m'] == 3 and r['planner'] == 'stance-search', r
"
printf 'plan:\n  planner: prm\n' >"$tmp/bad-plan.yaml"
check "plan: section's bad planner exits 2" run 2 plan --scenario "$tmp/bad-plan.yaml"
check "plan: section's bad planner named with file and line" has "bad-plan.yaml:2: 'plan.planner'" "$tmp/err"
# With --json an error is also a JSON object on stdout.
check "json error exits 2" run 2 plan --goal-height -1 --json
check "json error object names the flag" python3 -c "
import json
e = json.load(open('$tmp/out'))['error']
assert e['exit_code'] == 2 and e['key'] == '--goal-height' and e['file'] is None and 'got -1' in e['message'], e
"
check "json error of a scenario file names file, line and key" run 2 params --scenario "$tmp/neg.yaml" --json
check "json error object has file, line and key" python3 -c "
import json
e = json.load(open('$tmp/out'))['error']
assert e['file'].endswith('neg.yaml') and e['line'] == 2 and e['key'] == 'robot.mass_kg', e
"
# A place as the goal: every robot ends within the radius of it, and the plan flies.
check "plan to a place" run 0 plan --goal 4,6 --goal-radius 2 --out "$tmp/place.json" --json
check "plan to a place: every robot ends within the radius" python3 -c "
import json, math
p = json.load(open('$tmp/place.json'))
at = {s['robot']: s['position_m'] for s in p['start']}
for h in p['hops']: at[h['robot']] = h['to_m']
assert all(math.hypot(c[0] - 4, c[2] - 6) <= 2 + 1e-9 for c in at.values()), at
assert p['scenario']['plan']['goal'] == 'place' and p['scenario']['plan']['goal_x_m'] == 4
"
check "plan to a place simulates" run 0 simulate "$tmp/place.json"
check "plan to a place in text" run 0 plan --goal 4,6
check "plan to a place names it" has "to the place (4, 6) within 2 m" "$tmp/out"
check "plan: a height and a place exit 2" run 2 plan --goal 4,6 --goal-height 5
check "plan: a height and a place named" has "--goal" "$tmp/err"
check "plan: a place for the fixed gait exits 2" run 2 plan --goal 4,6 --planner fixed-gait
check "plan: a place for the fixed gait says why" has "a place goal needs the stance search" "$tmp/err"
check "plan: a place needs two numbers" run 2 plan --goal 4
check "plan: a bad radius exits 2" run 2 plan --goal 4,6 --goal-radius -1
check "plan: a bad radius is named" has "--goal-radius" "$tmp/err"
check "plan: a place without sites" run 3 plan --goal 40,6 --json
check "plan: a place without sites says so" python3 -c "
import json; d = json.load(open('$tmp/out'))
assert d['no_route']['cause'] == 'place_without_sites', d
"
check "plan stuck says where" run 3 plan --planner stance-search --goal-height 3 --wall-height 2
check "plan stuck message" has "is above the highest usable grip site" "$tmp/out"

# The paper reproduced: bad options are exit 2 naming the option; --json summarises the report.
check "reproduce help" run 0 reproduce --help
check "reproduce help explains --quick" has "--quick" "$tmp/out"
check "reproduce bad option exits 2" run 2 reproduce --quik
check "reproduce bad option named" has "--quik" "$tmp/err"
check "reproduce negative trials exits 2" run 2 reproduce --trials -5 --out "$tmp/rep"
check "reproduce negative trials named" has "'--trials' must be in [1, 100000000]" "$tmp/err"
check "reproduce bad threads exits 2" run 2 reproduce --threads -1 --out "$tmp/rep"
check "reproduce bad threads named" has "'--threads' must be >= 0, got -1" "$tmp/err"
check "reproduce out in a missing directory exits 2" run 2 reproduce --out "$tmp/no/such/dir"
check "reproduce out in a missing directory named" has "--out" "$tmp/err"
touch "$tmp/a-file"
check "reproduce out is a file exits 2" run 2 reproduce --out "$tmp/a-file"
check "reproduce out is a file named" has "is not a directory" "$tmp/err"
check "reproduce --quick --json" run 0 reproduce --quick --out "$tmp/rep" --json
check "reproduce json keys" python3 -c "
import json, os
d = json.load(open('$tmp/out'))
assert set(['out_dir', 'index_html', 'figures', 'files', 'table', 'wall_time_s']) <= set(d), d.keys()
ids = [f['id'] for f in d['figures']]
assert ids == ['fig03', 'fig04', 'eq02', 'eq03', 'fig08', 'fig09', 'fig10', 'fig11', 'fig12', 'fig13', 'fig14', 'fig15', 'sec5'], ids
assert all(set(['paper', 'ours', 'difference', 'why']) <= set(r) for r in d['table'])
assert all(os.path.exists(os.path.join('$tmp/rep', f)) for f in d['files'])
assert os.path.getsize(d['index_html']) > 100000
"
check "reproduce progress on stderr" has "[9/14] Fig. 12: Monte Carlo" "$tmp/err"
check "reproduce leaves no temporary files" bash -c "! ls -a '$tmp/rep' | grep -q '\.tmp'"

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
