#!/usr/bin/env bash
# The viewer's selections are reproducible: --script sets what the panel and the mouse set (shape,
# method, height and its options, light, orbit, zoom), the viewer prints the `wrinkle render`
# command line of its last frame (the one its panel shows), and that command writes the viewer's
# screenshot within 1/255 per channel, with zero validation messages.
# Usage: viewer_command_line.sh WRINKLE_VIEWER WRINKLE
source "$(dirname "$0")/lib.sh"
VIEWER=$1
WRINKLE=$2
start_xvfb

VIEWER_ARGS=()
# check NAME SCRIPT EXPECTED...: the command holds every EXPECTED fragment and renders the same.
check() {
  local name=$1 script=$2
  shift 2
  run_viewer_and_command "$name" "$script" "${VIEWER_ARGS[@]}"
  for fragment in "$@"; do
    [[ "$cmd" == *"$fragment"* ]] || fail "$name: '$fragment' not in: $cmd"
  done
  [ "$diff" -le 1 ] || fail "$name: viewer and its command line differ by $diff codes: $cmd"
  echo "$name: max difference $diff codes: $cmd"
}

check plane-orbit "2:shape=plane,3:method=blinn-analytic,4:height=bricks,5:orbit=0.4,0.3,6:light=1,2,3,7:zoom=0.8" \
  "--shape plane --method blinn-analytic --height bricks" "--eye " "--light 1,2,3"
check sphere-options "2:height=sines,3:amplitude=0.035,4:frequency=6.5,5:normal-map-format=rgb16" \
  "--shape sphere --method normal-map --height sines --amplitude 0.035 --frequency 6.5 --normal-map-format rgb16"
# The default camera is not moved, so none is stated.
check torus-default-camera "2:shape=torus,3:method=blinn-height" "--shape torus --method blinn-height"
grep -q -- "--eye" <<<"$(sed -n 's/^wrinkle-viewer: the last frame offscreen: //p' "$WORK/torus-default-camera.log")" &&
  fail "torus-default-camera: a camera was stated though none was moved"
# The method's options, as the panel sets them (issue 14: every option of `wrinkle render`).
check torus-filter "2:shape=torus,3:method=blinn-height,4:height-filter=sobel,5:sampling=level0,6:precision=fp16,7:normal-map-size=128" \
  "--method blinn-height" "--sampling level0" "--precision fp16" "--normal-map-size 128" "--height-filter sobel"
check plane-tessellated "2:shape=plane,3:method=displaced,4:displacement=tessellation,5:displaced-segments=64,6:orbit=0.2,0.5" \
  "--method displaced" "--displacement tessellation" "--displaced-segments 64"
check sphere-normal-scale "2:normal-scale=2.5,3:normal-map-format=rg8" "--normal-scale 2.5" "--normal-map-format rg8"
# A glTF scene: the methods that apply to a mesh, sampling and the normal map's scale replace the
# file's own only once set.
VIEWER_ARGS=("$(dirname "$0")/../assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf")
check gltf-own "2:light=0,0,5"
[[ "$cmd" == *"--method"* || "$cmd" == *"--sampling"* || "$cmd" == *"--normal-scale"* ]] &&
  fail "gltf-own: the file's own method, sampling or scale was replaced: $cmd"
check gltf-set "2:method=normal-map-cotangent,3:sampling=nearest,4:normal-scale=0.5,5:precision=fp16" \
  "--method normal-map-cotangent" "--sampling nearest" "--normal-scale 0.5" "--precision fp16"
[ "$(imgtool maxdiff "$WORK/gltf-own.viewer.png" "$WORK/gltf-set.viewer.png")" -gt 20 ] ||
  fail "the glTF settings did not change the picture"
VIEWER_ARGS=()
# Not the same picture three times: the script changed what is shown.
[ "$(imgtool maxdiff "$WORK/plane-orbit.viewer.png" "$WORK/torus-default-camera.viewer.png")" -gt 20 ] ||
  fail "the scripted selections did not change the picture"
echo PASS
