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
# Columns by name, so the test follows the header rather than positions.
col() { head -1 "$out/results.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
c_method=$(col method) c_precision=$(col precision) c_gpu=$(col gpu_ms) c_aov=$(col gpu_ms_with_aov)
c_err=$(col normal_err_mean_deg)
[ -n "$c_method" ] && [ -n "$c_precision" ] && [ -n "$c_gpu" ] && [ -n "$c_aov" ] && [ -n "$c_err" ]
for p in fp32 fp16; do
  for m in flat blinn-analytic blinn-height normal-map normal-map-cotangent surface-gradient displaced; do
    row=$(awk -F, -v m="$m" -v p="$p" -v cm="$c_method" -v cp="$c_precision" \
      'NR > 1 && $cm == m && $cp == p { print; exit }' "$out/results.csv")
    [ -n "$row" ] || { echo "no row for $m $p" >&2; exit 1; }
    for c in "$c_gpu" "$c_aov" "$c_err"; do
      v=$(echo "$row" | cut -d, -f"$c")
      [[ $v =~ $num ]] || { echo "$m $p: column $c '$v' is not a number" >&2; exit 1; }
    done
  done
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
# Every case has its image and heat map (the quick sweep is one scene), and the results table fits
# a 1300 px wide window: a copy of the page records the table's right edge after layout.
cases=$(( $(wc -l < "$out/results.csv") - 1 ))
pairs=$(grep -o "<div class='pair'>" "$out/report.html" | wc -l)
[ "$pairs" -eq "$cases" ] || { echo "report.html shows $pairs image pairs for $cases cases" >&2; exit 1; }
sed 's|</body>|<script>document.body.setAttribute("data-table-right", Math.ceil(document.querySelector("table").getBoundingClientRect().right))</script></body>|' \
  "$out/report.html" > "$out/measure.html"
right=$(timeout 60 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --window-size=1300,2000 --dump-dom "file://$out/measure.html" 2>/dev/null |
  grep -o 'data-table-right="[0-9]*"' | grep -o '[0-9]*')
[ -n "$right" ] || { echo "could not measure the table" >&2; exit 1; }
echo "results table: right edge at $right px in a 1300 px window"
[ "$right" -le 1300 ] || { echo "the results table is wider than a 1300 px window ($right px)" >&2; exit 1; }
