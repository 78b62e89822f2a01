#!/usr/bin/env bash
# Runs whose outcome issue 16 defined: a timeout is one error line and exit 1 (no signal, no
# output), every bake format renders back, `tangents` does not grow its output, a method that
# cannot apply to a glTF material is refused or replaced with a warning, warnings carry figures.
set -u
assets=$2
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
ntt=$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf
orientation=$assets/gltf/OrientationTest/glTF/OrientationTest.gltf
check() {  # check WHAT CONDITION...: evaluates the condition, reports
  local what=$1; shift
  if "$@"; then printf 'ok   %s\n' "$what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}
run() {  # run ARGS...: sets rc, out, err
  wrinkle "$@" >"$work/.out" 2>"$work/.err"
  rc=$?
  out=$(cat "$work/.out") err=$(cat "$work/.err")
  rm -f "$work/.out" "$work/.err"
}
has() { printf '%s' "$1" | grep -q -- "$2"; }
lines() { printf '%s' "$1" | grep -c -- "$2"; }

# 1. A deadline far below the work (the first draw alone compiles its shaders with LLVM: tens of ms).
run render --quiet --timeout-ms 1 --method displaced --displaced-segments 512 --size 1024x1024 --out to.png
check "timeout: exit 1, not a signal (rc $rc)" test "$rc" -eq 1
check "timeout: one error line naming the deadline" test "$(lines "$err" '^wrinkle: error: GPU work did not finish within 1 ms')" -eq 1
check "timeout: nothing else on stderr ($err)" test "$(printf '%s\n' "$err" | wc -l)" -eq 1
check "timeout: no output written" test ! -e to.png

# 4. bake -> render --normal-map, every format; rg8 is RGB (x, y, 0), no alpha for others to premultiply.
height=$assets/textures/crate01_height.png
for format in rgb8 rg8 rgb16; do
  run bake "$height" --strength 4 --format "$format" --out "crate-$format.png" --quiet
  check "bake --format $format (rc $rc: $err)" test "$rc" -eq 0
  run render --quiet --normal-map "crate-$format.png" --size 64x64 --out "r-$format.png"
  check "render --normal-map from bake --format $format (rc $rc: $err)" test "$rc" -eq 0
  check "no warning for a real normal map ($format: $err)" test -z "$err"
done
check "rg8 file has 3 channels, blue 0" \
  bash -c "oiiotool --info -v crate-rg8.png | grep -q 'channel list: R, G, B\$' && oiiotool crate-rg8.png --ch B --printstats | grep -q 'Max: 0.000'"

# 14. A map far from unit length is warned about, with the figure.
run render --quiet --normal-map "$assets/textures/crate01_color.png" --size 64x64 --out colour.png
check "colour texture as a normal map: rendered (rc $rc)" test "$rc" -eq 0
check "colour texture as a normal map: warned with the share and mean length ($err)" \
  has "$err" 'warning: .*crate01_color.png: [0-9]*% of the texels .*mean length [0-9.]*'

# 9. tangents: a second and third pass give files of the same size; replacing TANGENT warns.
run tangents "$ntt" t1.glb --quiet
check "tangents pass 1 (rc $rc)" test "$rc" -eq 0
check "tangents pass 1: no warning ($err)" test -z "$err"
run tangents t1.glb t2.glb --quiet
check "tangents pass 2: warns that TANGENT is replaced ($err)" has "$err" 'warning: .*TANGENT is replaced.*--keep-tangents'
run tangents t2.glb t3.glb --quiet --keep-tangents
check "tangents --keep-tangents: no warning ($err)" test -z "$err"
s1=$(stat -c %s t1.glb) s2=$(stat -c %s t2.glb) s3=$(stat -c %s t3.glb)
check "tangents output does not grow ($s1, $s2, $s3 bytes)" test "$s1" -eq "$s2" -a "$s2" -eq "$s3"

# 3. --method on glTF scenes: flat and the normal-map methods apply; a material without a normal
# map is drawn flat with a warning; the methods that need a procedural surface are refused (2).
for m in blinn-analytic blinn-height surface-gradient displaced exact; do
  run render --quiet --scene "$ntt" --method "$m" --size 64x64 --out "m-$m.png"
  check "glTF --method $m: exit 2 (rc $rc)" test "$rc" -eq 2
  check "glTF --method $m: names the object ($err)" has "$err" "^wrinkle: error: --method $m: .*object '"
  check "glTF --method $m: no output" test ! -e "m-$m.png"
done
run render --quiet --scene "$orientation" --method normal-map --size 64x64 --out o.png
check "glTF without normal maps, --method normal-map: rendered (rc $rc)" test "$rc" -eq 0
check "glTF without normal maps: one warning saying they are drawn flat ($err)" \
  test "$(lines "$err" 'warning: normal-map: .* objects have no normal map and are drawn flat')" -eq 1
run render --scene "$orientation" --method normal-map --size 64x64 --out o.png
check "the header names the method used ($out)" has "$out" 'wrinkle render: .*OrientationTest.gltf, flat,'

# 13. A glTF material's sampling is named in the header; an explicit --sampling replaces it.
# NormalTangentTest's sampler: magFilter 9729 (LINEAR), minFilter 9986 (NEAREST_MIPMAP_LINEAR).
run render --scene "$ntt" --size 32x32 --out s.png
check "the header names a glTF material's sampling ($out)" \
  has "$out" "sampling: 'NormalTangentTest_low' the file's sampler: mag linear, min nearest, linear between mips"
run render --quiet --scene "$ntt" --sampling trilinear --size 32x32 --out s.png
check "--sampling trilinear on a glTF scene replaces the file's, with a note (rc $rc: $err)" \
  has "$err" "warning: --sampling trilinear replaces the file's sampler of object 'NormalTangentTest_low' (mag linear, min nearest, linear between mips)"

# 12, 14. Options that change nothing, and surface-gradient with nearest, are warned about.
run render --quiet --method normal-map --displacement tessellation --height-filter gather --size 32x32 --out w.png
check "no-effect options: rendered (rc $rc)" test "$rc" -eq 0
check "--displacement without displaced is warned about ($err)" has "$err" 'warning: --displacement has no effect: only --method displaced'
check "--height-filter without blinn-height is warned about ($err)" has "$err" 'warning: --height-filter has no effect'
run render --quiet --scene "$ntt" --shape torus --normal-map "crate-rgb8.png" --size 32x32 --out w.png
check "--shape and --normal-map with --scene are warned about ($err)" \
  test "$(lines "$err" 'has no effect: --scene draws the file')" -eq 2
run render --quiet --method flat --normal-map "crate-rgb8.png" --size 32x32 --out w.png
check "--normal-map with --method flat is warned about ($err)" has "$err" 'warning: --normal-map has no effect: only normal-map'
run render --quiet --method surface-gradient --sampling nearest --size 32x32 --out w.png
check "surface-gradient with nearest is warned about ($err)" has "$err" 'warning: --method surface-gradient with --sampling nearest'
run bake "$height" --size 1024 --amplitude 3 --out w-bake.png --quiet
check "bake --size/--amplitude with IN are warned about ($err)" test "$(lines "$err" 'has no effect: IN')" -eq 2
run render --quiet --size 32x32 --out quiet.png
check "a plain render warns about nothing ($err)" test -z "$err"

# 2. Straight down and up: the sphere covers the middle of the image.
for eye in 0,5,0 0,-5,0; do
  run render --quiet --eye "$eye" --size 64x64 --out "eye$eye.png"
  check "--eye $eye renders (rc $rc)" test "$rc" -eq 0
  centre=$(oiiotool "eye$eye.png" --cut 8x8+28+28 --printstats 2>/dev/null | awk '/Stats Avg/ { print $3 }')
  check "--eye $eye: the centre shows the sphere (mean red $centre)" awk -v v="$centre" 'BEGIN { exit !(v > 0.1) }'
done

# 6. --fov is checked as its message says: above 0 and below 180.
for fov in 1 179; do
  run render --quiet --fov "$fov" --size 32x32 --out "fov$fov.png"
  check "--fov $fov is accepted (rc $rc: $err)" test "$rc" -eq 0
done

# 15. Messages.
run rendr --out a.png
check "unknown command suggests render ($err)" has "$err" "unknown command 'rendr'; did you mean 'render'?"
run render --scene "$height" --out a.png
check "a PNG as --scene says so, no raw byte ($err)" has "$err" 'not valid JSON (it is a PNG image)'
check "a PNG as --scene: exit 2 (rc $rc)" test "$rc" -eq 2
run render --quiet --size 32x32 --out UPPER.PNG
check "--out with an upper-case extension (rc $rc: $err)" test "$rc" -eq 0 -a -s UPPER.PNG

echo "$failures failed"
[ "$failures" -eq 0 ]
