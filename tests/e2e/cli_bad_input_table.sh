# Sourced by cli_bad_input.sh: every command tried as a new user would (issue 13, section 5):
# missing values, wrong types, NaN and infinities, a folder or a pipe where a file is expected, an
# unreadable file, an empty file, an option given twice. One row each: what, the text the one error
# line must contain, the command line.

fix=$(mktemp -d)  # inputs; $work stays empty so that a stray output shows
trap 'rm -rf "$work" "$fix"' EXIT
mkdir "$fix/folder"
: >"$fix/empty.gltf"
: >"$fix/empty.png"
: >"$fix/empty.json"
echo '{}' >"$fix/some.gltf"
printf '\x89PNG\r\n\x1a\n' >"$fix/nm.png"  # refused before it is read
mkdir "$fix/dir.png"
mkfifo "$fix/pipe.gltf"
echo '{"asset": {"version": "2.0"}}' >"$fix/unreadable.gltf"
chmod 000 "$fix/unreadable.gltf"
cat >"$fix/nan.json" <<'EOF'
{"cases": [{"name": "c", "render": {"fov": "nan"}, "golden": "c.png"}]}
EOF
cat >"$fix/emptyvalue.json" <<'EOF'
{"cases": [{"name": "c", "render": {"size": ""}, "golden": "c.png"}]}
EOF
cat >"$fix/twice.json" <<'EOF'
{"cases": [{"name": "c", "render": {"frobnicate": 1}, "golden": "c.png"}]}
EOF

# A file this process cannot read. Root reads any file whatever its mode; without the capabilities
# that let it (CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH) it is refused like anyone else.
wrinkle_unprivileged() {
  setpriv --bounding-set -dac_override,-dac_read_search -- \
    env LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@"
}
unreadable_runner=wrinkle
if [ "$(id -u)" -eq 0 ]; then
  if setpriv --bounding-set -dac_override,-dac_read_search -- true 2>/dev/null &&
     ! setpriv --bounding-set -dac_override,-dac_read_search -- cat "$fix/unreadable.gltf" >/dev/null 2>&1; then
    unreadable_runner=wrinkle_unprivileged
  else
    unreadable_runner=
    echo "skip unreadable-file rows: running as root and cannot drop CAP_DAC_OVERRIDE here (setpriv)"
  fi
fi
unreadable() {  # unreadable WHAT ARGS...: the file cannot be opened
  [ -n "$unreadable_runner" ] || return 0
  local saved=$run; run=$unreadable_runner
  expect_says "$1" "cannot be read (Permission denied)" "${@:2}"
  run=$saved
}

# render
expect_says "render: value missing"        "--size needs a value"                 render --size
expect_says "render: float not a number"   "--fov 'abc': not a number"            render --fov abc --out a.png
expect_says "render: int not whole"        "--timeout-ms '1.5': not a whole number" render --timeout-ms 1.5 --out a.png
expect_says "render: int out of range"     "--normal-map-size '99999999999'"     render --normal-map-size 99999999999 --out a.png
expect_says "render: fov nan"              "--fov 'nan': not a finite number"     render --fov nan --out a.png
expect_says "render: amplitude inf"        "--amplitude 'inf': not a finite number" render --amplitude inf --out a.png
expect_says "render: frequency -inf"       "--frequency '-inf': not a finite number" render --frequency -inf --out a.png
expect_says "render: ortho 1e400"          "--ortho '1e400': not a finite number" render --ortho 1e400 --out a.png
expect_says "render: eye nan"              "--eye 'nan,0,1'"                      render --eye nan,0,1 --out a.png
expect_says "render: fov 180 names value"  "--fov 180: must be above 0"           render --fov 180 --out a.png
expect_says "render: empty value"          "--fov: the value is empty"            render --fov '' --out a.png
expect_says "render: empty out"            "--out: the value is empty"            render --out ''
expect_says "render: option twice"         "--size given 2 times; give it once"   render --size 64x64 --size 128x128 --out a.png
expect_says "render: flag twice"           "--quiet given 2 times"                render --quiet --quiet --out a.png
expect_says "render: typo suggests"        "unknown option '--normal-maps'; did you mean '--normal-map'?" render --normal-maps x.png
expect_says "render: stray argument"       "unexpected argument 'stray.png'"      render stray.png
expect_says "render: scene is a folder"    "--scene '$fix/folder': is a folder, not a file" render --scene "$fix/folder" --out a.png
expect_says "render: scene is empty"       "--scene '$fix/empty.gltf': is empty"  render --scene "$fix/empty.gltf" --out a.png
expect_says "render: scene is a pipe"      "--scene '$fix/pipe.gltf': is not a regular file" render --scene "$fix/pipe.gltf" --out a.png
expect_says "render: scene missing"        "--scene 'nope.gltf': no such file"    render --scene nope.gltf --out a.png
expect_says "render: normal map folder"    "--normal-map '$fix/folder': is a folder" render --normal-map "$fix/folder" --out a.png
expect_says "render: normal map empty"     "--normal-map '$fix/empty.png': is empty" render --normal-map "$fix/empty.png" --out a.png
expect_says "render: out is the input"     "--out '$fix/nm.png': is --normal-map '$fix/nm.png', which the run reads; give --force" \
                                           render --normal-map "$fix/nm.png" --out "$fix/nm.png"
