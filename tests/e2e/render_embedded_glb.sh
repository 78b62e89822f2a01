#!/usr/bin/env bash
# A .glb as exporters write it (images in bufferViews of the BIN chunk), made from the shared
# Khronos NormalTangentTest by tests/support/pack_glb.py, rendered by the real binary with
# validation on. The same texels and geometry as the .gltf with external files: the two renders
# must be identical. Re-encoded as JPEGs (what the users' files hold), it must render the same
# picture up to JPEG's loss.
set -eu
wrinkle_bin=$1
assets=$2
wrinkle() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@"; }
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src="$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf"

python3 "$here/../support/pack_glb.py" "$src" "$work/ntt.glb"
python3 "$here/../support/pack_glb.py" "$src" "$work/ntt-jpeg.glb" --jpeg 90
render() { wrinkle render --validation --size 256x256 --cache-dir "$work/cache" --scene "$@"; }
render "$src" --out "$work/gltf.png"
render "$work/ntt.glb" --out "$work/glb.png" | tee "$work/log.txt"
grep -q "wrote $work/glb.png" "$work/log.txt"
cmp "$work/gltf.png" "$work/glb.png"
echo "ok   embedded PNG .glb renders exactly like the .gltf with image files"

render "$work/ntt-jpeg.glb" --out "$work/jpeg.png"
# Mean error over all channels, 0-1 (oiiotool --diff exits non-zero when images differ at all).
mean=$(oiiotool "$work/gltf.png" "$work/jpeg.png" --diff 2>&1 | sed -n 's/.*Mean error = \([0-9.e+-]*\).*/\1/p')
echo "JPEG .glb against the PNG render: mean error $mean"
python3 -c "import sys; m = float('$mean'); sys.exit(0 if m < 0.01 else 1)"
echo "ok   embedded JPEG .glb renders the same picture (mean error $mean < 0.01)"

# `wrinkle render` and `wrinkle golden` decode the JPEGs straight into their textures. A golden run
# of the same view, twice (the second case reuses the first's textures: the cache matches a
# JPEG not yet decoded by its bytes), passes against the render with no code of slack.
cat >"$work/golden.json" <<JSON
{"cases": [
  {"name": "a", "render": {"scene": "$work/ntt-jpeg.glb", "size": "256x256"}, "golden": "$work/jpeg.png",
   "tolerance": {"max_codes": 0, "max_fraction": 0}},
  {"name": "b", "render": {"scene": "$work/ntt-jpeg.glb", "size": "256x256"}, "golden": "$work/jpeg.png",
   "tolerance": {"max_codes": 0, "max_fraction": 0}}
]}
JSON
wrinkle golden "$work/golden.json" --validation >"$work/golden.txt" 2>&1 ||
  { cat "$work/golden.txt"; echo "FAIL golden of the JPEG .glb against its render"; exit 1; }
grep -q "golden: 2 passed, 0 failed" "$work/golden.txt" || { cat "$work/golden.txt"; exit 1; }
grep -q "created [0-9]* pipelines, 2 textures" "$work/golden.txt" &&
  grep -q "reused [0-9]*, 2, " "$work/golden.txt" || { cat "$work/golden.txt"; echo "FAIL the second case made its textures again"; exit 1; }
echo "ok   wrinkle golden renders the JPEG .glb as wrinkle render does, reusing its textures"
if [ -n "${WRINKLE_KEEP_RENDERS:-}" ]; then cp "$work"/*.png "$WRINKLE_KEEP_RENDERS"/; fi
