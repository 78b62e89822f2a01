#!/usr/bin/env bash
# wrinkle bench --shard K/N and --merge as a CI matrix uses them: a small sweep run whole and as two
# shards merged gives the same results.csv, results.json and report.html but for the times (and
# the ratios made of them, which must still be there). Bad --shard and --merge input exits 2 with
# one line.
set -u
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

# Two scenes of three cases: shard 1/2 takes rows 0, 2, 4 and shard 2/2 rows 1, 3, 5, so each shard
# has a flat row of one scene only (x flat is taken again at the merge) and part of the images.
sweep=(--quick --shapes sphere,plane --methods flat,blinn-height,normal-map --precisions fp32)
wrinkle bench "${sweep[@]}" --out-dir whole > whole.log 2>&1 || { cat whole.log; fail "the whole sweep"; }
wrinkle bench "${sweep[@]}" --shard 1/2 --out-dir s1 > s1.log 2>&1 || { cat s1.log; fail "shard 1/2"; }
wrinkle bench "${sweep[@]}" --shard 2/2 --out-dir s2 > s2.log 2>&1 || { cat s2.log; fail "shard 2/2"; }
[ "$(($(wc -l < s1/results.csv) + $(wc -l < s2/results.csv)))" -eq "$(($(wc -l < whole/results.csv) + 1))" ] ||
  fail "the shards' rows do not add up to the whole sweep's"
wrinkle bench --merge s2 s1 --out-dir merged > merge.log 2>&1 || { cat merge.log; fail "merge"; }

python3 - whole merged <<'EOF' || failures=$((failures + 1))
import csv, json, re, sys
whole, merged = sys.argv[1], sys.argv[2]
TIMES = {"gpu_ms", "wall_ms", "gpu_ms_with_aov", "cpu_ms", "x_flat", "x_flat_cpu"}
def mask(v):  # a time is only checked to be there (or not) alike
    return "time" if v not in ("", None) else "none"
def rows(d):
    with open(f"{d}/results.csv") as f:
        return [{k: mask(v) if k in TIMES else v for k, v in r.items()} for r in csv.DictReader(f)]
def doc(d):
    j = json.load(open(f"{d}/results.json"))
    j["command"] = re.sub(r" --out-dir \S+$", "", j["command"])
    for c in j["cases"]:
        for k in TIMES: c[k] = mask(c[k])
    return j
def page(d):  # the table's cells but the times, and every image
    h = open(f"{d}/report.html").read()
    cells = [re.findall(r"<td>(.*?)</td>", r) for r in re.findall(r"<tr><td>.*?</tr>", h)]
    return [c[:3] + c[9:] for c in cells], re.findall(r"data:image/png;base64,[A-Za-z0-9+/=]+", h)
ok = True
for what, a, b in (("results.csv", rows(whole), rows(merged)), ("results.json", doc(whole), doc(merged)),
                   ("report.html", page(whole), page(merged))):
    if a != b:
        ok = False
        print(f"FAIL merged {what} differs from the whole sweep's:\n{a}\n{b}")
    else:
        print(f"ok   merged {what} equals the whole sweep's but for the times")
n = len(rows(whole))
if n != 6 or len(page(whole)[1]) != 6: ok = False; print(f"FAIL expected 6 rows and 6 images, got {n}")
if any(r["x_flat"] == "none" for r in rows(merged)): ok = False; print("FAIL a merged row lacks x flat")
sys.exit(0 if ok else 1)
EOF

# Bad input: exit 2, one line naming what is wrong, nothing written.
bad() {  # WHAT EXPECTED-TEXT ARGS...
  local what=$1 expect=$2; shift 2
  local err; err=$(wrinkle bench "$@" 2>&1 >/dev/null); local rc=$?
  if [ "$rc" -ne 2 ] || [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ] || ! printf '%s' "$err" | grep -q -- "$expect"; then
    fail "$what: rc $rc, '$err' (expected one line with '$expect')"
  else
    echo "ok   $what: $err"
  fi
}
bad "--shard 0/2" "--shard '0/2'" --quick --shard 0/2 --out-dir never
bad "--shard 3/2" "--shard '3/2'" --quick --shard 3/2 --out-dir never
bad "--shard x" "--shard 'x'" --quick --shard x --out-dir never
bad "--merge of a missing folder" "nothere" --merge s1 nothere --out-dir never
bad "--merge of an unsharded run" "no shard.json" --merge whole s1 --out-dir never
bad "--merge of one shard twice" "given twice" --merge s1 s1 --out-dir never
bad "--merge missing a shard" "shard 2/2 is missing" --merge s1 --out-dir never
mkdir other && cp -r s2/. other/ && sed -i 's/--methods flat,blinn-height,normal-map/--methods flat/' other/shard.json
bad "--merge of another sweep's shard" "another sweep" --merge s1 other --out-dir never
mkdir broken && printf '{"format": "wrinkle-bench-shard 1", "rows": [' > broken/shard.json
bad "--merge of a broken shard.json" "broken/shard.json" --merge s1 broken --out-dir never
bad "--merge with sweep options" "--merge takes" --merge s1 s2 --methods flat --out-dir never
[ ! -e never ] || fail "bad input left --out-dir behind"

echo "$failures failures"
[ "$failures" -eq 0 ]
