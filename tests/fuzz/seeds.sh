#!/usr/bin/env bash
# Fills DIR with the seed corpus of a fuzz target, made from the repository's test inputs (files of
# at most 256 KiB), plus the target's regression inputs (tests/fuzz/regressions/TARGET: inputs that
# once crashed, kept with their fix).
# Usage: tests/fuzz/seeds.sh TARGET DIR
set -euo pipefail
target=$1 dir=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$dir"
small() { find "$@" -maxdepth 3 -type f -size -257k 2>/dev/null; }
case $target in
  fuzz_gltf)
    files=$(small "$root/tests/data/gltf-bad" "$root/tests/data/gltf-images" "$root/tests/assets/gltf" \
              \( -name '*.gltf' -o -name '*.glb' \)) ;;
  fuzz_image)
    files=$(small "$root/tests/data/gltf-images" "$root/tests/assets" "$root/tests/golden" \
              \( -name '*.png' -o -name '*.jpg' -o -name '*.exr' \)) ;;
  fuzz_golden_manifest)
    files=$(small "$root/tests/golden" "$root/tests/e2e" -name '*.json') ;;
  fuzz_playground)
    files=$(small "$root/samples/playground/examples" "$root/tests/data/shaders" \( -name '*.glsl' -o -name '*.frag' \)) ;;
  *) echo "seeds.sh: unknown target '$target'" >&2; exit 2 ;;
esac
for f in $files; do cp "$f" "$dir/$(basename "$f")"; done
if [ -d "$root/tests/fuzz/regressions/$target" ]; then cp "$root/tests/fuzz/regressions/$target"/* "$dir/" 2>/dev/null || true; fi
# The golden manifest has no small seed of its own in every checkout: one is written here.
if [ "$target" = fuzz_golden_manifest ]; then
  printf '%s\n' '{"cases": [{"name": "a", "render": {"shape": "sphere", "size": "64x64", "eye": [0, 1, 3], "blinn-phong": true},' \
    ' "golden": "a.png", "normals_golden": "a.exr", "tolerance": {"max_codes": 5, "max_fraction": 0.001}}]}' >"$dir/seed.json"
fi
ls "$dir" | wc -l
