#!/usr/bin/env bash
# The playground's error numbers are the angle to the exact normal of f + phi n: for a height with
# a closed-form normal (playground/sines.glsl), the mean, p95 and max that `--once` prints for each
# method match the same statistics computed here, on the CPU, from the method's normals and the
# closed form, within the reference's own error (which is measured here too, against the closed
# form, and must stay under the bound the README and --help state). An orthographic camera looks
# straight down at the plane so that pixel (i, j) sees uv ((i + 0.5) / W, (j + 0.5) / H), also on
# the displaced plane (its vertices move along z only). No window, no display needed.
# Usage: playground_error.sh WRINKLE_PLAYGROUND
source "$(dirname "$0")/lib.sh"
PG=$1
# The reference's stated error bound, in degrees (README, `wrinkle-playground --help`).
REFERENCE_BOUND=5e-4

"$PG" "$HERE/playground/sines.glsl" --once --out "$WORK/sines.png" --normals-out "$WORK/normals" \
  --compare all --validation --size 96x96 --eye 0,0,3 --ortho 1 --timed-frames 1 \
  --deadline-ms 120000 >"$WORK/once.log" 2>&1 || fail "exit $?: $(cat "$WORK/once.log")"
cat "$WORK/once.log"
[ "$(grep -c '^error ' "$WORK/once.log")" -eq 8 ] || fail "not one error line per method of the ladder"

"$PYTHON_OIIO" - "$WORK/normals" "$WORK/once.log" "$REFERENCE_BOUND" <<'PY'
import math, re, sys
import numpy as np
import OpenImageIO as oiio

folder, log, bound = sys.argv[1], sys.argv[2], float(sys.argv[3])


def read(path):
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise SystemExit(f'{path}: {oiio.geterror()}')
    pixels = inp.read_image(oiio.FLOAT)
    inp.close()
    return np.asarray(pixels, dtype=np.float64)


def closed_form(w, h):
    # phi = A (sin 2 pi f u + 0.5 sin 2 pi g v) on the plane x = 2 (u - 0.5), y = 2 (0.5 - v):
    # f_u = (2, 0, 0), f_v = (0, -2, 0), n = z, so N = normalize(-phi_u / 2, phi_v / 2, 1); the
    # camera's eye space is world space turned by nothing.
    A, f, g = 0.01, 4.0, 3.0
    u, v = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    phi_u = A * 2 * math.pi * f * np.cos(2 * math.pi * f * u)
    phi_v = A * 0.5 * 2 * math.pi * g * np.cos(2 * math.pi * g * v)
    n = np.stack([-phi_u / 2, phi_v / 2, np.ones_like(u)], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def angles(normals, exact):
    if not (normals[..., 3] >= 0.5).all():
        raise SystemExit('a pixel is not covered: the view is not the plane')
    a = normals[..., :3] / np.linalg.norm(normals[..., :3], axis=-1, keepdims=True)
    return np.degrees(np.arccos(np.clip((a * exact).sum(-1), -1, 1))).ravel()


def stats(x):  # the playground's definitions (image/normal_error.h)
    x = np.sort(x)
    return x.mean(), x[len(x) * 95 // 100], x[-1]


failed = False
for line in open(log):
    m = re.match(r'error (\S+): mean (\S+) p95 (\S+) max (\S+) deg', line)
    if not m:
        continue
    name, printed = m.group(1), [float(x) for x in m.group(2, 3, 4)]
    normals = read(f'{folder}/{name}.exr')
    exact = closed_form(normals.shape[1], normals.shape[0])
    reference_error = angles(read(f'{folder}/{name}-reference.exr'), exact).max()
    ours = stats(angles(normals, exact))
    # Per pixel the printed angle (to the reference) and ours (to the closed form) differ by at
    # most the reference's error there, so each statistic does too; 1e-6: the printed digits.
    allowed = reference_error + 1e-6
    worst = max(abs(p - q) for p, q in zip(printed, ours))
    print(f'{name}: printed mean/p95/max {printed}, from the closed form '
          f'{[round(x, 6) for x in ours]}; differ by {worst:.2e} <= {allowed:.2e}; reference '
          f'error {reference_error:.2e} deg (bound {bound})')
    if reference_error > bound:
        print(f'FAIL: {name}: the reference is off the closed form by {reference_error} deg')
        failed = True
    if worst > allowed:
        print(f'FAIL: {name}: the printed numbers are not the angle to the exact normal')
        failed = True
sys.exit(1 if failed else 0)
PY
echo PASS
