#!/usr/bin/env bash
# `wrinkle-playground --once`: a good shader renders (exit 0, a lit plane, not the background);
# a broken one exits 2 naming FILE:LINE; an endless one is killed at the deadline (exit 1, the
# worker gone) and the run ends within seconds. No window, no display needed.
# Usage: playground_once.sh WRINKLE_PLAYGROUND
source "$(dirname "$0")/lib.sh"
unset DISPLAY
PG=$1
EX="$HERE/../../samples/playground/examples"

# A deadline far above the render's time: the default (2 s) is not, on a loaded machine.
"$PG" "$EX/ripples.glsl" --once --out "$WORK/ripples.png" --validation --size 256x256 \
  --deadline-ms 60000 >"$WORK/ok.log" 2>&1 ||
  fail "ripples: exit $?: $(cat "$WORK/ok.log")"
grep -q "^rendered 1" "$WORK/ok.log" || fail "ripples: no 'rendered' line: $(cat "$WORK/ok.log")"
read -r r g b < <(imgtool mean "$WORK/ripples.png" 96 96 64 64)
python3 -c "import sys; sys.exit(0 if $r > 100 and $r > $b + 20 else 1)" ||
  fail "ripples: the centre ($r $g $b) is not the lit plane"

set +e
"$PG" "$EX/broken.glsl" --once --out "$WORK/broken.png" >"$WORK/broken.out" 2>"$WORK/broken.err"
code=$?
set -e
[ "$code" -eq 2 ] || fail "broken: exit $code, expected 2"
grep -q "broken.glsl:4: 'heigth' : undeclared identifier" "$WORK/broken.err" ||
  fail "broken: no FILE:LINE error: $(cat "$WORK/broken.err")"
[ ! -e "$WORK/broken.png" ] || fail "broken: an image was written"

start=$(date +%s.%N)
set +e
"$PG" "$EX/endless.glsl" --once --out "$WORK/endless.png" --deadline-ms 1500 >"$WORK/endless.out" 2>&1
code=$?
set -e
elapsed=$(python3 -c "print(f'{$(date +%s.%N) - $start:.2f}')")
[ "$code" -eq 1 ] || fail "endless: exit $code, expected 1: $(cat "$WORK/endless.out")"
grep -q "^timeout: shader did not finish within 1500 ms (endless loop?)" "$WORK/endless.out" ||
  fail "endless: no timeout line: $(cat "$WORK/endless.out")"
pid=$(sed -n 's/.*killed worker pid \([0-9]*\).*/\1/p' "$WORK/endless.out")
[ -n "$pid" ] && [ ! -e "/proc/$pid" ] || fail "endless: worker $pid still exists"
python3 -c "import sys; sys.exit(0 if $elapsed < 15 else 1)" || fail "endless: took $elapsed s"
echo "endless: killed worker $pid, whole run $elapsed s"
echo PASS
