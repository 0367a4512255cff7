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

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
