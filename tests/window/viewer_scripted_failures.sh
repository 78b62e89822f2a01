#!/usr/bin/env bash
# A scripted viewer run that cannot do what it was asked fails (exit 2, one message naming what
# and where) and saves nothing: a screenshot in a folder that does not exist (refused before the
# window opens), a glTF file that is missing, and one that is truncated (not replaced by the
# default sphere). The same run with good inputs still succeeds.
# Usage: viewer_scripted_failures.sh WRINKLE_VIEWER
source "$(dirname "$0")/lib.sh"
VIEWER=$1
start_xvfb
cd "$WORK"

# expect_refused NAME MESSAGE ARGS...: exit 2 with MESSAGE (a fixed string) on stderr.
expect_refused() {
  local name=$1 message=$2 code
  shift 2
  set +e
  "$VIEWER" --frames 2 --size 64x64 --no-vsync "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  code=$?
  set -e
  [ "$code" -eq 2 ] || fail "$name: exit $code, expected 2: $(cat "$WORK/$name.err")"
  grep -qF -- "$message" "$WORK/$name.err" || fail "$name: no '$message' in: $(cat "$WORK/$name.err")"
  echo "$name: $(cat "$WORK/$name.err")"
}

expect_refused no-folder "--screenshot '/nonexist/x.png': folder '/nonexist' does not exist" \
  --screenshot /nonexist/x.png
[ ! -e /nonexist/x.png ] || fail "no-folder: a screenshot was written"

expect_refused missing-gltf "nothere.gltf" nothere.gltf --screenshot "$WORK/missing.png"
[ ! -e "$WORK/missing.png" ] || fail "missing-gltf: a screenshot (of another scene) was saved"

# A glTF cut short, as an interrupted download leaves it.
printf '{"asset": {"version": "2.0"}, "scenes": [{"nodes": [0' >"$WORK/truncated.gltf"
expect_refused truncated-gltf "truncated.gltf" "$WORK/truncated.gltf" --screenshot "$WORK/truncated.png"
[ ! -e "$WORK/truncated.png" ] || fail "truncated-gltf: a screenshot (of another scene) was saved"

expect_refused bad-setting "--script '2:method=bogus':" --script "1:shape=plane,2:method=bogus"
expect_refused unknown-setting "--script '1:colour=red': unknown setting 'colour'" --script "1:colour=red"

"$VIEWER" --frames 2 --size 64x64 --no-vsync --screenshot "$WORK/ok.png" >"$WORK/ok.log" 2>&1 ||
  fail "good run: exit $?: $(cat "$WORK/ok.log")"
[ "$(imgtool size "$WORK/ok.png")" = "64 64" ] || fail "good run: no 64x64 screenshot"
echo PASS
