#!/usr/bin/env bash
# The viewer's selections are reproducible: --script sets what the panel and the mouse set (shape,
# method, height and its options, light, orbit, zoom), the viewer prints the `wrinkle render`
# command line of its last frame (the one its panel shows), and that command writes the viewer's
# screenshot within 1/255 per channel, with zero validation messages.
# Usage: viewer_command_line.sh WRINKLE_VIEWER WRINKLE
source "$(dirname "$0")/lib.sh"
VIEWER=$1
WRINKLE=$2
start_xvfb

# check NAME SCRIPT EXPECTED...: the command holds every EXPECTED fragment and renders the same.
check() {
  local name=$1 script=$2
  shift 2
  run_viewer_and_command "$name" "$script"
  for fragment in "$@"; do
    [[ "$cmd" == *"$fragment"* ]] || fail "$name: '$fragment' not in: $cmd"
  done
  [ "$diff" -le 1 ] || fail "$name: viewer and its command line differ by $diff codes: $cmd"
  echo "$name: max difference $diff codes: $cmd"
}

check plane-orbit "2:shape=plane,3:method=blinn-analytic,4:height=bricks,5:orbit=0.4,0.3,6:light=1,2,3,7:zoom=0.8" \
  "--shape plane --method blinn-analytic --height bricks" "--eye " "--light 1,2,3"
check sphere-options "2:height=sines,3:amplitude=0.035,4:frequency=6.5,5:normal-map-format=rgb16" \
  "--shape sphere --method normal-map --height sines --amplitude 0.035 --frequency 6.5 --normal-map-format rgb16"
# The default camera is not moved, so none is stated.
check torus-default-camera "2:shape=torus,3:method=blinn-height" "--shape torus --method blinn-height"
grep -q -- "--eye" <<<"$(sed -n 's/^wrinkle-viewer: the last frame offscreen: //p' "$WORK/torus-default-camera.log")" &&
  fail "torus-default-camera: a camera was stated though none was moved"
# Not the same picture three times: the script changed what is shown.
[ "$(imgtool maxdiff "$WORK/plane-orbit.viewer.png" "$WORK/torus-default-camera.viewer.png")" -gt 20 ] ||
  fail "the scripted selections did not change the picture"
echo PASS
