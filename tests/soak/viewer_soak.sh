#!/usr/bin/env bash
# Soak (issue 13, section 4), not part of ctest (minutes): the viewer renders 5,000 frames on a
# private Xvfb with validation on, its --script switching the method every 20 frames and the shape
# every 160 (8 methods x 4 shapes: one cycle is 640 frames). `--stats 640` prints the live Vulkan
# objects at the same point of every cycle; resident memory and open fds are read from /proc at
# each of those lines. Prints the first and last figures; fails when live objects or fds differ
# between the first cycle's end and the last's, when RSS grew by more than 16 MiB, or on any
# validation message (the viewer then exits 1).
# Usage: tests/soak/viewer_soak.sh build/bin/wrinkle-viewer [FRAMES]
VIEWER=$(realpath "$1")
FRAMES=${2:-5000}
source "$(dirname "$0")/../window/lib.sh"
set +e
start_xvfb
cycle=640
methods=(flat blinn-analytic blinn-height normal-map normal-map-cotangent surface-gradient displaced exact)
shapes=(plane sphere torus cone)
steps=()
for ((f = 1; f < FRAMES; f += 20)); do
  k=$(((f - 1) / 20))
  steps+=("$f:method=${methods[k % 8]}")
  [ $((k % 8)) -eq 0 ] && steps+=("$f:shape=${shapes[(k / 8) % 4]}")
done
script=$(IFS=,; echo "${steps[*]}")
"$VIEWER" --validation --no-vsync --size 256x256 --frames "$FRAMES" --stats "$cycle" --script "$script" \
  >"$WORK/out" 2>"$WORK/err" &
pid=$!
PIDS+=("$pid")
samples=()
seen=0
while kill -0 "$pid" 2>/dev/null; do
  n=$(grep -c 'stats: frame' "$WORK/out")
  if [ "$n" -gt "$seen" ]; then
    line=$(grep 'stats: frame' "$WORK/out" | sed -n "${n}p")
    rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null)
    fds=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
    frame=$(sed 's/.*frame \([0-9]*\),.*/\1/' <<<"$line")
    live=$(sed 's/.*live Vulkan objects \([0-9]*\).*/\1/' <<<"$line")
    [ -n "$rss" ] && samples+=("$frame $rss $fds $live")
    seen=$n
  fi
  sleep 0.05
done
wait "$pid"; rc=$?
echo "viewer soak: $FRAMES frames, exit $rc; by frame (RSS MiB / fds / live Vulkan objects):"
for s in "${samples[@]}"; do read -r f r d l <<<"$s"; printf '  %5d: %4d MiB, %2d fds, %d objects\n' "$f" $((r / 1024)) "$d" "$l"; done
grep 'stats: frame' "$WORK/out" | sed -n '1p;$p'
fail=0
[ "$rc" -eq 0 ] || { echo "FAIL exit $rc: $(tail -3 "$WORK/err")"; fail=1; }
# The first and the last sample at the same point of the cycle (not the exit line, at frame FRAMES).
first=${samples[0]} last=${samples[0]}
for s in "${samples[@]}"; do read -r f _ <<<"$s"; [ $((f % cycle)) -eq 0 ] && last=$s; done
read -r f1 rss1 fd1 live1 <<<"$first"; read -r f2 rss2 fd2 live2 <<<"$last"
echo "  frame $f1: RSS $((rss1 / 1024)) MiB, $fd1 fds, $live1 live Vulkan objects; frame $f2: RSS $((rss2 / 1024)) MiB, $fd2 fds, $live2"
[ "$rss2" -le $((rss1 + 16384)) ] || { echo "FAIL RSS grew by $(((rss2 - rss1) / 1024)) MiB"; fail=1; }
[ "$fd2" -le "$fd1" ] || { echo "FAIL fds grew from $fd1 to $fd2"; fail=1; }
[ "$live2" -eq "$live1" ] || { echo "FAIL live Vulkan objects went from $live1 to $live2"; fail=1; }
grep -qi 'validation' "$WORK/err" && { echo "FAIL validation messages: $(grep -i validation "$WORK/err" | head -3)"; fail=1; }
exit $fail
