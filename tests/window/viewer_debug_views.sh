#!/usr/bin/env bash
# Each debug view the viewer shows (set by --script, as the panel sets it) is the image
# `wrinkle render --debug-view` writes for the same view: the viewer's screenshot and the output of
# the command line it printed agree within 1/255 per channel, with zero validation messages. The
# views differ from one another and from the lit frame, so the view was really changed.
# Usage: viewer_debug_views.sh WRINKLE_VIEWER WRINKLE
source "$(dirname "$0")/lib.sh"
VIEWER=$1
WRINKLE=$2
start_xvfb

# check NAME SCRIPT: as the view's name says, and the same picture offscreen.
check() {
  local name=$1 script=$2
  run_viewer_and_command "$name" "$script"
  [ "$diff" -le 1 ] || fail "$name: viewer and its command line differ by $diff codes: $cmd"
  echo "$name: max difference $diff codes: $cmd"
}

views=(shading-normal geometric-normal tangent bitangent handedness uv normal-texture angle-error)
check lit "2:shape=torus,3:orbit=0.3,0.2"
for view in "${views[@]}"; do
  check "$view" "2:shape=torus,3:orbit=0.3,0.2,4:debug-view=$view"
  [[ "$cmd" == *"--debug-view $view"* ]] || fail "$view: '--debug-view $view' not in: $cmd"
  [ "$(imgtool maxdiff "$WORK/lit.viewer.png" "$WORK/$view.viewer.png")" -gt 20 ] ||
    fail "$view: the same picture as the lit frame"
done
[ "$(imgtool maxdiff "$WORK/tangent.viewer.png" "$WORK/bitangent.viewer.png")" -gt 20 ] ||
  fail "tangent and bitangent show the same picture"
# The heat map's scale is part of the view.
check angle-scale "2:shape=torus,3:method=blinn-height,4:debug-view=angle-error,5:debug-scale=2.5"
[[ "$cmd" == *"--debug-scale 2.5"* ]] || fail "angle-scale: '--debug-scale 2.5' not in: $cmd"
echo PASS
