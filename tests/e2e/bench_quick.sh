#!/usr/bin/env bash
# wrinkle bench --quick as CI runs it: every method gets a numeric time and normal error in
# results.csv, and report.html renders (headless Chromium screenshot, not blank).
set -eu
wrinkle_bin=$1
wrinkle() { LD_PRELOAD="${WRINKLE_TEST_PRELOAD:-}" "$wrinkle_bin" "$@"; }
if ! command -v chromium >/dev/null 2>&1; then
  echo "bench_quick: chromium is not installed; run tools/setup-debian12.sh" >&2
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
start=$(date +%s)
wrinkle bench --quick --out-dir "$tmp/out"
echo "bench --quick took $(( $(date +%s) - start )) s"
out=$tmp/out
[ "$(ls "$out" | sort | tr '\n' ' ')" = "chart-sphere-bumps-256x256.svg report.html results.csv results.json " ]
cat "$out/results.csv"
num='^-?[0-9]+(\.[0-9]+)?$'
for m in flat blinn-analytic blinn-height normal-map normal-map-cotangent surface-gradient displaced; do
  row=$(awk -F, -v m="$m" 'NR > 1 && $1 == m { print; exit }' "$out/results.csv")
  [ -n "$row" ] || { echo "no row for $m" >&2; exit 1; }
  gpu=$(echo "$row" | cut -d, -f7)
  err=$(echo "$row" | cut -d, -f10)
  [[ $gpu =~ $num ]] || { echo "$m: time '$gpu' is not a number" >&2; exit 1; }
  [[ $err =~ $num ]] || { echo "$m: normal error '$err' is not a number" >&2; exit 1; }
done
grep -q '<svg' "$out/report.html"
grep -q 'data:image/png;base64,' "$out/report.html"
profile=$(mktemp -d -p "$tmp")
timeout 60 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --screenshot="$tmp/report.png" --window-size=1400,2000 \
  "file://$out/report.html" 2>"$tmp/chromium.log" || { cat "$tmp/chromium.log" >&2; exit 1; }
[ -s "$tmp/report.png" ] || { echo "no screenshot" >&2; exit 1; }
stats=$(oiiotool --stats "$tmp/report.png")
echo "$stats" | grep -E "Stats (Min|Max|Avg|StdDev)"
# Not blank: some channel varies.
echo "$stats" | awk '/Stats StdDev/ { for (i = 3; i <= NF; ++i) if ($i + 0 > 0.01) ok = 1 } END { exit !ok }'
if [ -n "${WRINKLE_BENCH_SCREENSHOT:-}" ]; then cp "$tmp/report.png" "$WRINKLE_BENCH_SCREENSHOT"; fi
