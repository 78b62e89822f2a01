#!/usr/bin/env bash
# wrinkle info on the Khronos models, an embedded-image .glb made from one of them and the small
# embedded-image files: its JSON agrees with the files read independently (check_info.py: the glTF
# JSON and oiiotool), a few values are the ones known from the models' JSON, and bad input is
# refused with exit code 2 and one message naming the file and the JSON path.
set -eu
wrinkle_bin=$1
assets=$2
wrinkle() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@"; }
here=$(cd "$(dirname "$0")" && pwd)
data="$here/../data"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

python3 "$here/../support/pack_glb.py" "$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf" \
  "$work/NormalTangentTest.glb"
files=("$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf"
       "$assets/gltf/NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf"
       "$assets/gltf/OrientationTest/glTF/OrientationTest.gltf"
       "$work/NormalTangentTest.glb"
       "$data/gltf-images/embedded.glb" "$data/gltf-images/datauri.gltf")
for f in "${files[@]}"; do
  name=$(basename "$f")
  wrinkle info --json "$f" > "$work/$name.json"
  python3 "$here/check_info.py" "$f" "$work/$name.json"
done

# Values known from the models' JSON (accessors[POSITION].count, accessors[indices].count).
ntt="$work/NormalTangentTest.gltf.json"
python3 - "$ntt" "$work/NormalTangentMirrorTest.gltf.json" "$work/NormalTangentTest.glb.json" <<'EOF'
import json, sys
ntt, mirror, glb = (json.load(open(p)) for p in sys.argv[1:])
p = ntt["meshes"][0]["primitives"][0]
assert (p["vertices"], p["indices"], p["triangles"], p["tangents"]) == (3983, 23322, 7774, "generated"), p
assert [i["decodedByRender"] for i in ntt["images"]] == [True, False, True], ntt["images"]
assert (ntt["images"][2]["width"], ntt["images"][2]["height"]) == (2048, 2048)
q = mirror["meshes"][0]["primitives"][0]
assert (q["vertices"], q["tangents"]) == (2770, "supplied"), q
assert q["attributes"]["TANGENT"] == {"type": "VEC4", "componentType": "float", "normalized": False}
assert glb["container"] == "glb" and glb["images"][0]["storage"].startswith("bufferView")
assert glb["meshes"] == ntt["meshes"]
print("ok   known values of NormalTangentTest and NormalTangentMirrorTest")
EOF

# Extensions: the loader's table (gltf/extensions.h) says what wrinkle does with each.
python3 - "$data/gltf-images/datauri.gltf" "$work/extensions.gltf" <<'EOF'
import json, sys
doc = json.load(open(sys.argv[1]))
doc["extensionsUsed"] = ["KHR_materials_emissive_strength", "EXT_made_up_by_a_test"]
json.dump(doc, open(sys.argv[2], "w"))
EOF
wrinkle info --json "$work/extensions.gltf" > "$work/extensions.json"
python3 - "$work/extensions.json" <<'EOF'
import json, sys
e = {x["name"]: x for x in json.load(open(sys.argv[1]))["extensions"]}
assert e["KHR_materials_emissive_strength"]["support"] == "ignored", e
assert e["EXT_made_up_by_a_test"]["support"] == "unknown", e
assert not any(x["required"] for x in e.values()), e
print("ok   extensions reported from the loader's table")
EOF

# Plain text: one line per primitive with its counts.
wrinkle info "$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf" | tee "$work/text.txt"
grep -q "primitives\[0\]: triangles, 3983 vertices, 23322 indices, 7774 triangles, material 0, tangents generated" "$work/text.txt"
grep -q "images\[2\]: file 'NormalTangentTest_Normal.png', PNG 2048x2048, 3 channels, 8-bit" "$work/text.txt"

# Bad input: exit code 2, one error line naming the file and the JSON path.
refused() {
  local expect=$1; shift
  set +e
  err=$(wrinkle info "$@" 2>&1 >/dev/null)
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "FAIL info $*: exit code $rc, expected 2 ($err)"; exit 1; }
  [ "$(printf '%s\n' "$err" | grep -c '^wrinkle: error:')" -eq 1 ] || { echo "FAIL: $err"; exit 1; }
  printf '%s' "$err" | grep -qF -- "$expect" || { echo "FAIL info $*: '$expect' not in: $err"; exit 1; }
  echo "ok   refused: $err"
}
refused "version_3.gltf: asset.version" "$data/gltf-bad/version_3.gltf"
refused "image_data_uri_not_base64.gltf: images[0].uri" "$data/gltf-bad/image_data_uri_not_base64.gltf"
refused "no such file" "$work/absent.gltf"
