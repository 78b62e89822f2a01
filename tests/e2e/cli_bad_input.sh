#!/usr/bin/env bash
# Each bad invocation must print one line on stderr naming what is wrong and pointing to --help,
# exit with code 2, and leave no file behind.
# Usage: cli_bad_input.sh WRINKLE [VIEWER PLAYGROUND]
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
corpus=$(cd "$here/../data/gltf-bad" && pwd)
. "$here/lib.sh"
viewer_bin=${2:-} playground_bin=${3:-}
viewer() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$viewer_bin" "$@"; }
playground() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$playground_bin" "$@"; }
run=wrinkle  # the program the checks run (a function above)

# expect_refused WHAT ARGS...: exit 2, one "<program>: error:" line ending in a pointer to --help,
# no repeated prefix ("--sizes: --sizes"), nothing left in the scratch folder. Sets $err.
expect_refused() {
  local what=$1; shift
  err=$($run "$@" 2>&1 >/dev/null)
  local rc=$?
  local lines
  lines=$(printf '%s' "$err" | grep -c "^wrinkle[a-z-]*: error:")
  if [ "$rc" -ne 2 ]; then
    echo "FAIL $what: exit code $rc, expected 2 ($err)"; failures=$((failures + 1)); return 1
  fi
  if [ "$lines" -ne 1 ] || [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ]; then
    echo "FAIL $what: expected one '<program>: error:' line, got: $err"; failures=$((failures + 1)); return 1
  fi
  if ! printf '%s' "$err" | grep -q -- "(see '.*--help')\$"; then
    echo "FAIL $what: no pointer to --help: $err"; failures=$((failures + 1)); return 1
  fi
  if printf '%s' "$err" | grep -Eq -- '(--[a-z-]+): \1\b'; then
    echo "FAIL $what: repeated prefix: $err"; failures=$((failures + 1)); return 1
  fi
  if [ -n "$(ls -A "$work")" ]; then
    echo "FAIL $what: left files behind: $(ls -A "$work")"; failures=$((failures + 1)); rm -rf "${work:?}"/*; return 1
  fi
  printf 'ok   %-28s %s\n' "$what" "$err"
}

# expect_says WHAT TEXT ARGS...: refused as above, and the line contains TEXT (fixed string).
expect_says() {
  local what=$1 text=$2; shift 2
  expect_refused "$what" "$@" || return
  if ! printf '%s' "$err" | grep -qF -- "$text"; then
    echo "FAIL $what: expected '$text' in: $err"; failures=$((failures + 1))
  fi
}

expect_refused "unknown option"        render --frobnicate --out a.png
expect_refused "no subcommand"         --out a.png
expect_refused "zero size"             render --size 0x512 --out a.png
expect_refused "negative size"         render --size -5x512 --out a.png
expect_refused "absurd size"           render --size 100000x100000 --out a.png
expect_refused "huge digits"           render --size 99999999999x1 --out a.png
expect_refused "malformed size"        render --size 512 --out a.png
expect_refused "unknown shape"         render --shape teapot --out a.png
expect_refused "unknown method"        render --method parallax --out a.png
expect_refused "unknown height"        render --height fractal --out a.png
expect_refused "missing folder"        render --out no/such/dir/a.png
expect_refused "wrong extension"       render --out a.jpg
expect_refused "normals not exr"       render --out a.png --normals-out n.png
expect_refused "normals missing dir"   render --out a.png --normals-out nope/n.exr
expect_refused "missing scene"         render --scene model.gltf --out a.png
# Every file of the bad-glTF corpus: refused, naming the file.
for file in "$corpus"/*.gltf "$corpus"/*.glb; do
  name=$(basename "$file")
  expect_refused "corpus $name" render --scene "$file" --out a.png
  if ! wrinkle render --scene "$file" --out a.png 2>&1 | grep -q "$name: "; then
    echo "FAIL corpus $name: the message does not name the file"; failures=$((failures + 1))
  fi
done
# Its JPEG is cut off in the scan data: render decodes it into its texture at the upload, and it
# is still bad input there, naming the image.
expect_says "JPEG cut off at the upload" "image_jpeg_cut_short.gltf: images[0]: truncated JPEG" \
  render --scene "$corpus/image_jpeg_cut_short.gltf" --out a.png
expect_says "  ... naming who uses it" "(used by materials[0].normalTexture)" \
  render --scene "$corpus/image_jpeg_cut_short.gltf" --out a.png
expect_refused "bad vector"            render --eye 1,2 --out a.png
expect_refused "missing normal map"    render --normal-map missing.png --out a.png
expect_refused "bad device"            render --device no-such-gpu --out a.png
expect_refused "bad fov"               render --fov 0 --out a.png
expect_says "unknown debug view"       "unknown debug view 'normals'" render --debug-view normals --out a.png
expect_says "debug scale zero"         "--debug-scale 0" render --debug-view angle-error --debug-scale 0 --out a.png
expect_says "no normal map to show"    "reads no normal map" render --method blinn-analytic --debug-view normal-texture --out a.png
expect_says "no exact surface in glTF" "only a procedural shape" render --scene "$here/../assets/gltf/OrientationTest/glTF/OrientationTest.gltf" --debug-view angle-error --out a.png
# Issue 16: outputs that cannot be written are refused before any work, with exit 2 in every
# command (as root, permissions do not stop a write; /sys takes no new files whoever asks), and a
# refused second output leaves no first one.
expect_refused "unwritable out"        render --out /sys/a.png
expect_refused "unwritable normals"    render --out a.png --normals-out /sys/n.exr
expect_refused "bake unwritable"       bake --height bumps --out /sys/b.png
expect_refused "bench unwritable"      bench --quick --out-dir /sys/bench-out
expect_refused "unknown command"       rendr --out a.png
# The device's limits for every attachment: RGBA32F normals at 11585^2 pass the per-side limit but
# need more than lavapipe's 2 GiB maxMemoryAllocationSize.
expect_refused "normals beyond device" render --size 11585x11585 --normals-out n.exr --out a.png
# Values that cannot make a picture.
expect_refused "ortho zero"            render --ortho 0 --out a.png
expect_refused "ortho negative"        render --ortho -1 --out a.png
expect_refused "zero light direction"  render --light-dir 0,0,0 --out a.png
expect_refused "eye at target"         render --eye 0,0,3 --target 0,0,3 --out a.png
expect_refused "fov 180"               render --fov 180 --out a.png
expect_refused "fov negative"          render --fov -5 --out a.png

. "$here/cli_bad_input_table.sh"

# Issue 16 item 15: a cut-off PNG gets one line that names the file and says what is wrong (the
# PNG reader's own noise used to add four more lines), with every other line of stderr counted.
inputs=$fix  # the table's folder of inputs, removed by its trap
assets=$(cd "$here/../assets/textures" && pwd)
head -c 30000 "$assets/crate01_color.png" > "$inputs/cut.png"
expect_one_line() {
  local what=$1 pattern=$2; shift 2
  expect_refused "$what" "$@"
  local err
  err=$(wrinkle "$@" 2>&1 >/dev/null)
  if [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ] || ! printf '%s' "$err" | grep -q -- "$pattern"; then
    echo "FAIL $what: expected one line matching '$pattern', got: $err"; failures=$((failures + 1))
  fi
}
expect_one_line "truncated normal map" "cut.png: truncated PNG" render --normal-map "$inputs/cut.png" --out a.png
expect_one_line "truncated bake input" "cut.png: truncated PNG" bake "$inputs/cut.png" --out b.png

# --help is not an error.
if ! wrinkle render --help | grep -q -- '--normals-out'; then
  echo "FAIL render --help does not describe --normals-out"; failures=$((failures + 1))
fi

echo "$failures failed"
[ "$failures" -eq 0 ]
