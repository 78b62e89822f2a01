#!/usr/bin/env bash
# The same scene renders bit for bit the same, over repeated runs and on any number of lavapipe
# raster threads (LP_NUM_THREADS 1, 2, 8): the colour PNG and the float normal AOV (EXR) are
# compared byte for byte with the first run's.
set -u
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
assets=$2
scenes=(
  "--shape sphere --method normal-map"
  "--shape plane --method surface-gradient --height bricks"
  "--shape torus --method blinn-height --height-filter gather"
  "--shape sphere --method displaced --displacement tessellation --displaced-segments 64"
  "--scene $assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf"
)
for i in "${!scenes[@]}"; do
  # shellcheck disable=SC2086  # the scene's options are words
  for run in 2 1 8 2b; do
    LP_NUM_THREADS=${run%b} wrinkle render ${scenes[$i]} --size 96x80 --cache-dir cache --quiet \
      --out "s$i-$run.png" --normals-out "s$i-$run.exr" > "log-$i-$run.txt" 2>&1 ||
      { echo "FAIL scene $i run $run:"; cat "log-$i-$run.txt"; failures=$((failures + 1)); continue; }
    [ "$run" = 2 ] && continue
    for ext in png exr; do
      if cmp -s "s$i-2.$ext" "s$i-$run.$ext"; then
        echo "ok   ${scenes[$i]##*/}: LP_NUM_THREADS=${run%b} $ext identical"
      else
        echo "FAIL ${scenes[$i]##*/}: LP_NUM_THREADS=${run%b} $ext differs from the first run"
        failures=$((failures + 1))
      fi
    done
  done
done
[ "$failures" -eq 0 ] || { echo "$failures failures"; exit 1; }
