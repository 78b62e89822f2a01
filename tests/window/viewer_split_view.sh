#!/usr/bin/env bash
# The split view: the columns left of the divider are the frame of the left side's method, the
# columns from the divider on the frame of the right side's, each the image of the `wrinkle render`
# command line the viewer printed for that side, within 1/255 per channel, with zero validation
# messages. The two sides really differ (another method), and the divider follows --script.
# Usage: viewer_split_view.sh WRINKLE_VIEWER WRINKLE
source "$(dirname "$0")/lib.sh"
VIEWER=$1
WRINKLE=$2
start_xvfb

# check NAME SCRIPT: each side against its own command line's image.
check() {
  local name=$1 script=$2
  run_viewer_and_command "$name" "$script"
  local right column width
  right=$(sed -n 's/^wrinkle-viewer: the right side offscreen: //p' "$WORK/$name.log")
  [[ "$right" == "wrinkle render "*" --out right.png" ]] || fail "$name: no right side: $(cat "$WORK/$name.log")"
  read -r column width < <(sed -n 's/^wrinkle-viewer: divider at column \([0-9]*\) of \([0-9]*\)$/\1 \2/p' "$WORK/$name.log")
  [ -n "$column" ] || fail "$name: no divider column: $(cat "$WORK/$name.log")"
  local args=${right#wrinkle render }
  args=${args% --out right.png}
  eval "\"\$WRINKLE\" render --quiet --out \"\$WORK/\$name.right.png\" $args" ||
    fail "$name: the right side's command failed: $right"
  local left_diff right_diff crossed
  left_diff=$(imgtool maxdiff "$WORK/$name.viewer.png" "$WORK/$name.cli.png" 0 "$column")
  right_diff=$(imgtool maxdiff "$WORK/$name.viewer.png" "$WORK/$name.right.png" "$column" "$width")
  [ "$left_diff" -le 1 ] || fail "$name: the left side differs from its command by $left_diff codes: $cmd"
  [ "$right_diff" -le 1 ] || fail "$name: the right side differs from its command by $right_diff codes: $right"
  # Not one method on both sides: the right side's image differs left of the divider.
  crossed=$(imgtool maxdiff "$WORK/$name.viewer.png" "$WORK/$name.right.png" 0 "$column")
  [ "$crossed" -gt 20 ] || fail "$name: both sides show the same method"
  echo "$name: divider at $column of $width; left $left_diff codes ($cmd), right $right_diff codes ($right)"
  divider=$column
}

check torus "2:shape=torus,3:method=flat,4:split=blinn-analytic,5:split-at=0.4,6:orbit=0.2,0.1"
[ "$divider" -eq 96 ] || fail "split-at 0.4 of 240 columns put the divider at $divider"
check sphere-heat "2:height=bricks,3:split=normal-map-cotangent,4:split-at=0.7,5:debug-view=angle-error"
[ "$divider" -eq 168 ] || fail "split-at 0.7 of 240 columns put the divider at $divider"
echo PASS
