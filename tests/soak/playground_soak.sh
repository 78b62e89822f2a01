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
# the figures are sampled: resident memory and open fds of the window and the worker from /proc,
# and the live Vulkan objects of both from the `--stats` line of the ladder's last method.
#
# Fails on any validation message (the playground then exits 1), and, comparing samples:
# - live objects: any sample differing from another (every sample is the same state);
# - fds: the last sample above the first after the first endless loop (a fresh worker);
# - growth from the sample at half the run to the last, of resident memory (RSS) and of the malloc
#   heap in use (`--stats`; a leak that reuses freed pages shows there at once, in RSS only once
#   those are used up: 8 KiB per reload leaked in the window left its RSS flat over 500 reloads).
#   The window: 4 MiB RSS, 1 MiB heap (4 KiB per reload over the 250 compared). The worker (the one
#   started after the second endless loop, 150 reloads old at half the run): lavapipe's own heap
#   grows by ~80 KiB per reload (its queue thread's, with every new version's pipelines; not a
#   plateau: linear from 62 to 107 MiB over 400 reloads), so its bounds are that measured growth
#   with a margin, 24 MiB heap and 36 MiB RSS over 250 reloads, and a leak of our own in the
#   worker must pass ~16 KiB per reload to be seen (README.md has the figures);
# - a fresh worker after the second endless loop more than 4 MiB RSS or 1 MiB heap above the one
#   after the first, both sampled after their first whole ladder.
# Usage: tests/soak/playground_soak.sh build/bin/wrinkle-playground [RELOADS]
PG=$(realpath "$1")
RELOADS=${2:-500}
RSS_BOUND=4096 HEAP_BOUND=1024 WORKER_RSS_BOUND=36864 WORKER_HEAP_BOUND=24576  # KiB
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
wait_more() {  # wait_more PATTERN BEFORE: until more lines than BEFORE match
  for _ in $(seq 1200); do
    [ "$(count "$1")" -gt "$2" ] && return 0
    kill -0 "$pid" 2>/dev/null || { echo "FAIL the playground exited: $(tail -5 "$WORK/err")"; exit 1; }
    sleep 0.05
  done
  echo "FAIL no new '$1' line within 60 s"; exit 1
}
worker() { pgrep -P "$pid" | head -n1; }
sample() {  # sample N: N, RSS and fds of the window and the worker, the worker's pid, the last stats line's
  # live objects (worker, window) and heap in use (worker, window)
  local w rss fds wrss wfds live
  w=$(worker)
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status") fds=$(ls "/proc/$pid/fd" | wc -l)
  wrss=$(awk '/VmRSS/ {print $2}' "/proc/$w/status" 2>/dev/null) wfds=$(ls "/proc/$w/fd" 2>/dev/null | wc -l)
  live=$(grep '^stats:' "$LOG" | tail -n1 |
    sed 's/.*worker \([0-9a-z]*\), window \([0-9]*\).*heap in use: worker \([0-9a-z]*\) KiB, window \([0-9]*\) KiB/\1 \2 \3 \4/')
  echo "$1 $rss $fds ${wrss:-0} $wfds ${w:-0} $live"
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
  [ $((i % 50)) -eq 0 ] && echo "  reload $i: $(sample "$i")"  # progress: N RSS fds wRSS wfds wpid live
done
xdotool key --window "$(wait_for_window 'wrinkle-playground')" Escape 2>/dev/null  # key-up may miss
wait "$pid"; rc=$?
echo "playground soak: $RELOADS reloads, exit $rc; $(count '^rendered ') renders, $(count '^timeout:') timeouts," \
  "$(grep -c '^error:.*heigth' "$LOG") compile errors reported"
echo "  by reload, the worker idle after a whole ladder (window RSS / heap in use / fds, worker RSS /" \
  "heap in use / fds, live Vulkan objects worker / window):"
kib() { awk -v k="$1" 'BEGIN { printf "%.1f MiB", k / 1024 }'; }
for s in "${samples[@]}"; do
  read -r n r f wr wf _ lw lwin wh h <<<"$s"
  [ $((n % 40)) -eq 0 ] && printf '  %4d: %s / %s / %2d fds, %s / %s / %2d fds, %s / %s\n' "$n" \
    "$(kib "$r")" "$(kib "$h")" "$f" "$(kib "$wr")" "$(kib "$wh")" "$wf" "$lw" "$lwin"
done
# The first sample after each endless loop (a fresh worker each), the first at half the run, the
# last.
first=() last=${samples[-1]}
for s in "${samples[@]}"; do
  read -r n _ <<<"$s"
  [ "$n" -gt "$endless1" ] && [ ${#first[@]} -eq 0 ] && first+=("$s")
  [ "$n" -gt "$endless2" ] && [ ${#first[@]} -eq 1 ] && first+=("$s")
  [ "$n" -ge "$half" ] && [ ${#first[@]} -eq 2 ] && first+=("$s")
done
read -r n1 r1 f1 wr1 wf1 wp1 lw1 lwin1 wh1 h1 <<<"${first[0]}"
read -r n2 _ _ wr2 _ wp2 _ _ wh2 _ <<<"${first[1]}"
read -r nh rh _ wrh _ wph _ _ whh hh <<<"${first[2]}"
read -r n3 r3 f3 wr3 wf3 wp3 lw3 lwin3 wh3 h3 <<<"$last"
figures() {  # figures N RSS HEAP FDS: one process's
  echo "$(kib "$2") resident, $(kib "$3") heap in use, $4 fds"
}
echo "  reload $n1: window $(figures "$n1" "$r1" "$h1" "$f1"); worker $(figures "$n1" "$wr1" "$wh1" "$wf1"); live objects $lw1 / $lwin1"
echo "  reload $n2: a fresh worker (pid $wp2) $(kib "$wr2") resident, $(kib "$wh2") heap in use"
echo "  reload $nh: window $(kib "$rh") resident, $(kib "$hh") heap; worker $(kib "$wrh") resident, $(kib "$whh") heap"
echo "  reload $n3: window $(figures "$n3" "$r3" "$h3" "$f3"); worker $(figures "$n3" "$wr3" "$wh3" "$wf3"); live objects $lw3 / $lwin3"
echo "  growth over reloads $nh-$n3 (KiB): window resident $((r3 - rh)), heap $((h3 - hh));" \
  "worker resident $((wr3 - wrh)), heap $((wh3 - whh)); fresh worker to fresh worker: resident" \
  "$((wr2 - wr1)), heap $((wh2 - wh1))"
fail=0
check() {  # check WHAT GROWTH BOUND (KiB)
  [ "$2" -le "$3" ] || { echo "FAIL $1 grew by $2 KiB (bound $3 KiB)"; fail=1; }
}
[ "$rc" -eq 0 ] || { echo "FAIL exit $rc: $(tail -3 "$WORK/err")"; fail=1; }
[ "$wp2" = "$wph" ] && [ "$wp2" = "$wp3" ] ||
  { echo "FAIL the worker was restarted after reload $n2 (pid $wp2, then $wph, $wp3)"; fail=1; }
check "the window's resident memory" $((r3 - rh)) "$RSS_BOUND"
check "the window's heap in use" $((h3 - hh)) "$HEAP_BOUND"
check "the worker's resident memory" $((wr3 - wrh)) "$WORKER_RSS_BOUND"
check "the worker's heap in use" $((wh3 - whh)) "$WORKER_HEAP_BOUND"
check "a fresh worker's resident memory" $((wr2 - wr1)) "$RSS_BOUND"
check "a fresh worker's heap in use" $((wh2 - wh1)) "$HEAP_BOUND"
[ "$f3" -le "$f1" ] && [ "$wf3" -le "$wf1" ] || { echo "FAIL fds grew ($f1 -> $f3, worker $wf1 -> $wf3)"; fail=1; }
live=$(for s in "${samples[@]}"; do read -r _ _ _ _ _ _ lw lwin _ <<<"$s"; echo "$lw / $lwin"; done | sort | uniq -c)
[ "$(wc -l <<<"$live")" -eq 1 ] ||
  { echo "FAIL live Vulkan objects differ between samples (count, worker / window):"; echo "$live"; fail=1; }
# N, RSS KiB, fds (window), RSS KiB, fds, pid (worker), live objects (worker, window), heap KiB (worker, window)
printf '%s\n' "${samples[@]}" >"$WORK/samples"
[ "$fail" -eq 0 ] || echo "  every sample: $WORK/samples"
exit $fail
