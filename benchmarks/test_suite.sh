#!/usr/bin/env bash
# benchmarks/suite's program on its quick cases: the table has its columns and one aligned row
# per case of the JSON, in order; every case ended in one of the outcomes with the fields that
# outcome has; a case run again (--filter, --markdown) gives the same row but for its times; bad
# arguments exit 2 naming the argument. Never the outcomes themselves, never a time.
#   test_suite.sh SUITE_BINARY OUT_DIR
set -euo pipefail
suite=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
"$suite" --quick --json "$out/quick.json" >"$out/quick.txt" 2>"$out/quick.err" ||
  { cat "$out/quick.err" >&2; echo "suite --quick failed" >&2; exit 1; }
cat "$out/quick.txt"
first=$(python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['cases'][0]['name'])" \
  "$out/quick.json")
"$suite" --quick --filter "$first" --markdown >"$out/one.md" 2>"$out/one.err"

refused() {  # refused WHAT ARGS...: exit 2 and WHAT named on stderr
  local what=$1 rc=0
  shift
  "$suite" "$@" >/dev/null 2>"$out/bad.err" || rc=$?
  [ "$rc" = 2 ] || { echo "suite $*: exit $rc, not 2" >&2; exit 1; }
  grep -qF -- "$what" "$out/bad.err" || { echo "suite $*: '$what' not named" >&2; exit 1; }
}
refused --bogus --quick --bogus
refused --json --quick --json
refused --filter --quick --filter no-such-case
refused --json --quick --json "$out/no/such/dir/x.json"

python3 - "$out/quick.json" "$out/quick.txt" "$out/one.md" "$out/quick.err" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
lines = open(sys.argv[2]).read().rstrip("\n").split("\n")
md = open(sys.argv[3]).read().rstrip("\n").split("\n")
err = open(sys.argv[4]).read()
columns = j["columns"]
cases = j["cases"]
assert j["suite"] == "quick" and cases, j["suite"]
names = [c["name"] for c in cases]
assert len(set(names)) == len(names), names

# The text table: a header of the columns, then one row per case, each cell starting where its
# column's title starts.
header = lines[0]
starts = []
for name in columns:
    at = header.find(name, starts[-1] + 1 if starts else 0)
    assert at >= 0, (name, header)
    starts.append(at)
assert header.split() == " ".join(columns).split(), header
assert len(lines) == 1 + len(cases), (len(lines), len(cases))
def cells(line):
    out = []
    for i, s in enumerate(starts):
        end = starts[i + 1] if i + 1 < len(starts) else len(line)
        assert i == 0 or line[s - 1] == " ", (line, columns[i])
        out.append(line[s:end].rstrip())
    return out
rows = [cells(l) for l in lines[1:]]

outcomes = {"planned+validated", "no route", "invalid start", "failed in simulation",
            "unsolved hops"}
col = {name: i for i, name in enumerate(columns)}
for row, c in zip(rows, cases):
    assert row[col["case"]] == c["name"], (row, c["name"])
    assert row[col["robots"]] == str(c["robots"]) and row[col["body"]] == c["body"], row
    assert c["outcome"] in outcomes, (c["name"], c["outcome"], c["detail"])
    assert row[col["outcome"]].startswith(c["outcome"]), (row, c["outcome"])
    assert c["plan_s"] > 0 and c["status"], c
    float(row[col["plan [s]"]])
    if c["outcome"] in ("planned+validated", "failed in simulation"):
        assert c["status"] == "solved" and c["hops"] > 0 and c["propellant_kg"] > 0, c
        assert int(row[col["hops"]]) == c["hops"], row
        assert float(row[col["propellant [kg]"]]) > 0 and float(row[col["sim [s]"]]) >= 0, row
        sim = c["simulation"]
        assert sim["succeeded"] == (c["outcome"] == "planned+validated"), c
        assert sim["succeeded"] or sim["message"], c
    else:
        assert c["status"] != "solved" and c["detail"], c
        assert c["hops"] is None and c["simulation"] is None, c
        assert row[col["hops"]] == "-" and row[col["sim [s]"]] == "-", row
    if c["outcome"] == "no route":
        assert c["no_route"]["highest_m"] >= 0 and c["no_route"]["reason"], c
        assert c["detail"].startswith("highest "), c
    assert ("%s: %s" % (c["name"], c["outcome"])) in err, c["name"]  # its progress line

# The same case again, as Markdown: the same cells but for the wall times.
assert md[0].startswith("| ") and [x.strip() for x in md[0].strip("|").split(" | ")] == columns, md[0]
assert set(md[1]) <= set("|-") and md[1].count("|") == len(columns) + 1, md[1]
assert len(md) == 3, md
again = [x.strip() for x in md[2][2:-2].split(" | ")]
timed = {col["plan [s]"], col["sim [s]"]}
for i, (a, b) in enumerate(zip(again, rows[0])):
    if i not in timed:
        assert a == b.replace("|", "\\|"), (columns[i], a, b)
print("suite --quick: %d cases, %s" % (len(cases), ", ".join(sorted({c["outcome"] for c in cases}))))
PY
