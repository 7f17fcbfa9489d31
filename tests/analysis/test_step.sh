#!/usr/bin/env bash
# scripts/repose_step.py against frames made with h5py whose displacement is a known damped ring,
# dx_i(t) = A_i (1 - exp(-g t) cos(w t)), spheres crossing the periodic boundary (so the image
# counts must be used), the frames' ids in another order than the state's, frozen spheres that do
# not move: the period 2 pi / w, the first peak's time and height against the closed forms
# t_p = (pi - atan(g / w)) / w and 1 + exp(-g t_p) cos(atan(g / w)) (times the mean A), the
# settled displacement (the mean A) and the overshoot, and the top tenth's creep c t (drift c times
# the time between the centres of the first period after the trough and of the last period); a
# flowing run and a file without images are refused.
#   test_step.sh SCRIPT_DIR
source "$(dirname "$0")/lib.sh"
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py, numpy as np
tmp = sys.argv[1]
rng = np.random.default_rng(5)
n, frozen, lx = 60, 6, 10.0
w, g, creep = 2 * np.pi / 1.4, 0.05, 1e-3
gid = rng.permutation(n) + 7
x0 = np.column_stack([rng.uniform(9.0, 10.0, n), rng.uniform(0, 5, n), rng.uniform(0, 20, n)])
image0 = rng.integers(-2, 3, (n, 3)); image0[:, 2] = 0
flag = np.zeros(n, np.int64); flag[:frozen] = 1
amp = rng.uniform(0.5, 1.5, n) * 1e-3 * 3000  # large enough that many spheres cross x = 10
top = (flag == 0) & (x0[:, 2] >= np.quantile(x0[flag == 0, 2], 0.9))
amp[:frozen] = 0
amp[top] = 0  # the top tenth only creeps
t = np.arange(1, 601) * 0.01
def write(name, motion, images=True):
    d = motion(t)  # (frames, n)
    xu = x0[:, 0] + image0[:, 0] * lx + d
    img = np.floor(xu / lx).astype(np.int64)
    pos = np.repeat(x0[None], len(t), axis=0); pos[:, :, 0] = xu - img * lx
    perm = rng.permutation(n)  # the frames list the spheres in another order
    with h5py.File(f"{tmp}/{name}.h5", "w") as f:
        a = f.create_group("particles/all")
        a["position/value"], a["position/time"] = pos[:, perm], t
        if images:
            im = np.zeros((len(t), n, 3), np.int64); im[:, :, 0] = img
            a["image/value"] = im[:, perm]
        a["box/edges"], a["id"] = np.array([lx, 5.0, 0.0]), gid[perm]
        f["particles/final/frozen"] = flag[perm]
ring = lambda t: amp[None] * (1 - np.exp(-g * t[:, None]) * np.cos(w * t[:, None])) + creep * t[:, None] * top[None]
write("ring", ring)
write("flow", lambda t: 0.5 * t[:, None] * (flag == 0)[None])
write("bare", ring, images=False)
with h5py.File(f"{tmp}/state.h5", "w") as f:
    s = f.create_group("engine")
    s["gid"], s["x"], s["image"] = gid, x0, image0
np.save(f"{tmp}/truth.npy", np.array([w, g, amp[flag == 0].mean(), creep]))
PY
out=$(/usr/bin/python3 "$scripts/repose_step.py" "$tmp/ring.h5" --state "$tmp/state.h5")
echo "$out"
/usr/bin/python3 - "$out" "$tmp" <<'PY'
import sys, numpy as np
out, tmp = sys.argv[1:]
w, g, a, creep = np.load(f"{tmp}/truth.npy")
period, t_peak, peak, settled, overshoot, cycles, top_settled, drift = map(float, out.splitlines()[1].split()[1:])
T = 2 * np.pi / w
tp = (np.pi - np.arctan(g / w)) / w
peak_true = 1 + np.exp(-g * tp) * np.cos(np.arctan(g / w))
assert abs(period / T - 1) < 0.01, period
assert abs(t_peak - tp) <= 0.01, (t_peak, tp)
assert abs(peak / (a * peak_true) - 1) < 1e-3, (peak, a * peak_true)
assert abs(settled / a - 1) < 0.01, (settled, a)
assert abs(overshoot / peak_true - 1) < 0.01, (overshoot, peak_true)
assert cycles == int((6.0 - (tp + T / 2)) // period), cycles  # from the first trough, about tp + T / 2
t_trough = (2 * np.pi - np.arctan(g / w)) / w
drift_true = creep * ((6.0 - T / 2) - (t_trough + T / 2))
assert abs(drift / drift_true - 1) < 0.03, (drift, drift_true)
assert abs(top_settled / (creep * (t_trough + cycles * T / 2)) - 1) < 0.03, top_settled
PY
refused "does not ring" repose_step.py "$tmp/flow.h5" --state "$tmp/state.h5"
refused "no particle frames with images" repose_step.py "$tmp/bare.h5" --state "$tmp/state.h5"
echo "step ok"
