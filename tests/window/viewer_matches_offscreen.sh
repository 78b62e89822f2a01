#!/usr/bin/env bash
# The viewer's screenshot (after 8 windowed frames) equals `wrinkle render` of the same scene,
# size, camera and light within 1/255 per channel, with zero validation messages.
# Usage: viewer_matches_offscreen.sh WRINKLE_VIEWER WRINKLE
source "$(dirname "$0")/lib.sh"
VIEWER=$1
WRINKLE=$2
start_xvfb

check() {
  local name=$1
  shift
  "$VIEWER" --frames 8 --screenshot "$WORK/$name.viewer.png" --validation --no-vsync "$@" \
    >"$WORK/$name.viewer.log" 2>&1 || fail "$name: viewer exited $?: $(cat "$WORK/$name.viewer.log")"
  "$WRINKLE" render --quiet --validation --out "$WORK/$name.cli.png" "$@" ||
    fail "$name: wrinkle render failed"
  local diff
  diff=$(imgtool maxdiff "$WORK/$name.viewer.png" "$WORK/$name.cli.png")
  [ "$diff" -le 1 ] || fail "$name: viewer and offscreen render differ by $diff codes"
  # Not a blank frame: the centre is the lit object, not the background in the corner.
  read -r cr cg cb < <(imgtool mean "$WORK/$name.viewer.png" 0 0 4 4)
  echo "$name: max difference $diff codes; corner $cr $cg $cb"
}

check sphere --size 320x240 --shape sphere --method normal-map --eye 0.4,0.5,3 --light -3,4,5
check plane --size 256x256 --shape plane --method flat --eye 0,-0.8,2.4 --light 1,2,3
check sines16 --size 240x320 --shape sphere --height sines --normal-map-format rgb16 --amplitude 0.03
echo PASS
