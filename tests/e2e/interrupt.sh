#!/usr/bin/env bash
# Files are never half-written or lost (issue 13, section 3): each writing command is stopped by
# SIGINT and by SIGKILL at several points of its run. Whenever the signal lands, the output is the
# old file byte for byte or the complete new one (the bytes of an uninterrupted run), and no
# temporary stays: SIGINT's handler removes it, and after SIGKILL the next run that writes into
# the folder does. SIGINT during bench or golden writes the report of the finished cases and exits
# 130, found by waiting for the progress line of a finished case (not by timing). The delays only
# spread the signals over the run; no check depends on where they land.
# Usage: interrupt.sh WRINKLE ASSETS
set -u
assets=$2
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib.sh"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
set -m  # background jobs take SIGINT as a terminal's Ctrl-C would (not ignored)
ntt=$assets/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf
check() {  # check WHAT CONDITION...
  local what=$1; shift
  if "$@"; then printf 'ok   %s\n' "$what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}
# spawn ARGS...: the binary itself in the background ($! is its pid, not a subshell's).
spawn() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@" & }
strays() { find "$work" -name '*wrinkle-tmp-*' | wc -l; }
old_or_new() {  # old_or_new FILE REFERENCE: FILE is the old sentinel or the reference
  cmp -s "$1" "$work/old" || cmp -s "$1" "$2"
}
printf 'the old output, not an image\n' >"$work/old"

# interrupt NAME SIGNAL DELAY OUTPUT REFERENCE ARGS...: the old OUTPUT in place, the command
# signalled after DELAY seconds; checks exit status, the output and the temporaries.
interrupt() {
  local name=$1 sig=$2 delay=$3 out=$4 ref=$5; shift 5
  cp "$work/old" "$out"
  spawn "$@" >/dev/null 2>"$work/err"
  local pid=$!
  sleep "$delay"
  kill -s "$sig" "$pid" 2>/dev/null
  wait "$pid"
  local rc=$?
  local expect=$([ "$sig" = INT ] && echo 130 || echo 137)
  check "$name $sig at ${delay}s: exit 0 or $expect (rc $rc: $(head -c 300 "$work/err"))" \
    test "$rc" -eq 0 -o "$rc" -eq "$expect"
  check "$name $sig at ${delay}s: the old file or the whole new one" old_or_new "$out" "$ref"
  if [ "$sig" = INT ]; then
    check "$name $sig at ${delay}s: no temporary left ($(find "$work" -name '*wrinkle-tmp-*'))" test "$(strays)" -eq 0
  fi
}

# after_kill NAME: a run that writes into the folder removes what SIGKILL left.
after_kill() {
  wrinkle render --quiet --size 8x8 --method flat --out "$work/cleanup.png" 2>/dev/null
  rm -f "$work/cleanup.png"
  check "$1: the next run removed SIGKILL's temporaries ($(find "$work" -name '*wrinkle-tmp-*'))" test "$(strays)" -eq 0
}

render_args=(render --quiet --size 1536x1536 --normals-out "$work/n.exr")
wrinkle "${render_args[@]}" --out "$work/ref.png" || { echo "FAIL reference render"; exit 1; }
cp "$work/n.exr" "$work/ref.exr"
for sig in INT KILL; do
  for delay in 0.2 0.6 1.0 1.5 2.5; do
    interrupt render $sig $delay "$work/a.png" "$work/ref.png" "${render_args[@]}" --out "$work/a.png"
    rm -f "$work/n.exr"
  done
done
after_kill render

bake_args=(bake --quiet --height bumps --size 4096)
wrinkle "${bake_args[@]}" --out "$work/bref.png" || { echo "FAIL reference bake"; exit 1; }
for sig in INT KILL; do
  for delay in 0.1 0.4 0.8 1.5; do
    interrupt bake $sig $delay "$work/b.png" "$work/bref.png" "${bake_args[@]}" --out "$work/b.png"
  done
done
after_kill bake

wrinkle tangents --quiet "$ntt" "$work/tref.glb" || { echo "FAIL reference tangents"; exit 1; }
for sig in INT KILL; do
  for delay in 0.02 0.1 0.3; do
    interrupt tangents $sig $delay "$work/t.glb" "$work/tref.glb" tangents --quiet "$ntt" "$work/t.glb"
  done
done
after_kill tangents

# golden --bless: SIGINT once the first case has passed; the JUnit report holds the finished
# cases, and no golden is written (all or none). Then SIGKILL at the same point: the old goldens
# stay too, and the next bless into that folder removes the temporaries SIGKILL left.
cat >"$work/m.json" <<'EOF'
{"cases": [
  {"name": "c1", "render": {"size": "256x256", "method": "flat"}, "golden": "g/c1.png"},
  {"name": "c2", "render": {"size": "1024x1024", "method": "displaced", "displaced-segments": 1024}, "golden": "g/c2.png"},
  {"name": "c3", "render": {"size": "1024x1024", "method": "displaced", "displaced-segments": 1024}, "golden": "g/c3.png"},
  {"name": "c4", "render": {"size": "1024x1024", "method": "displaced", "displaced-segments": 1024}, "golden": "g/c4.png"}
]}
EOF
mkdir -p "$work/g"
for c in c1 c2 c3 c4; do cp "$work/old" "$work/g/$c.png"; done
old_goldens() {  # old_goldens CASES...: each golden is still the old file
  local c
  for c in "$@"; do cmp -s "$work/g/$c.png" "$work/old" || return 1; done
}
is_png() { [ "$(head -c 4 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e47 ]; }
bless_until_c1() {  # bless_until_c1 SIGNAL: the bless signalled once case c1 has passed; sets rc
  spawn golden "$work/m.json" --bless --junit "$work/junit.xml" >"$work/gout" 2>"$work/gerr"
  local pid=$!
  for _ in $(seq 600); do grep -q '^pass c1' "$work/gout" && break; sleep 0.1; done
  kill -s "$1" "$pid"; wait "$pid"; rc=$?
}
bless_until_c1 INT
check "golden SIGINT: exit 130 (rc $rc: $(cat "$work/gerr"))" test "$rc" -eq 130
cases=$(grep -c '<testcase' "$work/junit.xml" 2>/dev/null || echo 0)
check "golden SIGINT: the JUnit report holds the finished cases, 1 to 3 of 4 ($cases)" test "$cases" -ge 1 -a "$cases" -le 3
check "golden SIGINT: says so" grep -q 'interrupted after [123] of 4 cases.*no golden was written' "$work/gerr"
check "golden --bless SIGINT: every old golden intact, c1's too" old_goldens c1 c2 c3 c4
check "golden SIGINT: no temporary left" test "$(strays)" -eq 0
bless_until_c1 KILL
check "golden --bless SIGKILL: exit 137 (rc $rc)" test "$rc" -eq 137
check "golden --bless SIGKILL: every old golden intact" old_goldens c1 c2 c3 c4
wrinkle golden "$work/m.json" --bless --cases c1 >/dev/null 2>"$work/gerr"
check "golden --bless --cases c1 after SIGKILL: passes (rc $?: $(cat "$work/gerr"))" test -z "$(cat "$work/gerr")"
check "golden --bless --cases c1: writes c1's golden" is_png "$work/g/c1.png"
check "golden --bless --cases c1: leaves the others" old_goldens c2 c3 c4
check "golden --bless after SIGKILL: the temporaries it left are gone ($(find "$work" -name '*wrinkle-tmp-*'))" test "$(strays)" -eq 0
# A bless with a case that fails (a scene that does not load) writes none, not even c1's.
cp "$work/old" "$work/g/c1.png"
cp "$here/../data/gltf-bad/not_json.gltf" "$work/g/bad.gltf"
cat >"$work/m2.json" <<'EOF'
{"cases": [
  {"name": "c1", "render": {"size": "64x64", "method": "flat"}, "golden": "g/c1.png"},
  {"name": "c5", "render": {"size": "64x64", "scene": "g/bad.gltf"}, "golden": "g/c5.png"}
]}
EOF
wrinkle golden "$work/m2.json" --bless >/dev/null 2>"$work/gerr"
rc=$?
check "golden --bless, a case fails: exit 1 (rc $rc)" test "$rc" -eq 1
check "golden --bless, a case fails: says no golden was written ($(cat "$work/gerr"))" grep -q '1 case failed; no golden was written' "$work/gerr"
check "golden --bless, a case fails: c1's old golden intact, no c5" bash -c "cmp -s '$work/g/c1.png' '$work/old' && test ! -e '$work/g/c5.png'"
check "golden --bless, a case fails: no temporary left" test "$(strays)" -eq 0

# bench: SIGINT once the second scene has started; the report holds the first scene's cases. 40
# frames a case make the plane's cases last about a second, ten times the poll: with 2 frames an
# idle machine finished them before the signal came (the plane's rows were then rightly kept).
spawn bench --methods flat,normal-map --shapes sphere,plane --heights bumps --sizes 128x128 --precisions fp32 \
  --frames 40 --warmup 1 --out-dir "$work/bench" >"$work/bout" 2>"$work/berr"
pid=$!
for _ in $(seq 1200); do grep -q 'references, plane' "$work/berr" && break; sleep 0.05; done
kill -INT "$pid"; wait "$pid"; rc=$?
check "bench SIGINT: exit 130 (rc $rc: $(tail -c 300 "$work/berr"))" test "$rc" -eq 130
check "bench SIGINT: results.csv holds the sphere's cases" grep -q ',sphere,' "$work/bench/results.csv"
check "bench SIGINT: and not the unfinished plane's" bash -c "! grep -q ',plane,' '$work/bench/results.csv'"
check "bench SIGINT: report.html written" test -s "$work/bench/report.html"
check "bench SIGINT: no temporary left" test "$(strays)" -eq 0

echo "$failures failed"
[ "$failures" -eq 0 ]
