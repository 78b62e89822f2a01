#!/usr/bin/env bash
# Soak (issue 13, section 4), not part of ctest (minutes): the playground in a window on a private
# Xvfb, validation on, watches a file that is replaced RELOADS times (default 500): broken and good
# alternately, and twice an endless loop (samples/playground/examples/endless.glsl, at a tenth and
# a fifth of the run), killed at the deadline. Each edit is waited for by its line (rendered N,
# error:, timeout:), not by time. The deadline (20 s) is far above a good render on a loaded
# machine (the first, with LLVM, took over 3 s).
#
# The good edits alternate two files. After bricks.glsl the next edit comes as soon as the shown
# method has rendered, while the worker measures the rest of the ladder (a user typing on). After
# ripples.glsl the soak waits until the whole ladder (8 methods) has been measured: the worker is
# then idle with that version's pipelines cached, the same state every time, and that is when
# the figures are sampled: resident memory and open fds of the window from /proc, and from the
# `--stats` line of the ladder's last method the worker's (resident memory, heap in use and fds
# as the worker measured them with its reply) and the live Vulkan objects of both.
#
# The worker is restarted while idle once its heap passes its budget (the default of
# --worker-heap-budget-mib: for each worker, an eighth above its heap after its first whole
# ladder; lavapipe's heap grows by ~70-140 KiB per reload, docs/platform.md), so a restart may come
# at any idle point; the playground prints it before the stats line of the reply that made the
# worker idle, so the samples never see a worker half started.
#
# Fails on any validation message (the playground then exits 1), and, comparing samples:
# - live objects: any sample differing from another (every sample is the same state);
# - fds: the last sample above the first after the first endless loop (a fresh worker);
# - growth from the sample at half the run to the last, of resident memory (RSS) and of the malloc
#   heap in use (`--stats`; a leak that reuses freed pages shows there at once, in RSS only once
#   those are used up: 8 KiB per reload leaked in the window left its RSS flat over 500 reloads):
#   the window's, 4 MiB RSS and 1 MiB heap (4 KiB per reload over the 250 compared);
# - the worker not flat: its largest RSS or heap over the second half of the run more than 12 MiB
#   RSS or 8 MiB heap above their largest over reloads a tenth to half the run (50-250 of 500; its
#   restarts bound it: without them the heap grew by ~20 MiB over 250 reloads, 45 MiB over 500).
#   The margin is for a jump of ~13 MiB of heap that a worker takes once, at no fixed reload
#   (lavapipe's too, docs/platform.md). It sets off most restarts, so a worker's largest sample is
#   its first ladder's heap (~62.5 MiB), what it grew by before the jump (0 to an eighth) and the
#   jump: 75.5 to 84 MiB, and the largest of each half is the largest of a few of those (two runs:
#   79.0 and 82.8, 84.6 and 80.9 MiB);
# - fresh workers starting higher: the smallest RSS or heap of the workers' first samples (each
#   after its first whole ladder) over the second half of the run more than 4 MiB RSS or 1 MiB heap
#   above the smallest over the first half (a worker that took the jump above before its first
#   whole ladder starts ~13 MiB higher: the smallest is the one that did not).
# Usage: tests/soak/playground_soak.sh build/bin/wrinkle-playground [RELOADS]
PG=$(realpath "$1")
RELOADS=${2:-500}
RSS_BOUND=4096 HEAP_BOUND=1024 WORKER_RSS_MARGIN=12288 WORKER_HEAP_MARGIN=8192  # KiB
LADDER=8  # kLadder's methods (samples/playground/playground.h)
source "$(dirname "$0")/../window/lib.sh"
set +e
EX="$HERE/../../samples/playground/examples"
start_xvfb
FILE="$WORK/user.glsl"
LOG="$WORK/out"
edit() {  # edit SOURCE N: the file replaced in one step, with a comment that makes it new
  { cat "$1"; echo "// reload $2"; } >"$WORK/edit.tmp"
  mv "$WORK/edit.tmp" "$FILE"
}
count() { grep -c -- "$1" "$LOG"; }
RESTARTED='^worker restarted while idle'
kib() { awk -v k="$1" 'BEGIN { printf "%.1f MiB", k / 1024 }'; }

wait_more() {  # wait_more PATTERN BEFORE: until more lines than BEFORE match
  for _ in $(seq 1200); do
    [ "$(count "$1")" -gt "$2" ] && return 0
    kill -0 "$pid" 2>/dev/null || { echo "FAIL the playground exited: $(tail -5 "$WORK/err")"; exit 1; }
    sleep 0.05
  done
  echo "FAIL no new '$1' line within 60 s"; exit 1
}
sample() {  # sample N: N, RSS and fds of the window, the worker's RSS, fds and pid, the live objects
  # (worker, window) and heap in use (worker, window): the window's from /proc, the rest from the
  # last stats line (the worker's figures as it sent them with its reply)
  local rss fds lw lwin wh h w wrss wfds
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status") fds=$(ls "/proc/$pid/fd" | wc -l)
  read -r lw lwin wh h w wrss wfds <<<"$(grep '^stats:' "$LOG" | tail -n1 | sed 's/.*worker \([0-9a-z]*\), window \([0-9]*\).*heap in use: worker \([0-9a-z]*\) KiB, window \([0-9]*\) KiB; worker pid \([0-9]*\), resident \([0-9a-z]*\) KiB, fds \([0-9a-z]*\)$/\1 \2 \3 \4 \5 \6 \7/')"
  echo "$1 $rss $fds $wrss $wfds $w $lw $lwin $wh $h"
}

