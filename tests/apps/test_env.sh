# Sourced by the command's test scripts (bash): the source dir from $1, the binary from
# $CLIFFHOP, a scratch directory removed on exit, and the pass/fail counters.
set -uo pipefail
src=${1:?source dir}
bin=${CLIFFHOP:?set CLIFFHOP to the cliffhop binary}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
