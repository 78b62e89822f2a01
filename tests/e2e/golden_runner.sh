#!/usr/bin/env bash
# wrinkle golden as a user's CI runs it: bless, pass, a real difference fails with its files and
# JUnit, --cases and --shard select, a bless beyond a method's bound is refused, bad manifests
# exit 2 naming the case and key.
set -u
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
check() {  # check WHAT EXPECTED_RC ACTUAL_RC [condition...]
  local what=$1 want=$2 got=$3
  if [ "$got" -ne "$want" ]; then echo "FAIL $what: exit code $got, expected $want"; failures=$((failures + 1)); return 1; fi
  echo "ok   $what"
}
case_json() {  # NAME RENDER-JSON
  printf '{"name": "%s", "render": %s, "golden": "%s.png", "normals_golden": "%s.exr"}' "$1" "$2" "$1" "$1"
}
{
  echo '{"cases": ['
  case_json plane '{"shape": "plane", "method": "blinn-analytic", "size": "64x64"}'; echo ','
  case_json sphere '{"shape": "sphere", "method": "normal-map", "frequency": 4, "size": "64x48", "light-dir": [0, 1, 1]}'; echo ','
  case_json torus '{"shape": "torus", "method": "flat", "size": "48x48", "blinn-phong": true}'
  echo ']}'
} > m.json

wrinkle golden m.json --quiet > out.txt 2>&1; rc=$?
check "no goldens yet: every case fails" 1 $rc && grep -q "golden: 0 passed, 3 failed" out.txt || { cat out.txt; failures=$((failures + 1)); }
wrinkle golden m.json --bless --validation > out.txt 2>&1; rc=$?
check "bless writes the goldens" 0 $rc
for f in plane.png plane.exr plane.error.json sphere.png sphere.exr sphere.error.json torus.png; do
  [ -s "$f" ] || { echo "FAIL bless did not write $f"; failures=$((failures + 1)); }
done
[ ! -e torus.error.json ] || { echo "FAIL flat states no bound, yet torus.error.json was written"; failures=$((failures + 1)); }
grep -q '"method": "normal-map"' sphere.error.json || { echo "FAIL sphere.error.json: $(cat sphere.error.json)"; failures=$((failures + 1)); }
wrinkle golden m.json --validation --junit j.xml --out-dir outdir > out.txt 2>&1; rc=$?
check "the same renders pass" 0 $rc
grep -q 'tests="3" failures="0"' j.xml || { echo "FAIL junit: $(cat j.xml)"; failures=$((failures + 1)); }
[ -z "$(ls outdir | grep -v report.html)" ] || { echo "FAIL files for passing cases: $(ls outdir)"; failures=$((failures + 1)); }

# A real difference: the sphere lit from elsewhere; its normals stay (the AOV does not see light).
sed 's/"light-dir": \[0, 1, 1\]/"light-dir": [1, 0, 1]/' m.json > moved.json
wrinkle golden moved.json --junit j2.xml --out-dir faildir > out.txt 2>&1; rc=$?
check "a moved light fails" 1 $rc
grep -q "FAIL sphere: .* differ by more than 5 codes" out.txt || { echo "FAIL message: $(cat out.txt)"; failures=$((failures + 1)); }
for f in sphere.actual.png sphere.diff.png report.html; do
  [ -s "faildir/$f" ] || { echo "FAIL --out-dir lacks $f"; failures=$((failures + 1)); }
done
[ ! -e faildir/plane.actual.png ] || { echo "FAIL a passing case wrote files"; failures=$((failures + 1)); }
grep -q 'tests="3" failures="1"' j2.xml && grep -q '<testcase classname="golden" name="sphere"' j2.xml ||
  { echo "FAIL junit of the failure: $(cat j2.xml)"; failures=$((failures + 1)); }
grep -q "sphere.actual.png" faildir/report.html || { echo "FAIL report.html shows no actual image"; failures=$((failures + 1)); }
# A changed normal (a different amplitude) fails the AOV comparison too.
sed 's/"method": "blinn-analytic", "size": "64x64"/"method": "blinn-analytic", "amplitude": 0.06, "size": "64x64"/' m.json > steeper.json
wrinkle golden steeper.json --cases plane --out-dir normdir > out.txt 2>&1; rc=$?
check "a steeper bump fails on colour and normals" 1 $rc
grep -q "normals .* deg mean" out.txt && [ -s normdir/plane.normals-diff.png ] || { echo "FAIL normals: $(cat out.txt)"; failures=$((failures + 1)); }

# Selection.
wrinkle golden moved.json --cases plane,torus --quiet > out.txt 2>&1; rc=$?
check "--cases skips the failing case" 0 $rc
grep -q "golden: 2 passed, 0 failed" out.txt || { echo "FAIL --cases: $(cat out.txt)"; failures=$((failures + 1)); }
total=0
for k in 1 2 3; do
  wrinkle golden m.json --shard $k/3 --quiet > out.txt 2>&1
  n=$(sed -n 's/^golden: \([0-9]*\) passed.*/\1/p' out.txt); total=$((total + n))
done
[ "$total" -eq 3 ] && echo "ok   --shard 1/3, 2/3, 3/3 cover the 3 cases once" || { echo "FAIL shards covered $total cases"; failures=$((failures + 1)); }

# A bless beyond the method's stated bound is refused and writes nothing: bricks at full frequency
# on a 32x32 torus put many bricks in a pixel (measured 12-15 deg off the exact normal).
printf '{"cases": [{"name": "coarse", "render": {"shape": "torus", "height": "bricks", "method": "normal-map", "size": "32x32"}, "golden": "coarse.png"}]}' > coarse.json
wrinkle golden coarse.json --bless > out.txt 2>&1; rc=$?
check "a bless beyond the bound is refused" 1 $rc
grep -q "refused: .* beyond normal-map's bound" out.txt && [ ! -e coarse.png ] || { echo "FAIL refusal: $(cat out.txt); $(ls)"; failures=$((failures + 1)); }

