#!/usr/bin/env bash
# Which way the viewer's frames reach the window, as its report at exit names it: on lavapipe with
# --no-vsync, X11 shared memory (x11-shm) where the server has MIT-SHM, and the Vulkan swapchain
# (mailbox or immediate) on a server without it; FIFO with vsync; `--present x11-shm` on a server
# without MIT-SHM fails in one line, exit 1. Every run with validation (a message fails it).
# Usage: viewer_present_paths.sh WRINKLE_VIEWER
source "$(dirname "$0")/lib.sh"
VIEWER=$1
cd "$WORK"

# path_of NAME ARGS...: runs 3 frames and prints the path its report names.
path_of() {
  local name=$1
  shift
  "$VIEWER" --frames 3 --size 96x64 --validation "$@" >"$WORK/$name.log" 2>&1 ||
    fail "$name: viewer exited $?: $(cat "$WORK/$name.log")"
  sed -n 's/.* on .*, \([^;]*\); median frame .*/\1/p' "$WORK/$name.log"
}

expect_path() {
  local name=$1 want=$2 got
  shift 2
  got=$(path_of "$name" "$@")
  echo "$name: $got"
  [[ "$got" =~ ^($want)$ ]] || fail "$name: the frames took '$got', expected $want"
}

start_xvfb
expect_path no-vsync x11-shm --no-vsync
expect_path vsync 'fifo \(vsync\)'
expect_path forced-swapchain 'mailbox|immediate' --no-vsync --present swapchain
stop_xvfb

start_xvfb -extension MIT-SHM
expect_path no-mit-shm 'mailbox|immediate' --no-vsync
set +e
"$VIEWER" --frames 3 --size 96x64 --validation --present x11-shm >"$WORK/forced.log" 2>&1
code=$?
set -e
echo "forced x11-shm without MIT-SHM: exit $code: $(cat "$WORK/forced.log")"
[ "$code" -eq 1 ] || fail "--present x11-shm without MIT-SHM exited $code"
[ "$(wc -l <"$WORK/forced.log")" -eq 1 ] &&
  grep -qF "cannot present through X11 shared memory: the X server has no MIT-SHM" "$WORK/forced.log" ||
  fail "--present x11-shm without MIT-SHM: $(cat "$WORK/forced.log")"
echo PASS
