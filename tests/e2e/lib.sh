# What every end-to-end script starts with, sourced after `set -u`: `wrinkle` runs the binary under
# test ($1; in sanitizer builds with the preload of tests/CMakeLists.txt, which the script's other
# tools must not get), in a scratch folder removed at exit, with a failure count.
wrinkle_bin=$1
wrinkle() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failures=0
