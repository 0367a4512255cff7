#!/usr/bin/env bash
# The picture of a replay in the docs (docs/img/replay.png), made by the program itself: plan a
# 5 m climb, simulate it with robot 4 failing to grip on its first hop (the demo's slip), write
# the replay page and take a screenshot of it in headless Chromium while robot 4 hangs.
#   tests/web/readme_image.sh [BUILD_DIR [OUT.png]]     default: build/release docs/img/replay.png
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
out=${2:-docs/img/replay.png}
bin=$build/apps/cliffhop
[ -x "$bin" ] || { echo "readme_image: no $bin (build it first: scripts/build)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" plan --planner fixed-gait --goal-height 5 --out "$tmp/plan.json" >/dev/null 2>&1
"$bin" simulate "$tmp/plan.json" --fail-grip robot=4,hop=1 --html "$tmp/replay.html" >/dev/null 2>&1
mkdir -p "$(dirname "$out")"
CLIFFHOP_NODE_MODULES=$build/web/node_modules node tests/web/screenshot.mjs "$tmp/replay.html" "$out" \
  --time 9.5 --orbit 28,12,8.5 --size 1280x720
