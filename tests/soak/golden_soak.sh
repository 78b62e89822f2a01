#!/usr/bin/env bash
# Soak (issue 13, section 4), not part of ctest (minutes): `wrinkle golden` over a 200-case manifest
# (the golden suite's 27 cases repeated: every method on each shape, the Khronos models) while its resident memory and
# open file descriptors are sampled after each case, and `--stats` prints the live Vulkan objects.
# Prints each half's figures (from the end of the first pass over the suite's 27 cases: largest
# RSS, fewest fds and live objects) and fails when the second half's are more than the first's
# plus a margin (RSS: 16 MiB; fds and live objects: none), or on any validation message.
# Usage: tests/soak/golden_soak.sh build/bin/wrinkle [CASES]
set -u
bin=$(realpath "$1") cases=${2:-200}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The golden suite's own cases (tests/golden/manifest.json, with its goldens), repeated.
python3 - "$(dirname "$0")/../golden/manifest.json" "$work/m.json" "$cases" <<'PY'
import json, os, sys
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
base = os.path.dirname(os.path.abspath(src))
suite = json.load(open(src))["cases"]
cases = []
for i in range(n):
    c = json.loads(json.dumps(suite[i % len(suite)]))
    c["name"] = "%s-%03d" % (c["name"], i)
    for key in ("golden", "normals_golden"):
        if key in c:
            c[key] = os.path.join(base, c[key])
    if "scene" in c["render"]:
        c["render"]["scene"] = os.path.normpath(os.path.join(base, c["render"]["scene"]))
    cases.append(c)
json.dump({"cases": cases}, open(dst, "w"))
PY
"$bin" golden "$work/m.json" --validation --stats >"$work/out" 2>"$work/err" &
pid=$!
samples=()
seen=0
while kill -0 "$pid" 2>/dev/null; do
  n=$(grep -c '^pass\|^FAIL' "$work/out" 2>/dev/null || true)
  if [ "${n:-0}" -gt "$seen" ]; then
    rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null)
    fds=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
    live=$(grep '^stats: case' "$work/out" | tail -n1 | sed 's/.*live Vulkan objects \([0-9]*\).*/\1/')
    [ -n "$rss" ] && samples+=("$n $rss $fds ${live:-0}")
    seen=$n
  fi
  sleep 0.05
done
wait "$pid"; rc=$?
# Flat means: the second half of the run reaches no higher than the first half did after one
# pass over the suite (every shader variant, texture and scene seen once: the render cache holds
# them from then on). Largest figures, not the first and last samples: the batch heap is on
# transparent huge pages and filled in as cases touch it, so resident memory still rises in steps
# over the first passes, then stays (a leak would keep climbing in the second half).
# Open files and live objects: the smallest count of each half, since the thread that prepares
# the next case may have a golden or scene file open when a sample is taken (a leak raises the
# floor).
warm=27; half=$((cases / 2)); big=1000000000
first="0 0 $big $big"; last="0 0 $big $big"
fold() { # SAMPLE SO-FAR: the larger RSS, the smaller fds and objects, field by field
  read -r n a b c <<<"$1"; read -r m x y z <<<"$2"
  echo "$n $((a > x ? a : x)) $((b < y ? b : y)) $((c < z ? c : z))"
}
for s in "${samples[@]}"; do
  read -r n _ <<<"$s"
  if [ "$n" -ge "$warm" ] && [ "$n" -le "$half" ]; then first=$(fold "$s" "$first"); fi
  if [ "$n" -gt "$half" ]; then last=$(fold "$s" "$last"); fi
done
echo "  by case (RSS MiB, fds, live Vulkan objects), every 25th sample:"
for i in "${!samples[@]}"; do
  [ $((i % 25)) -eq 0 ] || [ "$i" -eq $((${#samples[@]} - 1)) ] || continue
  read -r n r f l <<<"${samples[$i]}"; printf '    case %3d: %4d MiB, %d fds, %d objects\n' "$n" $((r / 1024)) "$f" "$l"
done
read -r _ rss1 fd1 live1 <<<"$first"; read -r _ rss2 fd2 live2 <<<"$last"
echo "golden soak: $cases cases, exit $rc, $(grep -c '^pass' "$work/out") passed"
echo "  cases $warm-$half: largest RSS $((rss1 / 1024)) MiB, fewest fds $fd1, fewest live Vulkan objects $live1;" \
  "cases $((half + 1))-$cases: $((rss2 / 1024)) MiB, $fd2, $live2"
fail=0
[ "$rc" -eq 0 ] || { echo "FAIL exit $rc: $(tail -3 "$work/err")"; fail=1; }
[ "$rss2" -le $((rss1 + 16384)) ] || { echo "FAIL RSS grew by $(((rss2 - rss1) / 1024)) MiB"; fail=1; }
[ "$fd2" -le "$fd1" ] || { echo "FAIL fds grew from $fd1 to $fd2"; fail=1; }
[ "$live2" -le "$live1" ] || { echo "FAIL live Vulkan objects grew from $live1 to $live2"; fail=1; }
exit $fail
