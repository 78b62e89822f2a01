#!/usr/bin/env bash
# The presenter's frames back to back on a private Xvfb under the validation layer's
# synchronization validation, its checks between submissions included (test_presenter_sync.cpp
# says what it checks and what the layer cannot see; it also fails where the setting did not
# take), then the viewer itself through both paths in the same mode (any validation message makes
# it exit 1; with the setting the layer 1.3.239 crashed on a device wait between an acquire and
# its present, which the viewer once made).
# Usage: presenter_sync.sh WRINKLE_PRESENTER_SYNC_TESTS WRINKLE_VIEWER
source "$(dirname "$0")/lib.sh"
TESTS=$1
VIEWER=$2
# The layer reads a list separated by ':' from the environment (',' only from its settings file).
export VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT:VALIDATION_CHECK_ENABLE_SYNCHRONIZATION_VALIDATION_QUEUE_SUBMIT
start_xvfb
"$TESTS" || fail "the presenter's frames under synchronization validation (exit $?)"
cd "$WORK"
for path in swapchain x11-shm; do
  "$VIEWER" --frames 30 --size 200x150 --validation --no-vsync --present "$path" \
    >"$WORK/viewer-$path.log" 2>&1 || fail "viewer, $path: exit $?: $(cat "$WORK/viewer-$path.log")"
  grep -q "^wrinkle-viewer: 30 frames at 200x150" "$WORK/viewer-$path.log" ||
    fail "viewer, $path: no report: $(cat "$WORK/viewer-$path.log")"
done
stop_xvfb
echo PASS
