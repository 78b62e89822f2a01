#!/usr/bin/env bash
# The playground in a window watches its file: an edit renders a new image; a broken edit keeps
# the last good image and prints FILE:LINE; fixing it recovers; an endless loop is reported at
# the deadline with the killed worker gone; the next good edit renders again; zero validation
# messages in the window and the workers.
# Usage: playground_watch.sh WRINKLE_PLAYGROUND
source "$(dirname "$0")/lib.sh"
PG=$1
EX="$HERE/../../samples/playground/examples"
start_xvfb
USER_FILE="$WORK/user.glsl"
OUT="$WORK/current.png"
LOG="$WORK/playground.log"

# Replaces the watched file in one step, as editors do, so it is never read half-written.
edit() {
  cp "$1" "$WORK/edit.tmp"
  mv "$WORK/edit.tmp" "$USER_FILE"
}
# Waits (up to $2 seconds, default 60: above the deadline) for a line matching $1 in the log.
wait_line() {
  local deadline=$((SECONDS + ${2:-60}))
  while [ $SECONDS -lt $deadline ]; do
    grep -q -- "$1" "$LOG" && return 0
    kill -0 "$PG_PID" 2>/dev/null || fail "the playground exited: $(cat "$LOG")"
    sleep 0.1
  done
  fail "no line '$1' within ${2:-60} s: $(cat "$LOG")"
}

edit "$EX/ripples.glsl"
# A deadline far above any good render's time on a loaded machine (issue 17: 2 s was not), and
# far below the endless example's (hours at this size).
"$PG" "$USER_FILE" --watch-out "$OUT" --size 256x256 --validation --deadline-ms 30000 >"$LOG" 2>"$WORK/stderr.log" &
PG_PID=$!
PIDS+=("$PG_PID")
wait_line "^rendered 1$" 60
cp "$OUT" "$WORK/ripples.png"

edit "$EX/bricks.glsl"
wait_line "^rendered 2$"
cp "$OUT" "$WORK/bricks.png"
[ "$(imgtool maxdiff "$WORK/ripples.png" "$WORK/bricks.png")" -gt 20 ] || fail "the edit did not change the image"

edit "$EX/broken.glsl"
wait_line "^error: .*user.glsl:4: 'heigth' : undeclared identifier"
sleep 0.5
[ "$(imgtool maxdiff "$OUT" "$WORK/bricks.png")" -eq 0 ] || fail "a broken edit changed the image"
grep -q "rendered 3" "$LOG" && fail "a broken edit rendered"

edit "$EX/ripples.glsl"
wait_line "^rendered 3$"
[ "$(imgtool maxdiff "$OUT" "$WORK/ripples.png")" -eq 0 ] || fail "the fixed file renders differently"

t0=$SECONDS
edit "$EX/endless.glsl"
wait_line "^timeout: shader did not finish within 30000 ms (endless loop?)" 90
pid=$(sed -n 's/.*killed worker pid \([0-9]*\).*/\1/p' "$LOG" | tail -n1)
[ -n "$pid" ] && [ ! -e "/proc/$pid" ] || fail "the endless worker $pid still exists"
echo "endless loop reported after $((SECONDS - t0)) s, worker $pid gone"

sed 's/0.006/0.012/' "$EX/ripples.glsl" >"$WORK/ripples2.glsl"
edit "$WORK/ripples2.glsl"
wait_line "^rendered 4$"
[ "$(imgtool maxdiff "$OUT" "$WORK/ripples.png")" -gt 0 ] || fail "the edit after the timeout did not render anew"

wid=$(wait_for_window wrinkle-playground) || fail "no playground window"
close_with_escape "$wid" "$PG_PID" playground "$WORK/stderr.log"
cat "$LOG"
echo PASS
