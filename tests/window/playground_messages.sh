#!/usr/bin/env bash
# What the playground tells a user, and where: a file without `height` (or with
# PLAYGROUND_BASE_COLOR but no `baseColor`) is reported as the user's file lacking it, not as an
# error on a line of the playground's own shader; an output that is not .png is refused with
# `wrinkle render`'s message and nothing is written; a render killed at the deadline says how to
# raise it; in the window a compile error is printed once.
# Usage: playground_messages.sh WRINKLE_PLAYGROUND WRINKLE
source "$(dirname "$0")/lib.sh"
PG=$1
WRINKLE=$2
EX="$HERE/../../samples/playground/examples"

# expect_exit CODE NAME ARGS...: the playground exits CODE; its output is in $WORK/NAME.{out,err}.
expect_exit() {
  local want=$1 name=$2 code
  shift 2
  set +e
  "$PG" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  code=$?
  set -e
  [ "$code" -eq "$want" ] || fail "$name: exit $code, expected $want: $(cat "$WORK/$name.err")"
}

: >"$WORK/empty.glsl"
expect_exit 2 empty "$WORK/empty.glsl" --once --out "$WORK/empty.png"
grep -qF "$WORK/empty.glsl: defines no \`float height(vec2 uv)\`" "$WORK/empty.err" ||
  fail "empty: the user's file is not named as lacking height: $(cat "$WORK/empty.err")"
grep -q "playground.frag" "$WORK/empty.err" && fail "empty: blames playground.frag: $(cat "$WORK/empty.err")"
[ ! -e "$WORK/empty.png" ] || fail "empty: an image was written"

printf '#define PLAYGROUND_BASE_COLOR\nfloat height(vec2 uv) { return 0.0; }\n' >"$WORK/nocolor.glsl"
expect_exit 2 nocolor "$WORK/nocolor.glsl" --once --out "$WORK/nocolor.png"
grep -qF "$WORK/nocolor.glsl: #defines PLAYGROUND_BASE_COLOR but defines no \`vec3 baseColor(vec2 uv)\`" \
  "$WORK/nocolor.err" || fail "nocolor: $(cat "$WORK/nocolor.err")"
grep -q "playground.frag" "$WORK/nocolor.err" && fail "nocolor: blames playground.frag: $(cat "$WORK/nocolor.err")"

# One rule for output images in the playground and `wrinkle render`: PNG, the same message.
set +e
"$WRINKLE" render --quiet --size 32x32 --out "$WORK/render.jpg" 2>"$WORK/render-jpg.err"
set -e
# The message without its pointer to the program's own --help.
render_message=$(sed -n 's/^.*error: //p' "$WORK/render-jpg.err" | sed "s|render.jpg|x.jpg|; s| (see '.*')\$||")
[ -n "$render_message" ] || fail "wrinkle render took a .jpg: $(cat "$WORK/render-jpg.err")"
expect_exit 2 jpeg "$EX/ripples.glsl" --once --size 32x32 --out "$WORK/x.jpg"
grep -qF -- "error: $render_message" "$WORK/jpeg.err" ||
  fail "jpeg: not render's message '$render_message': $(cat "$WORK/jpeg.err")"
[ ! -e "$WORK/x.jpg" ] || fail "jpeg: a JPEG was written"
expect_exit 2 jpeg-watch "$EX/ripples.glsl" --watch-out "$WORK/w.jpg" --frames 1
grep -qF -- "--watch-out '$WORK/w.jpg': the file name must end in .png" "$WORK/jpeg-watch.err" ||
  fail "jpeg-watch: $(cat "$WORK/jpeg-watch.err")"

# The deadline message says what to do when the render was merely slow.
expect_exit 1 deadline "$EX/endless.glsl" --once --out "$WORK/endless.png" --deadline-ms 300
grep -q "^timeout: shader did not finish within 300 ms (endless loop?); if it is only slow (a large --size), raise --deadline-ms" \
  "$WORK/deadline.out" || fail "deadline: $(cat "$WORK/deadline.out")"

# In the window: one compile error, one report of it (stdout and stderr together).
start_xvfb
cp "$EX/broken.glsl" "$WORK/user.glsl"
"$PG" "$WORK/user.glsl" --size 64x64 --frames 5 --no-vsync >"$WORK/window.log" 2>&1 ||
  fail "window: exit $?: $(cat "$WORK/window.log")"
count=$(grep -c "user.glsl:4: 'heigth' : undeclared identifier" "$WORK/window.log" || true)
[ "$count" -eq 1 ] || fail "window: the compile error was printed $count times: $(cat "$WORK/window.log")"
echo PASS
