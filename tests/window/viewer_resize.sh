#!/usr/bin/env bash
# Resizing (and iconifying) the window keeps the viewer rendering: the swapchain and the
# offscreen target follow the new size, with zero validation messages; the last screenshot has
# the last size and still equals the offscreen render at that size.
# Usage: viewer_resize.sh WRINKLE_VIEWER WRINKLE
source "$(dirname "$0")/lib.sh"
VIEWER=$1
WRINKLE=$2
start_xvfb

"$VIEWER" --size 400x300 --frames 40 --validation --no-vsync --eye 0.3,0.4,3 \
  --script "5:320x200,10:640x480,15:iconify,20:restore,25:200x360" \
  --screenshot "$WORK/last.png" >"$WORK/viewer.log" 2>&1 || fail "viewer exited $?: $(cat "$WORK/viewer.log")"
cat "$WORK/viewer.log"
[ "$(imgtool size "$WORK/last.png")" = "200 360" ] || fail "last screenshot is $(imgtool size "$WORK/last.png")"
grep -q "40 frames at 200x360" "$WORK/viewer.log" || fail "the viewer did not render 40 frames"
recreations=$(sed -n 's/.*; \([0-9]*\) swapchain (re)creations.*/\1/p' "$WORK/viewer.log")
[ "${recreations:-0}" -ge 4 ] || fail "expected at least 4 swapchain creations, saw ${recreations:-none}"
"$WRINKLE" render --quiet --size 200x360 --eye 0.3,0.4,3 --out "$WORK/cli.png" || fail "wrinkle render failed"
diff=$(imgtool maxdiff "$WORK/last.png" "$WORK/cli.png")
[ "$diff" -le 1 ] || fail "after resizing, the viewer differs from the offscreen render by $diff codes"
echo PASS
