# Shared by the window tests: a private Xvfb on a display number it picks itself (-displayfd),
# a private XDG_RUNTIME_DIR, validation on, two lavapipe threads, and a trap that ends Xvfb and
# every process the test started (by their ids) however the test exits.
set -euo pipefail

for tool in Xvfb xdotool xwd python3; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIP: $tool is not installed (tools/setup-debian12.sh installs it)"
    exit 77
  fi
done

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
WORK="$(mktemp -d /tmp/wrinkle-window-test.XXXXXX)"
export XDG_RUNTIME_DIR="$WORK/run"
mkdir -m 700 "$XDG_RUNTIME_DIR"
export LP_NUM_THREADS=2
export XDG_CACHE_HOME="$WORK/cache"  # no SPIR-V cache shared with other runs
PIDS=()
XVFB_PID=""

cleanup() {
  local code=$?
  for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ -n "$XVFB_PID" ]; then
    kill "$XVFB_PID" 2>/dev/null || true
    wait "$XVFB_PID" 2>/dev/null || true
  fi
  if [ "$code" -eq 0 ]; then rm -rf "$WORK"; else echo "test files kept in $WORK" >&2; fi
  exit "$code"
}
trap cleanup EXIT INT TERM

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

start_xvfb() {
  local fdfile="$WORK/display"
  Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp 3>"$fdfile" >"$WORK/xvfb.log" 2>&1 &
  XVFB_PID=$!
  for _ in $(seq 100); do
    [ -s "$fdfile" ] && break
    kill -0 "$XVFB_PID" 2>/dev/null || fail "Xvfb did not start: $(cat "$WORK/xvfb.log")"
    sleep 0.05
  done
  [ -s "$fdfile" ] || fail "Xvfb did not report a display"
  export DISPLAY=":$(head -n1 "$fdfile")"
}

imgtool() { python3 "$HERE/imgtool.py" "$@"; }

# Waits until a window whose name is $1 is mapped; prints its id.
wait_for_window() {
  for _ in $(seq 200); do
    if id=$(xdotool search --onlyvisible --name "$1" 2>/dev/null | head -n1) && [ -n "$id" ]; then
      echo "$id"
      return 0
    fi
    sleep 0.05
  done
  return 1
}