edit "$EX/ripples.glsl" 0
"$PG" "$FILE" --validation --stats --size 64x64 --deadline-ms 20000 >"$LOG" 2>"$WORK/err" &
pid=$!
PIDS+=("$pid")
wait_more '^rendered ' 0
samples=()
endless1=$((RELOADS / 10)) endless2=$((RELOADS / 5)) half=$((RELOADS / 2))
for ((i = 1; i <= RELOADS; i++)); do
  if [ "$i" -eq "$endless1" ] || [ "$i" -eq "$endless2" ]; then
    before=$(count '^timeout:'); edit "$EX/endless.glsl" "$i"; wait_more '^timeout:' "$before"
  elif [ $((i % 2)) -eq 1 ]; then
    before=$(count '^error:'); edit "$EX/broken.glsl" "$i"; wait_more '^error:' "$before"
  elif [ $((i % 4)) -eq 2 ]; then
    before=$(count '^rendered '); edit "$EX/bricks.glsl" "$i"; wait_more '^rendered ' "$before"
  else
    # After a broken file nothing is in flight: this version's ladder gives LADDER stats lines.
    before=$(count '^rendered '); stats=$(count '^stats:')
    edit "$EX/ripples.glsl" "$i"; wait_more '^rendered ' "$before"
    wait_more '^stats:' $((stats + LADDER - 1))
    samples+=("$(sample "$i")")
  fi
  # progress: N RSS fds wRSS wfds wpid live objects (worker, window) heap (worker, window), restarts
  [ $((i % 50)) -eq 0 ] && echo "  reload $i: $(sample "$i"), $(count "$RESTARTED") restarts"
done
xdotool key --window "$(wait_for_window 'wrinkle-playground')" Escape 2>/dev/null  # key-up may miss
wait "$pid"; rc=$?
restarts=$(count "$RESTARTED")
# Each worker's "worker heap budget: B KiB, an eighth above its heap after its first whole ladder
# (H KiB; pid P)"
budgets=$(grep '^worker heap budget:' "$LOG" | sed 's/[^0-9]*\([0-9]*\) KiB.*(\([0-9]*\) KiB; pid.*/\1 \2/')
read -r budget warmup <<<"$(head -n1 <<<"$budgets")"
echo "playground soak: $RELOADS reloads, exit $rc; $(count '^rendered ') renders, $(count '^timeout:') timeouts," \
  "$(grep -c '^error:.*heigth' "$LOG") compile errors reported; $restarts restarts of the idle worker" \
  "(the first worker's heap budget $(kib "${budget:-0}"), an eighth above $(kib "${warmup:-0}") after" \
  "its first whole ladder; $(wc -l <<<"$budgets") budgets set: $(awk '{ printf "%s%.1f", (NR > 1 ? ", " : ""), $1 / 1024 }' <<<"$budgets") MiB)"
echo "  by reload, the worker idle after a whole ladder (window RSS / heap in use / fds, worker RSS /" \
  "heap in use / fds, live Vulkan objects worker / window):"
for s in "${samples[@]}"; do
  read -r n r f wr wf _ lw lwin wh h <<<"$s"
  [ $((n % 40)) -eq 0 ] && printf '  %4d: %s / %s / %2d fds, %s / %s / %2d fds, %s / %s\n' "$n" \
    "$(kib "$r")" "$(kib "$h")" "$f" "$(kib "$wr")" "$(kib "$wh")" "$wf" "$lw" "$lwin"
