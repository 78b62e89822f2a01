#!/usr/bin/env bash
# The playground's error view in a window: with --view error the image shown (and written by
# --watch-out) is the heat map `--once --error-out` writes for the same file and options; after
# each reload the window measures the whole ladder, one 'error' line per method, with the numbers
# `--once --compare all` prints; an edit measures every method again, with new numbers; zero
# validation messages in the window and the workers.
# Usage: playground_error_view.sh WRINKLE_PLAYGROUND
source "$(dirname "$0")/lib.sh"
PG=$1
USER_FILE="$WORK/user.glsl"
LOG="$WORK/window.log"
OPTIONS=(--size 96x96 --eye 0,0,3 --ortho 1 --method normal-map --error-scale 1 --timed-frames 1
  --validation --deadline-ms 120000)
cp "$HERE/playground/sines.glsl" "$USER_FILE"

"$PG" "$USER_FILE" --once --out "$WORK/once.png" --error-out "$WORK/once-error.png" --compare all \
  "${OPTIONS[@]}" >"$WORK/once.log" 2>&1 || fail "--once: exit $?: $(cat "$WORK/once.log")"

# Waits (up to 120 s) until the log holds $1 lines matching $2.
wait_lines() {
  local deadline=$((SECONDS + 120))
  while [ $SECONDS -lt $deadline ]; do
    [ "$(grep -c -- "$2" "$LOG" || true)" -ge "$1" ] && return 0
    kill -0 "$PG_PID" 2>/dev/null || fail "the playground exited: $(cat "$LOG")"
    sleep 0.2
  done
  fail "fewer than $1 lines '$2' within 120 s: $(cat "$LOG")"
}

start_xvfb
"$PG" "$USER_FILE" --view error --watch-out "$WORK/shown.png" "${OPTIONS[@]}" >"$LOG" 2>"$WORK/stderr.log" &
PG_PID=$!
PIDS+=("$PG_PID")
wait_lines 8 '^error '
[ "$(imgtool maxdiff "$WORK/shown.png" "$WORK/once-error.png")" -eq 0 ] ||
  fail "the error view is not --once's heat map"
for method in flat blinn-height blinn-analytic normal-map normal-map-cotangent surface-gradient \
  displaced exact; do
  window=$(grep "^error $method:" "$LOG" | sed 's/; gpu.*//')
  once=$(grep "^error $method:" "$WORK/once.log" | sed 's/; gpu.*//')
  [ -n "$window" ] && [ "$window" = "$once" ] || fail "$method: window '$window', --once '$once'"
done
cp "$WORK/shown.png" "$WORK/first.png"

sed 's/0\.01 \*/0.02 */' "$HERE/playground/sines.glsl" >"$WORK/edit.tmp"
mv "$WORK/edit.tmp" "$USER_FILE"
wait_lines 16 '^error '
grep -q '^rendered 2$' "$LOG" || fail "the edit was not rendered: $(cat "$LOG")"
first=$(grep '^error normal-map:' "$LOG" | head -n1 | sed 's/; gpu.*//')
second=$(grep '^error normal-map:' "$LOG" | tail -n1 | sed 's/; gpu.*//')
[ "$first" != "$second" ] || fail "the edit left normal-map's numbers as they were: $second"
[ "$(imgtool maxdiff "$WORK/shown.png" "$WORK/first.png")" -gt 0 ] || fail "the edit left the heat map"

wid=$(wait_for_window wrinkle-playground) || fail "no playground window"
close_with_escape "$wid" "$PG_PID" playground "$WORK/stderr.log"
cat "$LOG"
echo PASS
