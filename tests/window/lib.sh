# Shared by the window tests: a private Xvfb on a display number it picks itself (-displayfd),
# a private XDG_RUNTIME_DIR, validation on, two lavapipe threads, and a trap that ends Xvfb and
# every process the test started (by their ids) however the test exits.
set -euo pipefail

# Debian's python3 (not whatever `python3` is first on PATH): python3-openimageio installs for it.
PYTHON_OIIO=/usr/bin/python3
for tool in Xvfb xdotool xwd xwdtopnm pamdepth python3 "$PYTHON_OIIO"; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIP: $tool is not installed (tools/setup-debian12.sh installs it)"
    exit 77
  fi
done
if ! "$PYTHON_OIIO" -c 'import OpenImageIO, numpy' 2>/dev/null; then
  echo "SKIP: $PYTHON_OIIO cannot import OpenImageIO and numpy (tools/setup-debian12.sh installs" \
    "python3-openimageio and python3-numpy)"
  exit 77
fi

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
WORK="$(mktemp -d /tmp/wrinkle-window-test.XXXXXX)"
export XDG_RUNTIME_DIR="$WORK/run"
mkdir -m 700 "$XDG_RUNTIME_DIR"
export LP_NUM_THREADS=2
export XDG_CACHE_HOME="$WORK/cache"  # no SPIR-V cache shared with other runs
# Nothing of the caller's X session: start_xvfb sets DISPLAY, and no cookie file is sent.
unset DISPLAY
export XAUTHORITY="$WORK/no-xauthority"
PIDS=()
XVFB_PID=""