expect_says "render: out is a folder"      "--out '$fix/dir.png': is a folder"    render --out "$fix/dir.png"
unreadable  "render: scene unreadable"     render --scene "$fix/unreadable.gltf" --out a.png

# bake
expect_says "bake: value missing"          "--out needs a value"                  bake --height bumps --out
expect_says "bake: neither input"          "give either a height map IN or --height" bake --out a.png
expect_says "bake: IN is a folder"         "IN '$fix/folder': is a folder"        bake "$fix/folder" --out a.png
expect_says "bake: IN is empty"            "IN '$fix/empty.png': is empty"        bake "$fix/empty.png" --out a.png
expect_says "bake: IN missing"             "IN 'nope.png': no such file"          bake nope.png --out a.png
expect_says "bake: strength nan"           "--strength: 'nan'"                    bake --height bumps --strength nan --out a.png
expect_says "bake: size not a number"      "--size: 'abc'"                        bake --height bumps --size abc --out a.png
expect_says "bake: out twice"              "--out given 2 times"                  bake --height bumps --out a.png --out b.png
expect_says "bake: out is IN"              "--out '$fix/nm.png': is IN '$fix/nm.png'" bake "$fix/nm.png" --out "$fix/nm.png"
unreadable  "bake: IN unreadable"          bake "$fix/unreadable.gltf" --out a.png

# tangents
expect_says "tangents: IN is a folder"     "IN '/tmp': is a folder, not a file"   tangents /tmp out.glb
expect_says "tangents: IN is empty"        "IN '$fix/empty.gltf': is empty"       tangents "$fix/empty.gltf" out.glb
expect_says "tangents: IN required"        "IN is required"                       tangents
expect_says "tangents: extra argument"     "unexpected argument 'c.glb'"          tangents "$fix/some.gltf" b.glb c.glb
expect_says "tangents: OUT is IN"          "OUT '$fix/some.gltf': is IN '$fix/some.gltf'" tangents "$fix/some.gltf" "$fix/some.gltf"
expect_says "tangents: IN is a pipe"       "is not a regular file"                tangents "$fix/pipe.gltf" out.glb
unreadable  "tangents: IN unreadable"      tangents "$fix/unreadable.gltf" out.glb

# info
expect_says "info: FILE required"          "FILE is required"                     info
expect_says "info: FILE is a folder"       "FILE '$fix/folder': is a folder"      info "$fix/folder"
expect_says "info: FILE is empty"          "FILE '$fix/empty.gltf': is empty"     info "$fix/empty.gltf"
expect_says "info: flag twice"             "--json given 2 times"                 info "$fix/some.gltf" --json --json
unreadable  "info: FILE unreadable"        info "$fix/unreadable.gltf"

# bench
expect_says "bench: frames not a number"   "--frames 'abc': not a whole number"   bench --frames abc
expect_says "bench: value missing"         "--sizes needs a value"                bench --sizes
expect_says "bench: zero size, one prefix" "--sizes '0x0': the image size must be at least 1x1" bench --sizes 0x0
expect_says "bench: bad segments"          "--displaced-segments 'x': must be a whole number" bench --displaced-segments x
expect_says "bench: quick twice"           "--quick given 2 times"                bench --quick --quick
expect_says "bench: out-dir is a file"     "': not a folder"              bench --quick --out-dir "$fix/some.gltf"

# golden
expect_says "golden: MANIFEST required"    "MANIFEST is required"                 golden
expect_says "golden: MANIFEST folder"      "MANIFEST '$fix/folder': is a folder"  golden "$fix/folder"
expect_says "golden: MANIFEST empty"       "MANIFEST '$fix/empty.json': is empty" golden "$fix/empty.json"
expect_says "golden: MANIFEST missing"     "MANIFEST 'nope.json': no such file"   golden nope.json
expect_says "golden: shard value missing"  "--shard needs a value"                golden "$fix/nan.json" --shard
expect_says "golden: shard twice"          "--shard given 2 times"                golden "$fix/nan.json" --shard 1/2 --shard 2/2
expect_says "golden: case value nan"       "case 'c'.render: --fov 'nan': not a finite number" golden "$fix/nan.json"
expect_says "golden: case value empty"     "case 'c'.render: --size: the value is empty" golden "$fix/emptyvalue.json"
expect_says "golden: case unknown key"     "case 'c'.render.frobnicate: not an option" golden "$fix/twice.json"
unreadable  "golden: MANIFEST unreadable"  golden "$fix/unreadable.gltf"