done
# The first sample after the first endless loop (a fresh worker), the first at half the run, the
# last.
first=() last=${samples[-1]}
for s in "${samples[@]}"; do
  read -r n _ <<<"$s"
  [ "$n" -gt "$endless1" ] && [ ${#first[@]} -eq 0 ] && first+=("$s")
  [ "$n" -ge "$half" ] && [ ${#first[@]} -eq 1 ] && first+=("$s")
done
read -r n1 r1 f1 wr1 wf1 wp1 lw1 lwin1 wh1 h1 <<<"${first[0]}"
read -r nh rh _ wrh _ wph _ _ whh hh <<<"${first[1]}"
read -r n3 r3 f3 wr3 wf3 wp3 lw3 lwin3 wh3 h3 <<<"$last"
figures() {  # figures N RSS HEAP FDS: one process's
  echo "$(kib "$2") resident, $(kib "$3") heap in use, $4 fds"
}
echo "  reload $n1: window $(figures "$n1" "$r1" "$h1" "$f1"); worker $(figures "$n1" "$wr1" "$wh1" "$wf1"); live objects $lw1 / $lwin1"
# Each worker's first sample (its first whole ladder, after a restart or a timeout): "N RSS heap".
fresh=$(printf '%s\n' "${samples[@]}" | awk '!($6 in seen) { seen[$6] = 1; print $1, $4, $9 }')
echo "  fresh workers' first samples (reload: resident / heap):" \
  "$(awk '{ printf "%s%d: %.1f / %.1f", (NR > 1 ? ", " : ""), $1, $2 / 1024, $3 / 1024 }' <<<"$fresh") MiB"
# The smallest of those over each half of the run: where a fresh worker starts.
smallest() {  # smallest FIELD FIRST|SECOND
  awk -v f="$1" -v h="$half" -v w="$2" '(w == "FIRST") == ($1 <= h) { if (m == "" || $f < m) m = $f } END { print m }' <<<"$fresh"
}
fr1=$(smallest 2 FIRST) fh1=$(smallest 3 FIRST) fr2=$(smallest 2 SECOND) fh2=$(smallest 3 SECOND)
echo "  reload $nh: window $(kib "$rh") resident, $(kib "$hh") heap; worker $(kib "$wrh") resident, $(kib "$whh") heap"
echo "  reload $n3: window $(figures "$n3" "$r3" "$h3" "$f3"); worker $(figures "$n3" "$wr3" "$wh3" "$wf3"); live objects $lw3 / $lwin3"
# The worker's largest RSS and heap over reloads a tenth to half the run (50-250 of 500), and
# over the rest.
range() {  # range FIELD FROM TO: "min max" of a sample field over FROM <= N <= TO
  printf '%s\n' "${samples[@]}" | awk -v f="$1" -v a="$2" -v b="$3" \
    '$1 >= a && $1 <= b { if (min == "" || $f < min) min = $f; if ($f > max) max = $f } END { print min, max }'
}
read -r erss_lo erss <<<"$(range 4 "$endless1" "$half")"
read -r eheap_lo eheap <<<"$(range 9 "$endless1" "$half")"
read -r lrss_lo lrss <<<"$(range 4 $((half + 1)) "$RELOADS")"
read -r lheap_lo lheap <<<"$(range 9 $((half + 1)) "$RELOADS")"
echo "  worker over reloads $endless1-$half: resident $(kib "$erss_lo") to $(kib "$erss"), heap $(kib "$eheap_lo") to" \
  "$(kib "$eheap"); over $((half + 1))-$RELOADS: resident $(kib "$lrss_lo") to $(kib "$lrss"), heap" \
  "$(kib "$lheap_lo") to $(kib "$lheap")"
echo "  growth over reloads $nh-$n3 (KiB): window resident $((r3 - rh)), heap $((h3 - hh));" \
  "worker's largest, second half over first: resident $((lrss - erss)), heap $((lheap - eheap));" \
  "fresh workers' smallest, second half over first: resident $((fr2 - fr1)), heap $((fh2 - fh1))"
fail=0
check() {  # check WHAT GROWTH BOUND (KiB)
  [ "$2" -le "$3" ] || { echo "FAIL $1 grew by $2 KiB (bound $3 KiB)"; fail=1; }
}
[ "$rc" -eq 0 ] || { echo "FAIL exit $rc: $(tail -3 "$WORK/err")"; fail=1; }
[ -n "$budget" ] && awk '$1 != $2 + int($2 / 8) { exit 1 }' <<<"$budgets" ||
  { echo "FAIL a heap budget not an eighth above its warm-up's heap: $budgets"; fail=1; }
check "the window's resident memory" $((r3 - rh)) "$RSS_BOUND"
check "the window's heap in use" $((h3 - hh)) "$HEAP_BOUND"
check "the worker's largest resident memory" $((lrss - erss)) "$WORKER_RSS_MARGIN"
check "the worker's largest heap in use" $((lheap - eheap)) "$WORKER_HEAP_MARGIN"
check "a fresh worker's smallest resident memory" $((fr2 - fr1)) "$RSS_BOUND"
check "a fresh worker's smallest heap in use" $((fh2 - fh1)) "$HEAP_BOUND"
[ "$f3" -le "$f1" ] && [ "$wf3" -le "$wf1" ] || { echo "FAIL fds grew ($f1 -> $f3, worker $wf1 -> $wf3)"; fail=1; }
live=$(for s in "${samples[@]}"; do read -r _ _ _ _ _ _ lw lwin _ <<<"$s"; echo "$lw / $lwin"; done | sort | uniq -c)
[ "$(wc -l <<<"$live")" -eq 1 ] ||
  { echo "FAIL live Vulkan objects differ between samples (count, worker / window):"; echo "$live"; fail=1; }
# N, RSS KiB, fds (window), RSS KiB, fds, pid (worker), live objects (worker, window), heap KiB (worker, window)
printf '%s\n' "${samples[@]}" >"$WORK/samples"
[ "$fail" -eq 0 ] || echo "  every sample: $WORK/samples"
exit $fail
