#!/usr/bin/env bash
# The split view: the columns left of the divider are the frame of the left side's method, the
# columns from the divider on the frame of the right side's, each the image of the `wrinkle render`
# command line the viewer printed for that side, within 1/255 per channel, with zero validation
# messages. The two sides really differ (another method), the divider follows --script, and a drag
# that starts on the divider moves it.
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

# Dragging the divider: each step waits until the viewer has drawn a frame after it (a screenshot
# asked for by the P key is written at the end of the frame that saw the key; the file, since the
# log is written at exit), so no step depends on how fast the viewer runs.
viewer_abs=$(realpath "$VIEWER")
(cd "$WORK" && exec "$viewer_abs" --size 240x200 --validation --no-vsync --hide-ui --script "1:split=exact" >"$WORK/drag.log" 2>&1) &
viewer_pid=$!
PIDS+=("$viewer_pid")
id=$(wait_for_window wrinkle-viewer) || fail "drag: no viewer window: $(cat "$WORK/drag.log")"
shots=0
# frame_after: press P and wait (up to 60 s) for the screenshot of a frame after this moment.
frame_after() {
  xdotool key --window "$id" p
  local name
  name=$(printf 'wrinkle-viewer-%03d.png' "$shots")
  for _ in $(seq 600); do [ -s "$WORK/$name" ] && break; sleep 0.1; done
  [ -s "$WORK/$name" ] || fail "drag: no frame after step $shots: $(cat "$WORK/drag.log")"
  shots=$((shots + 1))
}
frame_after  # the split is on from frame 1
xdotool mousemove --window "$id" 120 100
frame_after
xdotool mousedown 1
frame_after
xdotool mousemove --window "$id" 60 100
frame_after
xdotool mouseup 1
frame_after
# The key-up may reach a window that is already gone: only the exit below counts.
xdotool key --window "$id" Escape 2>/dev/null || true
# Exit 1 with any validation message.
wait "$viewer_pid" || fail "drag: the viewer exited $?: $(cat "$WORK/drag.log")"
grep -q "divider at column 60 of 240" "$WORK/drag.log" ||
  fail "drag: the divider did not follow the mouse from column 120 to 60: $(grep divider "$WORK/drag.log")"
echo "drag: $(grep divider "$WORK/drag.log")"
echo PASS
