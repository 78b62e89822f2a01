#!/usr/bin/env bash
# The viewer and the playground stopped by SIGINT or SIGTERM while they write an image (the
# viewer's --screenshot, the playground's --once --out) remove the temporary, leave the old file
# as it was, and end by that signal (exit status 130 for SIGINT, 143 for SIGTERM), like `wrinkle`.
#
# Not by timing: each program starts stopped (a shell that stops itself, then execs it: the pid
# stays), and the temporaries it will write are made first as FIFOs (".NAME.wrinkle-tmp-PID-N.png",
# core/temporaries.h), so that the write blocks in open() until the test has sent its signal. The
# test waits for a thread of the program to block there (wchan wait_for_partner), then signals it.
# Usage: samples_interrupted.sh WRINKLE_VIEWER WRINKLE_PLAYGROUND
source "$(dirname "$0")/lib.sh"
VIEWER=$1
PLAYGROUND=$2
set -m  # background jobs take SIGINT (a non-interactive shell's jobs would ignore it)
start_xvfb
cd "$WORK"
printf 'the old file, not an image\n' >old
cp "$HERE/../../samples/playground/examples/ripples.glsl" ripples.glsl
# Counters 0..31: the temporaries a run makes before its image (probe files, caches). A writer
# that stages its outputs (cli/outputs.h OutputBatch: the playground's --once) writes each through
# a second temporary named after the first, so those names are prepared too.
prepare_fifos() {  # prepare_fifos STEM PID: prints how many were made
  local n m made=0
  for n in $(seq 0 31); do
    mkfifo ".$1.wrinkle-tmp-$2-$n.png"; made=$((made + 1))
    [ "$n" -lt 8 ] || continue
    for m in $(seq 0 31); do mkfifo "..$1.wrinkle-tmp-$2-$n.wrinkle-tmp-$2-$m.png"; made=$((made + 1)); done
  done
  echo "$made"
}

# interrupted NAME SIGNAL OUT COMMAND...: COMMAND writes OUT; it gets SIGNAL while blocked there.
interrupted() {
  local name=$1 sig=$2 out=$3 pid n
  shift 3
  cp old "$out"
  bash -c 'kill -STOP $$; exec "$@"' _ "$@" >"$name.log" 2>&1 &
  pid=$!
  PIDS+=("$pid")
  for _ in $(seq 600); do [ "$(cut -d' ' -f3 "/proc/$pid/stat")" = T ] && break; sleep 0.05; done
  [ "$(cut -d' ' -f3 "/proc/$pid/stat")" = T ] || fail "$name: the starter did not stop"
  local fifos
  fifos=$(prepare_fifos "${out%.png}" "$pid")
  kill -CONT "$pid"
  local blocked=""
  for _ in $(seq 1200); do
    kill -0 "$pid" 2>/dev/null || break
    if grep -qx wait_for_partner /proc/"$pid"/task/*/wchan 2>/dev/null; then blocked=1; break; fi
    sleep 0.1
  done
  [ -n "$blocked" ] || fail "$name: never reached the write of $out: $(cat "$name.log")"
  kill -s "$sig" "$pid"
  local code=0
  wait "$pid" || code=$?
  local expect=$((128 + $(kill -l "$sig")))
  [ "$code" -eq "$expect" ] || fail "$name: exit $code, expected $expect: $(cat "$name.log")"
  cmp -s "$out" old || fail "$name: $out is not the old file"
  local left
  left=$(find . -name "*wrinkle-tmp-$pid-*" | wc -l)
  [ "$left" -lt "$fifos" ] ||
    fail "$name: the temporary being written stayed ($left of the $fifos prepared are left)"
  find . -name "*wrinkle-tmp-$pid-*" -delete
  echo "ok   $name: exit $code, $out intact, its temporary removed"
}

for sig in INT TERM; do
  interrupted "viewer-$sig" "$sig" shot.png \
    "$VIEWER" --validation --frames 3 --size 96x96 --no-vsync --screenshot shot.png
  interrupted "playground-$sig" "$sig" once.png \
    "$PLAYGROUND" ripples.glsl --validation --once --size 96x96 --out once.png
done
