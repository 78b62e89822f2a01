#!/usr/bin/env bash
# Soak (issue 13, section 4), not part of ctest (minutes): the playground in a window on a private
# Xvfb, validation on, watches a file that is replaced 500 times: good and broken alternately,
# and twice an endless loop (samples/playground/examples/endless.glsl), killed at the deadline.
# Each edit is waited for by its line (rendered N, error:, timeout:), not by time. The deadline
# (20 s) is far above a good render on a loaded machine (the first, with LLVM, took over 3 s). After each
# render `--stats` prints the live Vulkan objects of the worker and of the window; resident memory
# and open fds of both processes are read from /proc then. Prints the first and last figures;
# fails when live objects or fds differ between the first good render after the first endless
# loop (a fresh worker) and the last, when RSS grew by more than 16 MiB, or on any validation
# message (the playground then exits 1).
# Usage: tests/soak/playground_soak.sh build/bin/wrinkle-playground [RELOADS]
PG=$(realpath "$1")
RELOADS=${2:-500}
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
sample() {  # sample N: RSS and fds of the window process and the worker, the last stats line
  local w rss fds wrss wfds live
  w=$(worker)
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status") fds=$(ls "/proc/$pid/fd" | wc -l)
  wrss=$(awk '/VmRSS/ {print $2}' "/proc/$w/status" 2>/dev/null) wfds=$(ls "/proc/$w/fd" 2>/dev/null | wc -l)
  live=$(grep '^stats:' "$LOG" | tail -n1 | sed 's/.*worker \([0-9a-z]*\), window \([0-9]*\).*/\1 \2/')
  echo "$1 $rss $fds ${wrss:-0} $wfds $live"
}

edit "$EX/ripples.glsl" 0
"$PG" "$FILE" --validation --stats --size 64x64 --deadline-ms 20000 >"$LOG" 2>"$WORK/err" &
pid=$!
PIDS+=("$pid")
wait_more '^rendered ' 0
samples=()
endless1=$((RELOADS / 3)) endless2=$((2 * RELOADS / 3))
for ((i = 1; i <= RELOADS; i++)); do
  if [ "$i" -eq "$endless1" ] || [ "$i" -eq "$endless2" ]; then
    before=$(count '^timeout:'); edit "$EX/endless.glsl" "$i"; wait_more '^timeout:' "$before"
  elif [ $((i % 2)) -eq 1 ]; then
    before=$(count '^error:'); edit "$EX/broken.glsl" "$i"; wait_more '^error:' "$before"
  else
    source=$([ $((i % 4)) -eq 0 ] && echo ripples || echo bricks)
    before=$(count '^rendered '); edit "$EX/$source.glsl" "$i"; wait_more '^rendered ' "$before"
    samples+=("$(sample "$i")")
  fi
  [ $((i % 50)) -eq 0 ] && echo "  reload $i: $(sample "$i")"  # progress: N RSS fds wRSS wfds live
done
xdotool key --window "$(wait_for_window 'wrinkle-playground')" Escape
wait "$pid"; rc=$?
echo "playground soak: $RELOADS reloads, exit $rc; $(count '^rendered ') renders, $(count '^timeout:') timeouts," \
  "$(grep -c '^error:.*heigth' "$LOG") compile errors reported"
echo "  by reload (window RSS MiB / fds, worker RSS MiB / fds, live Vulkan objects worker / window):"
for s in "${samples[@]}"; do
  read -r n r f wr wf lw lwin <<<"$s"
  [ $((n % 50)) -eq 0 ] && printf '  %4d: %4d MiB %2d fds, %4d MiB %2d fds, %s / %s\n' "$n" $((r / 1024)) "$f" $((wr / 1024)) "$wf" "$lw" "$lwin"
done
# Compared: the first render after the first endless loop (its worker is a fresh one, as the
# last's is after the second) and the last render.
first=""
for s in "${samples[@]}"; do read -r n _ <<<"$s"; [ "$n" -gt "$endless1" ] && { first=$s; break; }; done
last=${samples[-1]}
read -r n1 r1 f1 wr1 wf1 lw1 lwin1 <<<"$first"; read -r n2 r2 f2 wr2 wf2 lw2 lwin2 <<<"$last"
echo "  reload $n1: window $((r1 / 1024)) MiB $f1 fds, worker $((wr1 / 1024)) MiB $wf1 fds, live objects $lw1 / $lwin1"
echo "  reload $n2: window $((r2 / 1024)) MiB $f2 fds, worker $((wr2 / 1024)) MiB $wf2 fds, live objects $lw2 / $lwin2"
fail=0
[ "$rc" -eq 0 ] || { echo "FAIL exit $rc: $(tail -3 "$WORK/err")"; fail=1; }
[ "$r2" -le $((r1 + 16384)) ] || { echo "FAIL window RSS grew by $(((r2 - r1) / 1024)) MiB"; fail=1; }
[ "$wr2" -le $((wr1 + 16384)) ] || { echo "FAIL worker RSS grew by $(((wr2 - wr1) / 1024)) MiB"; fail=1; }
[ "$f2" -le "$f1" ] && [ "$wf2" -le "$wf1" ] || { echo "FAIL fds grew ($f1 -> $f2, worker $wf1 -> $wf2)"; fail=1; }
[ "$lw2" = "$lw1" ] && [ "$lwin2" = "$lwin1" ] || { echo "FAIL live Vulkan objects changed"; fail=1; }
exit $fail
