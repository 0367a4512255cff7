#!/usr/bin/env bash
# The picture of the report in the docs (docs/img/report.png), made by the program itself: run
# `cliffhop reproduce` (the full run unless --quick is given) and take a screenshot of the page
# in headless Chromium, scrolled to the figure named (default Fig. 9, the climb with a slip).
#   tests/web/report_image.sh [BUILD_DIR [OUT.png [FIGURE_ID [--quick]]]]
#     default: build/release docs/img/report.png fig09
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
out=${2:-docs/img/report.png}
figure=${3:-fig09}
quick=${4:-}
bin=$build/apps/cliffhop
[ -x "$bin" ] || { echo "report_image: no $bin (build it first: scripts/build)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" reproduce $quick --out "$tmp/report" >/dev/null
mkdir -p "$(dirname "$out")"
CLIFFHOP_NODE_MODULES=$build/web/node_modules node tests/web/report_screenshot.mjs \
  "$tmp/report/index.html" "$out" --section "$figure" --size 1280x1000
