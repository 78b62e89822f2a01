#!/usr/bin/env bash
# Without a display both windowed programs say so in one line, name the offscreen path and exit 2.
# Usage: no_display.sh WRINKLE_VIEWER WRINKLE_PLAYGROUND
source "$(dirname "$0")/lib.sh"
unset DISPLAY WAYLAND_DISPLAY
for prog in "$1" "$2 $HERE/../../samples/playground/examples/ripples.glsl"; do
  set +e
  $prog --frames 1 >"$WORK/out.log" 2>"$WORK/err.log"
  code=$?
  set -e
  [ "$code" -eq 2 ] || fail "$prog: exit code $code, expected 2"
  [ "$(wc -l <"$WORK/err.log")" -eq 1 ] || fail "$prog: expected one line, got: $(cat "$WORK/err.log")"
  grep -q "no display" "$WORK/err.log" || fail "$prog: $(cat "$WORK/err.log")"
  grep -Eq "wrinkle render|--once --out" "$WORK/err.log" || fail "$prog names no offscreen path"
  cat "$WORK/err.log"
done
echo PASS
