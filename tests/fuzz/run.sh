#!/usr/bin/env bash
# Runs the libFuzzer targets of the `fuzz` preset for a budget each and fails on any crash, leak,
# timeout or out-of-memory (libFuzzer then writes the input under BUILD/fuzz-artifacts/TARGET/:
# add it to tests/fuzz/regressions/TARGET/ with the fix). Prints executions and coverage per target.
# Usage: tests/fuzz/run.sh [--seconds N] [--seed N] [--build DIR] [TARGET...]
#   default: 60 s each, a seed libFuzzer draws (printed with a failure: --seed replays its
#   mutations), build-fuzz/, every target (fuzz_gltf fuzz_image fuzz_golden_manifest
#   fuzz_playground). ctest runs each for 10 s with seed 1, so that a CI failure replays here.
#   First: cmake --preset fuzz && cmake --build --preset fuzz
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
seconds=60 seed=0 build=$here/../../build-fuzz targets=()
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_gltf fuzz_image fuzz_golden_manifest fuzz_playground)
# The Vulkan-free targets need no device; UBSan reports are errors; LSan runs at the end of each.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
summary=()
for t in "${targets[@]}"; do
  bin=$build/bin/$t
  if [ ! -x "$bin" ]; then echo "FAIL $t: $bin is not built (cmake --build --preset fuzz)"; failed=1; continue; fi
  seeds=$build/fuzz-seeds/$t corpus=$build/fuzz-corpus/$t artifacts=$build/fuzz-artifacts/$t
  rm -rf "$seeds"; mkdir -p "$corpus" "$artifacts"
  bash "$here/seeds.sh" "$t" "$seeds" >/dev/null
  max_len=65536; [ "$t" = fuzz_playground ] && max_len=4096
  # OpenImageIO keeps per-thread messages (lsan.supp), so every image input differs in allocations
  # and libFuzzer's per-input leak check (a stop-the-world heap scan, ~0.5 s here) would run on
  # each: these targets are checked for leaks once, by LeakSanitizer at the end of the run.
  per_input_leaks=1; case $t in fuzz_image|fuzz_gltf) per_input_leaks=0 ;; esac
  log=$build/fuzz-$t.log
  "$bin" -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=$max_len \
         -detect_leaks=$per_input_leaks \
         -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "$seeds" >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  line=$(printf '%-22s %4ss  executions %-9s cov %-6s ft %-6s' "$t" "$seconds" "${runs:-?}" "${cov:-?}" "${ft:-?}")
  if [ $rc -ne 0 ]; then
    drawn=$(grep -o 'Seed: [0-9]*' "$log" | head -1 | grep -o '[0-9]*$')
    echo "FAIL $line (exit $rc, seed ${drawn:-?}; log $log):"; grep -E 'ERROR|SUMMARY|Test unit written' "$log" | head -5
    failed=1
  fi
  summary+=("$line")
done
printf '%s\n' "${summary[@]}"
exit $failed
