#!/usr/bin/env bash
# Issue 12: a render that reads and writes only PNG and JPEG, or a golden run with PNG goldens, never
# loads OpenImageIO (~0.4 s of dynamic linking, libwrinkle-oiio.so and its ~250 libraries): PNG goes
# through libpng, JPEG libjpeg, and the comparison is wrinkle's own. The dynamic
# loader's own log (LD_DEBUG=files) lists every object the process maps, dlopen'ed ones included.
# The control run (an EXR output) shows that the log does see the module.
set -u
here=$(cd "$(dirname "$0")" && pwd)
assets=$(cd "$2" && pwd)
. "$here/lib.sh"  # (changes into a scratch folder)

check() {  # check WHAT EXPECTED(yes|no) wrinkle-args...
  local what=$1 expected=$2; shift 2
  rm -f "$work"/ld.*
  if ! LD_DEBUG=files LD_DEBUG_OUTPUT="$work/ld" wrinkle "$@" >/dev/null 2>"$work/err"; then
    echo "FAIL $what: wrinkle $* failed: $(cat "$work/err")"; failures=$((failures + 1)); return
  fi
  # The objects the loader mapped (one log file per process), OpenImageIO's among them.
  local loaded
  loaded=$(cat "$work"/ld.* | grep -o 'file=[^ ]*\(wrinkle-oiio\|OpenImageIO\)[^ ]*' | sort -u | tr '\n' ' ')
  if { [ "$expected" = no ] && [ -n "$loaded" ]; } || { [ "$expected" = yes ] && [ -z "$loaded" ]; }; then
    echo "FAIL $what: OpenImageIO loaded: ${loaded:-nothing} (expected $expected)"; failures=$((failures + 1))
  else
    printf 'ok   %-40s OpenImageIO loaded: %s\n' "$what" "$expected"
  fi
}

check "plain render to PNG" no render --size 64x64 --shape sphere --method normal-map --out a.png
check "glTF with PNG textures" no render --size 64x64 --out b.png \
  --scene "$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf"
check "bake a PNG height to PNG" no bake "$assets/textures/crate01_height.png" --out d.png
check "render with a PNG normal map" no render --size 64x64 --out c.png --normal-map d.png
python3 "$here/../support/pack_glb.py" "$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf" \
  "$work/jpeg.glb" --jpeg 90
check "glb with embedded JPEG textures" no render --size 64x64 --out f.png --scene "$work/jpeg.glb"
# wrinkle golden compares without OpenImageIO (engine/image/image_compare.cpp): PNG goldens,
# passing and failing (a failure's --out-dir files are PNG too), bless included.
printf '{"cases": [{"name": "s", "render": {"shape": "sphere", "method": "flat", "size": "32x32"}, "golden": "g.png"}]}' > g.json
check "golden --bless of PNG goldens" no golden g.json --bless --quiet
check "golden comparing PNG goldens" no golden g.json --quiet
printf '{"cases": [{"name": "s", "render": {"shape": "torus", "method": "flat", "size": "32x32"}, "golden": "g.png"}]}' > moved.json
rm -f "$work"/ld.*
if LD_DEBUG=files LD_DEBUG_OUTPUT="$work/ld" wrinkle golden moved.json --quiet --out-dir out >/dev/null 2>&1; then
  echo "FAIL a golden of another shape passed"; failures=$((failures + 1))
fi
loaded=$(cat "$work"/ld.* | grep -o 'file=[^ ]*\(wrinkle-oiio\|OpenImageIO\)[^ ]*' | sort -u | tr '\n' ' ')
[ -z "$loaded" ] && [ -s out/s.diff.png ] && printf 'ok   %-40s OpenImageIO loaded: no\n' "golden failing, with --out-dir" ||
  { echo "FAIL failing golden: OpenImageIO loaded: ${loaded:-nothing}; $(ls out 2>&1)"; failures=$((failures + 1)); }
rm -f "$work"/ld.*
# Control: the probe sees the module when a format needs it.
check "control: EXR normals" yes render --size 64x64 --out e.png --normals-out e.exr
printf '{"cases": [{"name": "s", "render": {"shape": "sphere", "method": "flat", "size": "32x32"}, "golden": "h.png", "normals_golden": "h.exr"}]}' > h.json
check "control: golden with an EXR normals golden" yes golden h.json --bless --quiet

echo "$failures failed"
[ "$failures" -eq 0 ]