# Ends a process we started and reaps it: SIGTERM, up to 5 s to exit, then SIGKILL.
end_process() {
  local pid=$1
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

cleanup() {
  local code=$?
  for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
  # Xvfb removes its own socket when it exits on SIGTERM. A stale /tmp/.X11-unix/X<n> (after a
  # SIGKILL) is not removed here: another server may already own that number again, and the next
  # server that picks it replaces the file itself. -displayfd servers write no /tmp/.X<n>-lock.
  if [ -n "$XVFB_PID" ]; then end_process "$XVFB_PID"; fi
  if [ "$code" -eq 0 ]; then rm -rf "$WORK"; else echo "test files kept in $WORK" >&2; fi
  exit "$code"
}
trap cleanup EXIT INT TERM

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Starts the test's own X server and exports its DISPLAY once it answers a client.
# -noreset: by default an X server resets when its last client disconnects, and a reset closes
# every connection accepted but not yet set up. A test's short-lived clients (xdotool polling for a
# window, this function's probe) then drop a viewer that connects at the same moment: "Failed to
# open display" on a display that exists (issue 17). Without resets, a connection queued on the
# listening socket is always served. -displayfd: the server picks a free number itself (it binds
# the abstract socket @/tmp/.X11-unix/X<n>, which only one process can hold, so parallel tests
# never share one) and reports it only once its sockets listen. Arguments are the server's too
# (e.g. -extension MIT-SHM: a server without it). One server at a time: stop_xvfb ends it.
start_xvfb() {
  local fdfile="$WORK/display"
  : >"$fdfile"
  Xvfb -displayfd 3 -noreset -nolisten tcp -screen 0 1280x720x24 "$@" \
    3>"$fdfile" >"$WORK/xvfb.log" 2>&1 &
  XVFB_PID=$!
  # The number arrives as one line; wait for its newline, not merely for a non-empty file.
  for _ in $(seq 600); do
    [ "$(wc -l <"$fdfile")" -ge 1 ] && break
    kill -0 "$XVFB_PID" 2>/dev/null || fail "Xvfb did not start: $(cat "$WORK/xvfb.log")"
    sleep 0.05
  done
  [ "$(wc -l <"$fdfile")" -ge 1 ] || fail "Xvfb reported no display within 30 s"
  local number
  number=$(head -n1 "$fdfile")
  [[ "$number" =~ ^[0-9]+$ ]] || fail "Xvfb reported display '$number'"
  export DISPLAY=":$number"
  # A client must get through before the test starts its own: otherwise a failure there would
  # blame the program under test for a server that is not up.
  local geometry=""
  for _ in $(seq 100); do
    geometry=$(xdotool getdisplaygeometry 2>/dev/null) && break
    kill -0 "$XVFB_PID" 2>/dev/null || fail "Xvfb on $DISPLAY exited: $(cat "$WORK/xvfb.log")"
    sleep 0.1
  done
  [ "$geometry" = "1280 720" ] ||
    fail "no client could use Xvfb on $DISPLAY (got '$geometry'): $(cat "$WORK/xvfb.log")"
}

stop_xvfb() {
  if [ -n "$XVFB_PID" ]; then end_process "$XVFB_PID"; fi
  XVFB_PID=""
  unset DISPLAY
}

# Image facts through OpenImageIO (PNG, and PPM from `xwdtopnm | pamdepth 255`), 8-bit files
# only, codes as stored (alpha neither applied nor compared; grey counts as r = g = b):
#   imgtool size FILE             -> "W H"
#   imgtool maxdiff A B [X0 X1]   -> largest per-channel difference in codes (RGB), over the
#                                    columns [X0, X1) when given; 255 and a message on stderr when
#                                    the sizes differ
#   imgtool mean FILE X Y W H     -> "r g b", the mean of the region, two decimals
imgtool() {
  "$PYTHON_OIIO" - "$@" <<'PY'
import sys
import numpy as np
import OpenImageIO as oiio


def read(path):
    config = oiio.ImageSpec()
    config.attribute('oiio:UnassociatedAlpha', 1)  # as stored: no premultiplication on read
    inp = oiio.ImageInput.open(path, config)
    if inp is None:
        raise SystemExit(f'{path}: {oiio.geterror()}')
    spec = inp.spec()
    if spec.format != oiio.UINT8:
        raise SystemExit(f'{path}: {spec.format} channels, only 8-bit images')
    pixels = inp.read_image(oiio.UINT8)
    inp.close()
    if pixels is None:
        raise SystemExit(f'{path}: cannot read the pixels')
    if spec.nchannels >= 3:
        return pixels[:, :, :3].astype(np.int32)
    return np.repeat(pixels[:, :, :1], 3, axis=2).astype(np.int32)


cmd, args = sys.argv[1], sys.argv[2:]
if cmd == 'size':
    h, w, _ = read(args[0]).shape
    print(w, h)
elif cmd == 'maxdiff':
    a, b = read(args[0]), read(args[1])
    if a.shape != b.shape:
        print(f'sizes differ: {a.shape[1]}x{a.shape[0]} and {b.shape[1]}x{b.shape[0]}',
              file=sys.stderr)
        print(255)
    else:
        x0, x1 = (int(args[2]), int(args[3])) if len(args) > 3 else (0, a.shape[1])
        if not 0 <= x0 < x1 <= a.shape[1]:
            raise SystemExit(f'columns {x0} to {x1} outside {a.shape[1]}')
        print(int(np.abs(a[:, x0:x1] - b[:, x0:x1]).max()))
elif cmd == 'mean':
    rgb = read(args[0])
    x, y, w, h = map(int, args[1:5])
    if x < 0 or y < 0 or w < 1 or h < 1 or x + w > rgb.shape[1] or y + h > rgb.shape[0]:
        raise SystemExit(f'{args[0]}: region {x} {y} {w} {h} outside {rgb.shape[1]}x{rgb.shape[0]}')
    print(' '.join(f'{v:.2f}' for v in rgb[y:y + h, x:x + w].reshape(-1, 3).mean(axis=0)))
else:
    raise SystemExit(f'imgtool: unknown command {cmd}')
PY
}

# Waits (up to 60 s) until a window whose name is $1 is mapped; prints its id.
wait_for_window() {
  for _ in $(seq 600); do
    if id=$(xdotool search --onlyvisible --name "$1" 2>/dev/null | head -n1) && [ -n "$id" ]; then
      echo "$id"
      return 0
    fi
    sleep 0.1
  done
  return 1
}

# close_with_escape WINDOW PID WHAT LOG: presses Escape in WINDOW and requires the program PID
# (named WHAT in messages) to exit within 5 s with code 0; LOG is shown when it does not.
close_with_escape() {
  local wid=$1 pid=$2 what=$3 log=$4
  # The key-up may reach a window that is already gone: only the exit below counts.
  xdotool key --window "$wid" Escape 2>/dev/null || true
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
  kill -0 "$pid" 2>/dev/null && fail "the $what did not exit on Escape"
  wait "$pid" || fail "the $what exited $?: $(cat "$log")"
}

# run_viewer_and_command NAME SCRIPT [VIEWER ARGS...]: runs "$VIEWER" for 10 frames at 240x200 with
# validation and --script SCRIPT, saving its screenshot as $WORK/NAME.viewer.png, then runs the
# `wrinkle render` command line the viewer printed for its last frame ("$WRINKLE", with --out
# $WORK/NAME.cli.png). Sets $cmd (the printed command) and $diff (the largest difference between
# the two images, in codes). The printed words are shell-quoted, so the shell reads them back as
# the viewer meant them; the viewer ran with --validation, so the command holds it.
run_viewer_and_command() {
  local name=$1 script=$2
  shift 2
  "$VIEWER" --frames 10 --size 240x200 --validation --no-vsync --script "$script" "$@" \
    --screenshot "$WORK/$name.viewer.png" >"$WORK/$name.log" 2>&1 ||
    fail "$name: viewer exited $?: $(cat "$WORK/$name.log")"
  cmd=$(sed -n 's/^wrinkle-viewer: the last frame offscreen: //p' "$WORK/$name.log")
  [[ "$cmd" == "wrinkle render "*" --out frame.png" ]] || fail "$name: no command line: $(cat "$WORK/$name.log")"
  [[ "$cmd" == *" --validation"* ]] || fail "$name: --validation not in: $cmd"
  local args=${cmd#wrinkle render }
  args=${args% --out frame.png}
  eval "\"\$WRINKLE\" render --quiet --out \"\$WORK/\$name.cli.png\" $args" ||
    fail "$name: the printed command failed: $cmd"
  diff=$(imgtool maxdiff "$WORK/$name.viewer.png" "$WORK/$name.cli.png")
}
