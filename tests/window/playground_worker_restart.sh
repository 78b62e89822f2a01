#!/usr/bin/env bash
# The playground restarts its render worker once the heap the worker reports passes
# --worker-heap-budget-mib, and only while it is idle: forced here with a budget of 1 MiB, which
# every reply passes. Checked from the log:
# - a restart comes only once a version's whole ladder (8 methods) is measured: never between
#   those requests, never during one (each request's reply comes back, from the worker it was sent
#   to, and every edit renders: none is lost to a restart);
# - the next render after a restart, a fresh worker drawing the same shader (the file with only a
#   comment added), has the same pixels as the one before it;
# - zero validation messages in the window and all the workers; a negative budget is refused.
# Usage: playground_worker_restart.sh WRINKLE_PLAYGROUND
source "$(dirname "$0")/lib.sh"
PG=$1
EX="$HERE/../../samples/playground/examples"
LADDER=8  # kLadder's methods (samples/playground/playground.h)
start_xvfb
USER_FILE="$WORK/user.glsl"
OUT="$WORK/current.png"
LOG="$WORK/playground.log"

edit() {  # edit SOURCE [COMMENT]: the file replaced in one step
  { cat "$1"; [ -z "${2:-}" ] || echo "// $2"; } >"$WORK/edit.tmp"
  mv "$WORK/edit.tmp" "$USER_FILE"
}
count() { grep -c -- "$1" "$LOG" || true; }
wait_count() {  # wait_count PATTERN N: until N lines match (up to 120 s)
  local deadline=$((SECONDS + 120))
  while [ "$(count "$1")" -lt "$2" ]; do
    [ $SECONDS -lt $deadline ] || fail "fewer than $2 lines '$1' within 120 s: $(cat "$LOG")"
    kill -0 "$PG_PID" 2>/dev/null || fail "the playground exited: $(cat "$LOG" "$WORK/stderr.log")"
    sleep 0.1
  done
}
RESTARTED='^worker restarted while idle'

edit "$EX/ripples.glsl"
# A budget below 0 is refused, naming the option.
set +e
"$PG" "$USER_FILE" --worker-heap-budget-mib -1 --frames 1 >/dev/null 2>"$WORK/negative.err"
code=$?
set -e
[ "$code" -eq 2 ] && grep -q -- "--worker-heap-budget-mib -1: expected a budget in MiB" "$WORK/negative.err" ||
  fail "a negative budget: exit $code: $(cat "$WORK/negative.err")"

"$PG" "$USER_FILE" --watch-out "$OUT" --size 128x128 --validation --stats --deadline-ms 30000 \
  --worker-heap-budget-mib 1 >"$LOG" 2>"$WORK/stderr.log" &
PG_PID=$!
PIDS+=("$PG_PID")
wait_count "$RESTARTED" 1
cp "$OUT" "$WORK/before.png"

# The same shader for a fresh worker: a comment makes the file a new version, not new SPIR-V.
edit "$EX/ripples.glsl" "the same height"
wait_count '^rendered 2$' 1
cp "$OUT" "$WORK/after.png"
wait_count "$RESTARTED" 2
# Another height changes the image (the comparison above can fail), and the restart after it
# keeps the next edit: it renders.
edit "$EX/bricks.glsl"
wait_count '^rendered 3$' 1
cp "$OUT" "$WORK/bricks.png"
wait_count "$RESTARTED" 3
edit "$EX/ripples.glsl" "again"
wait_count '^rendered 4$' 1
cp "$OUT" "$WORK/again.png"
# A user typing on: the next edit while the worker still measures the ladder (the worker is over
# its budget, but busy, then has an edit to render): it renders, and the only restart is at the
# next idle point, after the new version's ladder.
edit "$EX/bricks.glsl" "typing on"
wait_count '^rendered 5$' 1
wait_count "$RESTARTED" 4

wid=$(wait_for_window wrinkle-playground) || fail "no playground window"
close_with_escape "$wid" "$PG_PID" playground "$WORK/stderr.log"
cat "$LOG"

diff=$(imgtool maxdiff "$WORK/before.png" "$WORK/after.png")
[ "$diff" -eq 0 ] || fail "the render after the restart differs from the one before by $diff codes"
[ "$(imgtool maxdiff "$WORK/before.png" "$WORK/bricks.png")" -gt 20 ] || fail "bricks looks like ripples"
[ "$(imgtool maxdiff "$WORK/before.png" "$WORK/again.png")" -eq 0 ] || fail "ripples renders differently later"
[ "$(count '^failed:')" -eq 0 ] || fail "a render failed"

# Walk the log. A restart comes only once the version on show has all its methods measured (the
# ladder's "error METHOD" lines since its "rendered N"); a restart during a request would lose
# that request's reply. It names as the old worker the one every reply since the last restart
# came from, and is printed just before the stats line of the reply that made the worker idle
# (that worker's too); the replies after it come from the new worker.
awk -v ladder="$LADDER" '
  /^rendered [0-9]+$/ { if (measured > 0 && measured < ladder) interrupted++; delete seen; measured = 0 }
  /^error [a-z-]+:/ { if (!($2 in seen)) { seen[$2] = 1; measured++ } }
  /^stats:/ {
    match($0, /worker pid [0-9]+/); pid = substr($0, RSTART + 11, RLENGTH - 11)
    if (old != "") {
      if (pid != old) { print "the reply before a restart from pid " pid ", not " old; bad = 1 }
      old = ""; current = now; next
    }
    if (current != "" && pid != current) { print "a reply from pid " pid ", not " current; bad = 1 }
    current = pid
  }
  /^worker restarted while idle/ {
    match($0, /pid [0-9]+, now [0-9]+/); split(substr($0, RSTART, RLENGTH), f, /[ ,]+/)
    if (f[2] != current) { print "restarted pid " f[2] ", the replies came from " current; bad = 1 }
    if (measured != ladder) { print "a restart with " measured " of " ladder " methods measured"; bad = 1 }
    old = f[2]; now = f[4]; restarts++
  }
  END {
    if (restarts != 4) { print restarts " restarts, not 4"; bad = 1 }
    # The last edit came as 7 methods were still to measure (seconds of work), read within 100 ms.
    if (interrupted != 1) { print interrupted " ladders cut short by an edit, not 1"; bad = 1 }
    exit bad
  }
' "$LOG" || fail "a restart was not at an idle point (above)"
echo "PASS: $(count "$RESTARTED") restarts, each after a whole ladder; the render after one equals the one before"
