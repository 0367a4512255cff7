#!/usr/bin/env bash
# Every shipped example climbs: planned 10 m up the paper's flat wall and up a generated cliff
# with the default planner, and the plan proved by simulation. The pretensioned X on the flat
# wall is the one exception, and it must say why: its robots stand exactly where it puts them,
# its tethers taut, and the planner's hops model no tether pull. (On the cliff the sites near
# its places let it start slack.)
# Usage: CLIFFHOP=path/to/cliffhop examples_test.sh SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/test_env.sh"
fail() { failed=$((failed + 1)); echo "FAILED: $*"; }

# The default cliff's foot: 20 m wide, 30 m high is enough for a 10 m climb.
"$bin" terrain generate --out "$tmp/cliff.bt" --height 30 >/dev/null 2>&1 || fail "terrain generate"

for example in "$src"/examples/*.yaml; do
  name=$(basename "$example" .yaml)
  for wall in flat cliff; do
    terrain=()
    [ "$wall" = cliff ] && terrain=(--terrain "$tmp/cliff.bt")
    plan="$tmp/$name-$wall.json"
    "$bin" plan --scenario "$example" "${terrain[@]}" --goal-height 10 --out "$plan" --json \
      >"$tmp/out" 2>"$tmp/err"
    code=$?
    if [ "$name" = mars-4-taut-x ] && [ "$wall" = flat ]; then
      if [ $code -eq 3 ] && grep -qF "a tether would go taut in flight" "$tmp/out"; then
        passed=$((passed + 1))
      else
        fail "$name on the $wall wall: expected no route (a tether taut in flight), exit $code"
      fi
      continue
    fi
    if [ $code -ne 0 ]; then
      fail "$name on the $wall wall: plan exit $code: $(head -c 300 "$tmp/out")"
      continue
    fi
    "$bin" simulate "$plan" --json >"$tmp/sim" 2>"$tmp/err"
    if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d['succeeded'] else 1)" "$tmp/sim"; then
      passed=$((passed + 1))
    else
      fail "$name on the $wall wall: the simulation failed: $(head -c 300 "$tmp/sim")"
    fi
  done
done
echo "examples: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
