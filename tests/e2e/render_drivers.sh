#!/usr/bin/env bash
# Issue 12 §1: a render on the default device (lavapipe) has the Vulkan loader load lavapipe's
# driver alone (VK_DRIVER_FILES set to lavapipe's manifests, gpu/context.h): radv, anv and hasvk cost ~40 ms of
# dynamic linking per process and are never used. Checked with the dynamic loader's own log
# (LD_DEBUG=files lists every object mapped, dlopen'ed drivers included). Also: --device lifts the
# limit; a user's own loader variables are kept; and where lavapipe's manifest does not load, the
# render still finds a driver through the retry without the limit.
set -u
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"  # (changes into a scratch folder)

icds=/usr/share/vulkan/icd.d
others=$(ls "$icds" 2>/dev/null | grep -v lvp | wc -l)

drivers() {  # the Vulkan drivers a run mapped, one line
  cat "$work"/ld.* | grep -o 'file=[^ ]*libvulkan_[a-z_]*\.so' | sed 's/.*libvulkan_//; s/\.so//' | sort -u | tr '\n' ' '
}
check() {  # check WHAT EXPECTED-DRIVERS(a regex over the list) [env...] -- wrinkle-args...
  local what=$1 expected=$2; shift 2
  local envs=()
  while [ "$1" != -- ]; do envs+=("$1"); shift; done
  shift
  rm -f "$work"/ld.*
  if ! env "${envs[@]}" LD_DEBUG=files LD_DEBUG_OUTPUT="$work/ld" \
         LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@" >/dev/null 2>"$work/err"; then
    echo "FAIL $what: wrinkle $* failed: $(cat "$work/err")"; failures=$((failures + 1)); return
  fi
  local got
  got=$(drivers)
  if [[ "$got" =~ ^($expected)\ $ ]]; then
    printf 'ok   %-46s drivers: %s\n' "$what" "$got"
  else
    echo "FAIL $what: drivers loaded: ${got:-none} (expected $expected)"; failures=$((failures + 1))
  fi
}

args=(render --size 32x32 --shape sphere --method normal-map --out a.png)
check "default device: lavapipe alone" "lvp" -- "${args[@]}"
if [ "$others" -gt 0 ]; then
  # Control: the log sees the other drivers where they are loaded.
  check "control: --device 0 loads every driver" "([a-z_]+ )+[a-z_]+" -- "${args[@]}" --device 0
  # A user's own list is kept: every manifest named, every driver loaded.
  check "the user's VK_DRIVER_FILES is kept" "([a-z_]+ )+[a-z_]+" \
    VK_DRIVER_FILES="$(ls "$icds"/*.json | tr '\n' ':')" -- "${args[@]}"
else
  echo "note: only lavapipe's manifest is installed; the controls with other drivers are not run"
fi
# A user's selection is kept: one that matches no driver is not replaced by ours.
if VK_LOADER_DRIVERS_SELECT='*no-such-driver*' LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" \
     "$wrinkle_bin" "${args[@]}" >/dev/null 2>"$work/err" || ! grep -q 'Vulkan.*instance\|no Vulkan device' "$work/err"; then
  echo "FAIL a user's VK_LOADER_DRIVERS_SELECT was overridden: $(head -1 "$work/err")"; failures=$((failures + 1))
else
  echo "ok   a user's VK_LOADER_DRIVERS_SELECT is kept: $(head -1 "$work/err")"
fi
# lavapipe's manifest broken (its library missing) while lavapipe is installed under another
# manifest name: the limited try finds no driver, the retry without the limit finds lavapipe.
mkdir -p "$work/data/vulkan/icd.d"
lvp=$(ls "$icds"/lvp_*.json | head -1)
sed 's|"library_path": *"[^"]*"|"library_path": "/nonexistent/libvulkan_lvp.so"|' "$lvp" \
  > "$work/data/vulkan/icd.d/$(basename "$lvp")"
cp "$lvp" "$work/data/vulkan/icd.d/renamed_icd.$(uname -m).json"
check "lavapipe's manifest broken: the retry" "lvp" XDG_DATA_DIRS="$work/data" -- "${args[@]}"

echo "$failures failed"
[ "$failures" -eq 0 ]