# The viewer and the playground: the same rules before any window opens.
if [ -n "$viewer_bin" ]; then
  run=viewer
  expect_says "viewer: value missing"      "--frames needs a value"               --frames
  expect_says "viewer: frames not a number" "--frames 'x': not a whole number"    --frames x
  expect_says "viewer: fov inf"            "--fov 'inf': not a finite number"     --fov inf
  expect_says "viewer: scene is a folder"  "is a folder, not a file"              "$fix/folder"
  expect_says "viewer: scene is empty"     "is empty"                             "$fix/empty.gltf"
  expect_says "viewer: option twice"       "--method given 2 times"               --method flat --method normal-map
  expect_says "viewer: typo suggests"      "did you mean '--screenshot'?"         --screenshots x.png
  run=playground
  expect_says "playground: value missing"  "--deadline-ms needs a value"          "$fix/some.gltf" --deadline-ms
  expect_says "playground: not a number"   "--deadline-ms 'soon': not a whole number" "$fix/some.gltf" --deadline-ms soon
  expect_says "playground: FILE folder"    "FILE '$fix/folder': is a folder"      "$fix/folder" --once --out a.png
  expect_says "playground: FILE missing"   "FILE 'nope.glsl': no such file"       nope.glsl --once --out a.png
  expect_says "playground: FILE pipe"      "is not a regular file"                "$fix/pipe.gltf" --once --out a.png
  expect_says "playground: option twice"   "--out given 2 times"                  "$fix/some.gltf" --once --out a.png --out b.png
  expect_says "playground: size nan"       "--size 'nanxnan'"                     "$fix/some.gltf" --once --size nanxnan --out a.png
  run=wrinkle
fi

# Limits (issue 13, section 2): crafted files a few hundred bytes long that claim what would not
# fit; each is refused before anything is allocated, naming the limit.
python3 "$here/make_limit_inputs.py" "$fix/limits"
L=$fix/limits
expect_says "limit: PNG 100000^2 normal map" "a PNG of 100000x100000 is more than the 16384 pixels per side" \
                                           render --normal-map "$L/png_100000.png" --out a.png
expect_says "limit: PNG past the budget"   "a PNG of 16000x16000: 1.9 GiB is more than the memory budget of 1.0 GiB" \
                                           render --memory-budget 1GiB --normal-map "$L/png_16000_rgba16.png" --out a.png
expect_says "limit: bake PNG 100000^2"     "a PNG of 100000x100000 is more than the 16384" bake "$L/png_100000.png" --out a.png
expect_says "limit: glTF buffers together" "buffers[*].byteLength (2 buffers): 2.0 GiB is more than the memory budget of 1.5 GiB" \
                                           render --memory-budget 1.5GiB --scene "$L/buffers_2gib.gltf" --out a.png
expect_says "limit: accessor without data" "accessors[0].count 10000000 without a bufferView: 114 MiB is more than the memory budget of 64 MiB" \
                                           render --memory-budget 64MiB --scene "$L/accessor_no_view.gltf" --out a.png
expect_says "limit: glTF image 100000^2"   "images[0].uri: a PNG of 100000x100000 is more than the 16384" \
                                           render --scene "$L/image_100000.gltf" --out a.png
expect_says "limit: tangents past budget"  "buffers[*].byteLength (2 buffers): 2.0 GiB is more than the memory budget of 1.5 GiB" \
                                           tangents --memory-budget 1.5GiB "$L/buffers_2gib.gltf" out.glb
expect_says "limit: tangents accessor"     "accessors[0].count 10000000 without a bufferView: 114 MiB is more than the memory budget of 64 MiB" \
                                           tangents --memory-budget 64MiB "$L/accessors_no_view_tangents.gltf" out.glb
expect_says "tangents: IN not JSON"        "not_json.gltf: " tangents "$corpus/not_json.gltf" out.glb
expect_says "tangents: IN index range"     "index_out_of_range.gltf: " tangents "$corpus/index_out_of_range.gltf" out.glb
expect_says "limit: manifest cases"        "100001 cases, more than the limit of 100000" golden "$L/manifest_100001.json"
expect_says "limit: budget not a size"     "--memory-budget 'lots': expected a size" render --memory-budget lots --out a.png
expect_says "limit: budget zero"           "--memory-budget '0'" render --memory-budget 0 --out a.png
