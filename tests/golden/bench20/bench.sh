#!/usr/bin/env bash
# The batch benchmark (issue 12, item 2): 20 cases at 256x256 compared by `wrinkle golden` in one
# process, with and without --no-reuse, against one `wrinkle render` at 256x256, each a whole
# process, RUNS times interleaved. Prints each time (wall, and CPU = user + system: on lavapipe the
# rendering itself, steadier than wall time when other work shares the cores), the ranges, the
# ratio of the medians, what the run reused and the load average.
# Usage: tests/golden/bench20/bench.sh [WRINKLE_BIN] [RUNS]   (default build/bin/wrinkle, 5)
set -eu
bin=${1:-build/bin/wrinkle}
runs=${2:-5}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$here/make_manifest.py" "$work" > /dev/null
"$bin" golden "$work/manifest.json" --bless --quiet > /dev/null  # the goldens, and warm caches
timed() {  # KIND COMMAND...: appends "wall cpu" to $work/KIND
  local kind=$1; shift
  /usr/bin/time -f "%e %U %S" -o "$work/t" "$@" > "$work/last.log" 2>&1 || { cat "$work/last.log" >&2; exit 1; }
  awk '{ printf "%.2f %.2f\n", $1, $2 + $3 }' "$work/t" >> "$work/$kind"
}
for i in $(seq "$runs"); do
  timed golden "$bin" golden "$work/manifest.json"
  grep "created" "$work/last.log" > "$work/reuse.txt" || true
  timed noreuse "$bin" golden "$work/manifest.json" --no-reuse
  timed render "$bin" render --size 256x256 --quiet --out "$work/one.png"
done
med() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
stats() {  # KIND COLUMN
  local col=$2
  echo "$(cut -d' ' -f$col "$work/$1" | sort -n | head -1)-$(cut -d' ' -f$col "$work/$1" | sort -n | tail -1) s (median $(cut -d' ' -f$col "$work/$1" | med))"
}
for kind in golden noreuse render; do
  case $kind in golden) what="wrinkle golden, 20 cases at 256x256";; noreuse) what="wrinkle golden --no-reuse";;
    render) what="wrinkle render --size 256x256";; esac
  printf '%-38s wall %s, cpu %s\n' "$what:" "$(stats $kind 1)" "$(stats $kind 2)"
done
ratio() { echo "scale=2; $(cut -d' ' -f$2 "$work/$1" | med) / $(cut -d' ' -f$2 "$work/render" | med)" | bc; }
echo "golden / render (medians): wall $(ratio golden 1)x, cpu $(ratio golden 2)x (goal <= 3x); --no-reuse: wall $(ratio noreuse 1)x, cpu $(ratio noreuse 2)x"
cat "$work/reuse.txt"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
