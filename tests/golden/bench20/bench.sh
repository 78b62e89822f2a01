#!/usr/bin/env bash
# The batch benchmark (issue 12, item 2): 20 cases at 256x256 through `wrinkle golden` in one
# process against one `wrinkle render` at 256x256, each as a whole process, RUNS times
# interleaved; prints every time, the ranges, their ratio and the load average.
# Usage: tests/golden/bench20/bench.sh [WRINKLE_BIN] [RUNS]   (default build/bin/wrinkle, 5)
set -eu
bin=${1:-build/bin/wrinkle}
runs=${2:-5}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$here/make_manifest.py" "$work" > /dev/null
"$bin" golden "$work/manifest.json" --bless --quiet > /dev/null  # goldens, and warm caches
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" > "$work/last.log" 2>&1 || { cat "$work/last.log" >&2; exit 1; }; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
g=() r=() n=()
for i in $(seq "$runs"); do
  g+=("$(seconds "$bin" golden "$work/manifest.json")")
  grep "created" "$work/last.log" | head -1 > "$work/reuse.txt" || true
  n+=("$(seconds "$bin" golden "$work/manifest.json" --no-reuse)")
  r+=("$(seconds "$bin" render --size 256x256 --quiet --out "$work/one.png")")
done
range() { printf '%s\n' "$@" | sort -n | awk 'NR == 1 { lo = $1 } { hi = $1 } END { printf "%.2f-%.2f s", lo, hi }'; }
med() { printf '%s\n' "$@" | sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "wrinkle golden, 20 cases at 256x256:        $(range "${g[@]}") (median $(med "${g[@]}") s): ${g[*]}"
echo "wrinkle golden --no-reuse:                  $(range "${n[@]}") (median $(med "${n[@]}") s): ${n[*]}"
echo "wrinkle render --size 256x256 (one case):   $(range "${r[@]}") (median $(med "${r[@]}") s): ${r[*]}"
echo "median ratio golden / render: $(echo "scale=2; $(med "${g[@]}") / $(med "${r[@]}")" | bc)x (goal <= 3x); --no-reuse $(echo "scale=2; $(med "${n[@]}") / $(med "${r[@]}")" | bc)x"
cat "$work/reuse.txt"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
