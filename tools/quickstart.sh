#!/usr/bin/env bash
# One command from a fresh Debian 12 machine (as root) to a result:
#   tools/quickstart.sh render   installs what is missing, builds Release, renders the default scene
#   tools/quickstart.sh test     installs what is missing, builds Release, runs the whole test suite
#   tools/quickstart.sh test fuzz   also builds the fuzz preset (clang, ASan + UBSan, build-fuzz/)
#                                and runs each libFuzzer target for 10 s (what CI runs, .ci/run)
# Either way the CLI ends up at build/bin/wrinkle.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-render} extra=${2:-}
case "$mode" in render|test) ;; *) echo "usage: tools/quickstart.sh render|test [fuzz]" >&2; exit 2 ;; esac
case "$extra" in ""|fuzz) ;; *) echo "usage: tools/quickstart.sh render|test [fuzz]" >&2; exit 2 ;; esac

bash tools/setup-debian12.sh
cmake --preset release
cmake --build --preset release

case "$mode" in
  render)
    LP_NUM_THREADS=${LP_NUM_THREADS:-2} build/bin/wrinkle render --size 1024x1024 --out build/wrinkle.png
    ;;
  test)
    # Independent test oracles from npm (the reference MikkTSpace, Khronos' glTF validator) and
    # gltfpack (a real pipeline whose outputs the glTF tests load),
    # pinned by their lock files.
    npm ci --prefix tests/oracle --no-audit --no-fund
    npm ci --prefix tests/validator --no-audit --no-fund
    npm ci --prefix tests/gltfpack --no-audit --no-fund
    ctest --test-dir build --output-on-failure --timeout 900
    if [ "$extra" = fuzz ]; then
      cmake --preset fuzz
      cmake --build --preset fuzz
      ctest --preset fuzz
    fi
    ;;
esac
