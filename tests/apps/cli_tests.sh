#!/usr/bin/env bash
# The cliffhop command as a user and a script see it: help, version, exit codes, messages that
# name file, line and key, the JSON round trip, and output files that are never half-written.
# Usage: CLIFFHOP=path/to/cliffhop cli_tests.sh SOURCE_DIR
set -uo pipefail
src=${1:?source dir}
bin=${CLIFFHOP:?set CLIFFHOP to the cliffhop binary}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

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
check "montecarlo tethered not built" run 2 montecarlo --model tethered
check "montecarlo tethered message" has "model 'tethered' needs the tether statics, not built yet" "$tmp/err"
check "montecarlo unknown model" run 2 montecarlo --model sharde
check "montecarlo unknown model message" has "got 'sharde'" "$tmp/err"
check "montecarlo unknown body" run 2 montecarlo --body pluto
check "montecarlo unknown body message" has "'--body'" "$tmp/err"
check "montecarlo moon" run 0 montecarlo --body moon --robots 2 --spines 5-10 --trials 2000 --json
check "montecarlo moon echoed" has '"body": "moon"' "$tmp/out"
check "montecarlo unwritable csv exits 2" run 2 montecarlo --robots 2 --spines 14 --trials 100 --csv "$tmp/no/such/dir/mc.csv"

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
