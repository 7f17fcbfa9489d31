#!/usr/bin/env bash
# scripts/repose_compare.py against two outputs made with h5py with known answers: N from the
# frozen flags, the area from the box, KE/N's mean and relative fluctuation (a sinusoid of
# amplitude 0.02 on 0.2 after a start-up transient that --after skips), z's period (0.75 tau) and
# band amplitude (0.5 and 0.1), tau_c of an exponential C_z(t) (0.3 and 0.9 tau); the table file
# and the figure are written; --until ends the window (z's amplitude of the first 10 tau where it
# changes after); --tile's per-tile coordination of the final frame against a brute-force O(N^2)
# count on random spheres (two radii, a periodic plane); a file without the analysis stage is refused.
#   test_compare.sh SCRIPT_DIR
source "$(dirname "$0")/lib.sh"
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py, numpy as np
tmp = sys.argv[1]
t = np.arange(0.0, 30.0, 0.01)
lag = np.concatenate([[0.0], np.geomspace(0.01, 10.0, 40)])
for name, n, lx, ly, amp, tau in (("small", 2000, 10.0, 5.0, 0.5, 0.3), ("large", 160000, 100.0, 40.0, 0.1, 0.9)):
    with h5py.File(f"{tmp}/{name}.h5", "w") as f:
        f["thermo/time"] = t
        f["thermo/ke_trans"] = np.where(t < 1.0, 1.0, 0.2 + 0.02 * np.sin(2 * np.pi * t / 0.75))
        f["thermo/z_all"] = 3.0 + np.where(t < 12.0, amp, 3 * amp) * np.sin(2 * np.pi * t / 0.75 + 1.0)
        f["particles/final/frozen"] = np.concatenate([np.zeros(n, np.int8), np.ones(n // 40, np.int8)])
        f["particles/all/box/edges"] = np.array([lx, ly, 0.0])
        f["analysis/vacf/lag_time"], f["analysis/vacf/z"] = lag, 0.04 * np.exp(-lag / tau)
rng = np.random.default_rng(5)
n_all = 2000 + 2000 // 40
pos = np.c_[rng.uniform(0, 10.0, n_all), rng.uniform(0, 5.0, n_all), rng.uniform(0, 20.0, n_all)]
radius = np.where(rng.random(n_all) < 0.5, 0.5, 0.6)
with h5py.File(f"{tmp}/small.h5", "a") as f:
    f["particles/final/position"], f["particles/final/radius"] = pos, radius
frozen = np.concatenate([np.zeros(2000, bool), np.ones(n_all - 2000, bool)])
d = pos[:, None, :] - pos[None, :, :]
d[..., 0] -= 10.0 * np.round(d[..., 0] / 10.0)
d[..., 1] -= 5.0 * np.round(d[..., 1] / 5.0)
touch = (np.einsum("ijk,ijk->ij", d, d) < (radius[:, None] + radius[None, :]) ** 2) & ~np.eye(n_all, dtype=bool)
z = touch.sum(1)
tiles = [z[~frozen & (pos[:, 0] // 5 == a) & (pos[:, 1] // 2.5 == b)].mean() for a in range(2) for b in range(2)]
open(f"{tmp}/tiles.txt", "w").write(" ".join(f"{v:.3f}" for v in (np.mean(tiles), np.std(tiles), min(tiles), max(tiles))))
with h5py.File(f"{tmp}/bare.h5", "w") as f:
    f["thermo/time"] = t
PY
out=$(/usr/bin/python3 "$scripts/repose_compare.py" "$tmp/small.h5" "$tmp/large.h5" --after 2 --until 11.0 --out "$tmp/fig" --stem cmp)
echo "$out"
/usr/bin/python3 - "$out" <<'PY'
import sys
rows = [l.split() for l in sys.argv[1].splitlines()[1:]]
for row, n, area, amp, tau in zip(rows, (2000, 160000), (50.0, 4000.0), (0.5, 0.1), (0.3, 0.9)):
    _, N, A, ke, ke_rms, z, T, Az, tc = row
    assert int(N) == n and abs(float(A) - area) < 1e-9, row
    assert abs(float(ke) - 0.2) < 1e-3 and abs(float(ke_rms) / (0.1 / 2 ** 0.5) - 1) < 0.02, row
    assert abs(float(z) - 3.0) < 1e-3 and abs(float(T) / 0.75 - 1) < 5e-3, row
    assert abs(float(Az) / amp - 1) < 0.02, row
    assert abs(float(tc) / tau - 1) < 0.05, row
PY
tile_row=$(/usr/bin/python3 "$scripts/repose_compare.py" "$tmp/small.h5" --after 2 --tile 5 2.5 --out "$tmp/fig" --stem tiles | tail -n 1)
echo "$tile_row"
[[ "$(echo "$tile_row" | awk '{print $2, $3, $4, $5, $6}')" == "4 $(cat "$tmp/tiles.txt")" ]] || { echo "tiles: expected 4 $(cat "$tmp/tiles.txt")"; exit 1; }
for f in cmp.txt cmp.png cmp.pdf; do [[ -s $tmp/fig/$f ]] || { echo "no $f"; exit 1; }; done
refused "has no particles/final/frozen" repose_compare.py "$tmp/bare.h5" --out "$tmp/fig"
echo "compare ok"
