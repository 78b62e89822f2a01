#!/usr/bin/env bash
# consumer.install_build_run: installs this build into a temporary prefix, builds tests/consumer
# against that prefix alone (find_package(wrinkle CONFIG)), renders NormalTangentTest with it and
# compares the image with the installed CLI's render of the same view.
# Usage: run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unset WRINKLE_SHADER_DIR WRINKLE_OIIO_MODULE
export XDG_CACHE_HOME="$work/cache"  # the SPIR-V cache of this run only
prefix="$work/prefix"

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
for f in lib/libwrinkle_engine.a lib/libwrinkle-oiio.so bin/wrinkle lib/cmake/wrinkle/wrinkleConfig.cmake \
         include/wrinkle/render/renderer.h include/wrinkle/wrinkle_shared.h \
         share/wrinkle/shaders/forward.frag share/wrinkle/shaders/include/normal_decode.glsl; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f" >&2; exit 1; }
done
if find "$prefix/include" -path '*private*' -o -name internal.h -o -name tangents_internal.h \
    -o -name huge_pages.h -o -name image_io_module.h | grep .; then
  echo "a private header was installed" >&2
  exit 1
fi

scene="$src/tests/assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf"
"$prefix/bin/wrinkle" render --validation --scene "$scene" --method normal-map --eye 0,0,-5 \
  --ortho 1.3 --light-dir -0.4,0.5,-1 --size 256x256 --out "$work/reference.png" >/dev/null

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" "${launcher[@]}" >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log" || { cat "$work/build.log"; exit 1; }

out=$(LP_NUM_THREADS=2 "$work/build/render-compare" "$scene" "$work/reference.png" "$work/out.png")
echo "$out"
# Found under the prefix, not in the source or build tree.
grep -qxF "shaders $prefix/share/wrinkle/shaders" <<<"$out"
grep -qxF "image module $prefix/lib/libwrinkle-oiio.so" <<<"$out"