# Reuse across cases: comparing 6 cases of 2 variants (normal-map, flat), 2 normal maps (the
# sphere's, twice, and the torus's) and 2 sizes creates 2 pipelines, 2 textures and 2 targets, and
# bakes the 2 normal maps once each (the sphere's is reused once); the images are the same bit for
# bit with --no-reuse and as single `wrinkle render` runs.
mkdir -p reuse noreuse
rcase() {  # NAME RENDER-JSON
  printf '{"name": "%s", "render": %s, "golden": "%s.png"}' "$1" "$2" "$1"
}
{
  echo '{"cases": ['
  rcase s-nm '{"shape": "sphere", "method": "normal-map", "frequency": 3, "size": "32x32"}'; echo ','
  rcase t-nm '{"shape": "torus", "method": "normal-map", "frequency": 3, "size": "32x32"}'; echo ','
  rcase s-flat '{"shape": "sphere", "method": "flat", "size": "32x32"}'; echo ','
  rcase p-flat '{"shape": "plane", "method": "flat", "size": "32x32"}'; echo ','
  rcase s-nm-lit '{"shape": "sphere", "method": "normal-map", "frequency": 3, "size": "32x32", "light-dir": [1, 0, 1]}'; echo ','
  rcase s-flat-48 '{"shape": "sphere", "method": "flat", "size": "48x48"}'
  echo ']}'
} > reuse/m.json
cp reuse/m.json noreuse/m.json
wrinkle golden reuse/m.json --bless --validation > out.txt 2>&1; rc=$?
check "bless with reuse" 0 $rc
wrinkle golden reuse/m.json --validation > out.txt 2>&1; rc=$?
check "the blessed cases pass" 0 $rc
grep -q "golden: 6 cases, 6 renders: created 2 pipelines, 2 textures, 2 targets; reused 4, 1, 4; baked 2 height or normal maps, reused 1" out.txt ||
  { echo "FAIL reuse counts: $(cat out.txt)"; failures=$((failures + 1)); }
wrinkle golden noreuse/m.json --bless --no-reuse --validation > out.txt 2>&1; rc=$?
check "bless with --no-reuse" 0 $rc
! grep -q "created" out.txt || { echo "FAIL --no-reuse reports reuse: $(cat out.txt)"; failures=$((failures + 1)); }
for n in s-nm t-nm s-flat p-flat s-nm-lit s-flat-48; do
  cmp -s reuse/$n.png noreuse/$n.png || { echo "FAIL $n.png differs with --no-reuse"; failures=$((failures + 1)); }
done
wrinkle render --shape sphere --method normal-map --frequency 3 --size 32x32 --light-dir 1,0,1 --quiet --out single.png
cmp -s single.png reuse/s-nm-lit.png && echo "ok   reused and --no-reuse renders equal each other and wrinkle render" ||
  { echo "FAIL s-nm-lit.png differs from wrinkle render's"; failures=$((failures + 1)); }

# Bad manifests: exit 2, one error line naming the case and the key, nothing rendered.
bad() {
  local what=$1 json=$2 expect=$3
  printf '%s' "$json" > bad.json
  local err; err=$(wrinkle golden bad.json 2>&1 >/dev/null); local rc=$?
  if [ "$rc" -ne 2 ] || ! printf '%s' "$err" | grep -q -- "$expect"; then
    echo "FAIL $what: rc $rc, '$err' (expected '$expect')"; failures=$((failures + 1))
  else
    echo "ok   $what: $err"
  fi
}
bad "not json" '{"cases": [' "not valid JSON"
bad "no cases" '{"cases": []}' "no case"
bad "unknown render key" '{"cases": [{"name": "a", "render": {"shpe": "plane"}, "golden": "a.png"}]}' "case 'a'.render.shpe"
bad "output key" '{"cases": [{"name": "a", "render": {"out": "x.png"}, "golden": "a.png"}]}' "case 'a'.render.out"
bad "bad value" '{"cases": [{"name": "a", "render": {"shape": "cube"}, "golden": "a.png"}]}' "case 'a'.render: --shape"
bad "bad size" '{"cases": [{"name": "a", "render": {"size": "0x0"}, "golden": "a.png"}]}' "case 'a'.render: --size"
bad "duplicate name" '{"cases": [{"name": "a", "render": {}, "golden": "a.png"}, {"name": "a", "render": {}, "golden": "b.png"}]}' "used twice"
bad "unsafe name" '{"cases": [{"name": "../a", "render": {}, "golden": "a.png"}]}' "cases\[0\].name"
bad "golden not png" '{"cases": [{"name": "a", "render": {}, "golden": "a.jpg"}]}' "case 'a'.golden"
bad "tolerance" '{"cases": [{"name": "a", "render": {}, "golden": "a.png", "tolerance": {"max_codes": 300}}]}' "case 'a'.tolerance.max_codes"
bad "unknown case key" '{"cases": [{"name": "a", "render": {}, "golden": "a.png", "tol": 1}]}' "cases\[0\].tol"
bad "missing scene file" '{"cases": [{"name": "a", "render": {"scene": "nothere.gltf"}, "golden": "a.png"}]}' "case 'a'.render: --scene"
wrinkle golden m.json --cases nothere > /dev/null 2>&1; check "--cases naming no case" 2 $?
wrinkle golden m.json --shard 4/3 > /dev/null 2>&1; check "--shard 4/3" 2 $?
wrinkle golden nothere.json > /dev/null 2>&1; check "missing manifest" 2 $?

echo "$failures failures"
[ "$failures" -eq 0 ]
