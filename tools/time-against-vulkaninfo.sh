#!/usr/bin/env bash
# Whole-process time of a wrinkle command against `vulkaninfo --summary` (the floor any Vulkan
# program on this machine pays: loader, lavapipe, instance and device), alternated N times in one
# run so that both see the same load. Prints each pair, the ranges, the ratio of the medians and
# the load average. A benchmark (issue 12 §1, issue 10 §5), not a test.
# usage: tools/time-against-vulkaninfo.sh [-n N] -- WRINKLE-ARGS...
#   e.g. tools/time-against-vulkaninfo.sh -n 10 -- render --shape sphere --method normal-map \
#          --size 1024x1024 --out /tmp/x.png
set -eu
n=10
if [ "${1:-}" = "-n" ]; then n=$2; shift 2; fi
[ "${1:-}" = "--" ] && shift
here=$(cd "$(dirname "$0")" && pwd)
wrinkle=${WRINKLE:-$here/../build/bin/wrinkle}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
seconds() { /usr/bin/time -f %e -o "$tmp/t" "$@" >/dev/null 2>&1; cat "$tmp/t"; }
"$wrinkle" "$@" >/dev/null  # warm: SPIR-V cache, Mesa's shader cache, page cache
for i in $(seq "$n"); do
  v=$(seconds vulkaninfo --summary)
  w=$(seconds "$wrinkle" "$@")
  echo "$v $w" >> "$tmp/pairs"
  echo "run $i: vulkaninfo $v s, wrinkle $w s"
done
python3 - "$tmp/pairs" <<'PY'
import statistics, sys
pairs = [tuple(map(float, l.split())) for l in open(sys.argv[1])]
v = [p[0] for p in pairs]; w = [p[1] for p in pairs]
print(f"vulkaninfo --summary: {min(v):.2f}-{max(v):.2f} s (median {statistics.median(v):.2f})")
print(f"wrinkle:              {min(w):.2f}-{max(w):.2f} s (median {statistics.median(w):.2f})")
print(f"ratio of medians {statistics.median(w) / statistics.median(v):.2f}x; "
      f"per pair {min(b / a for a, b in pairs):.2f}-{max(b / a for a, b in pairs):.2f}x")
PY
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
