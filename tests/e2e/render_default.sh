#!/usr/bin/env bash
# The main job as a user runs it: renders the default scene, with validation on, and writes a
# PNG and an EXR that OpenImageIO's own tools read back with the right size and channels.
set -eu
# The binary under test; in sanitizer builds it gets the preload of tests/CMakeLists.txt (the
# other tools of this script are not instrumented and must not).
wrinkle_bin=$1
wrinkle() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
wrinkle render --validation --size 256x192 --cache-dir "$work/cache" \
  --out "$work/out.png" --normals-out "$work/normals.exr" | tee "$work/log.txt"
grep -q "wrote $work/out.png" "$work/log.txt"
info=$(oiiotool --info "$work/out.png")
echo "$info"
echo "$info" | grep -q "256 x  192, 4 channel, uint8 png"
ninfo=$(oiiotool --info "$work/normals.exr")
echo "$ninfo"
echo "$ninfo" | grep -q "256 x  192, 4 channel, float openexr"
# No temporary files next to the outputs.
[ "$(ls "$work" | sort | tr '\n' ' ')" = "cache log.txt normals.exr out.png " ]
# A second run is served by the SPIR-V cache: glslang is not run.
wrinkle render --validation --size 256x192 --cache-dir "$work/cache" --out "$work/out2.png" \
  --normals-out "$work/normals2.exr" | tee "$work/log2.txt"
grep -q "(0 compiled, 2 cached)" "$work/log2.txt"
cmp "$work/out.png" "$work/out2.png"
