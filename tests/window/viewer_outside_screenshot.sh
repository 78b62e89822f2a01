#!/usr/bin/env bash
# What the X server shows (xwd -root of the Xvfb screen) is the viewer's picture: the centre and
# a background corner of the window match the viewer's own screenshot (taken with its P key)
# within a few codes. This checks each present path itself (format, copy and present): the Vulkan
# swapchain, and X11 shared memory (MIT-SHM, which Xvfb has), each named in the viewer's report.
# Usage: viewer_outside_screenshot.sh WRINKLE_VIEWER
source "$(dirname "$0")/lib.sh"
VIEWER=$1
start_xvfb
cd "$WORK"

# check PATH: runs the viewer with --present PATH and compares the window with its screenshot.
check() {
  local path=$1
  rm -f "$WORK/wrinkle-viewer-000.png"
  # The last run's Escape key-up may have gone to its window as it closed, leaving the key down
  # in the server: its auto-repeat would close this run's window. Released here for the server.
  xdotool keyup Escape 2>/dev/null || true
  "$VIEWER" --size 320x240 --hide-ui --validation --eye 0.4,0.5,3 --present "$path" >"$WORK/viewer.log" 2>&1 &
  VIEWER_PID=$!
  PIDS+=("$VIEWER_PID")
  wid=$(wait_for_window wrinkle-viewer) || fail "no viewer window appeared: $(cat "$WORK/viewer.log")"
  sleep 1  # a few frames presented
  xdotool key --window "$wid" p
  for _ in $(seq 100); do [ -s "$WORK/wrinkle-viewer-000.png" ] && break; sleep 0.05; done
  [ -s "$WORK/wrinkle-viewer-000.png" ] || fail "the P key wrote no screenshot: $(cat "$WORK/viewer.log")"
  xwd -root -silent -display "$DISPLAY" >"$WORK/root.xwd"
  # OpenImageIO reads no XWD: xwdtopnm turns the dump into a PPM (16 bits a sample, the colour
  # masks' 8-bit codes times 257), pamdepth back into the 8-bit codes themselves.
  { xwdtopnm "$WORK/root.xwd" | pamdepth 255 >"$WORK/root.ppm"; } 2>"$WORK/netpbm.log" ||
    fail "xwdtopnm: $(cat "$WORK/netpbm.log")"
  close_with_escape "$wid" "$VIEWER_PID" viewer "$WORK/viewer.log"

  eval "$(xdotool getwindowgeometry --shell "$wid" 2>/dev/null || echo X=0 Y=0)"
  ox=${X:-0}
  oy=${Y:-0}
  for region in "130 90 60 60" "0 0 12 12" "300 220 16 16" "40 100 40 40"; do
    read -r x y w h <<<"$region"
    own=$(imgtool mean "$WORK/wrinkle-viewer-000.png" "$x" "$y" "$w" "$h")
    outside=$(imgtool mean "$WORK/root.ppm" $((ox + x)) $((oy + y)) "$w" "$h")
    echo "region $region: viewer $own, X server $outside"
    python3 - "$own" "$outside" <<'PY' || fail "region $region differs"
import sys
a = [float(v) for v in sys.argv[1].split()]
b = [float(v) for v in sys.argv[2].split()]
sys.exit(0 if max(abs(p - q) for p, q in zip(a, b)) <= 3.0 else 1)
PY
  done
  # The report names the path the frames took: a fallback would not be the path under test.
  local shown
  shown=$(sed -n 's/.* on .*, \([^;]*\); median frame .*/\1/p' "$WORK/viewer.log")
  echo "$path: the viewer reports '$shown'"
  case "$path" in
    x11-shm) [ "$shown" = x11-shm ] || fail "--present x11-shm reported '$shown'" ;;
    *) [ -n "$shown" ] && [ "$shown" != x11-shm ] || fail "--present $path reported '$shown'" ;;
  esac
}

check swapchain
check x11-shm
echo PASS
