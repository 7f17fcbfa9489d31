#!/usr/bin/env bash
# `repose sweep` with sweep.lower_rate (a continuous lowering from a flow) on the small chute of
# test_sweep. Its truths:
# - the staged lowering it generalises: a lowering whose gravity is updated once per window holds,
#   in window w, the ramp's angle at the window's mean force time; the staged lowering whose stages
#   are those windows (two half-windows each, at those angles) runs the same trajectory. With
#   dt = 2^-13 and a rate of 0.5 deg per unit time every angle of both is exact in binary, so their
#   thermo rows agree bit for bit until the staged lowering stops, in the same window;
# - the ramp itself: every thermo row's theta is theta_start - rate (t - t0);
# - theta_r: the rows either side of KE/N's last fall below ke_stop, recomputed from the rows; the
#   raise (here a continuous tilt too) starts from the pile at rest where the lowering left it;
# - the figure of KE/N against the ramps' angles (`repose plot`);
# - resume: killed mid-lowering and resumed, the sweep ends with the uninterrupted output;
# - refusals: with sweep.hold, with sweep.raise_from, with bisections; each names the key and
#   writes nothing.
#   test_sweep_lower.sh REPOSE_BINARY
set -euo pipefail
repose=$1
here=$(dirname "$0")
source "$here/sweep_helpers.sh"
cp "$here/small_sweep.toml" "$tmp/sweep.toml"

# From 16 deg, once per window (8000 steps = 0.9765625 time units, 0.48828125 deg) against the
# staged lowering of its windows; no raise (raise_max below the first raise stage).
# Without the analysis (it does not touch the trajectory): the windows then hold only their KE/N.
exact=(--set run.dt=0.0001220703125 --set sweep.bisections=0 --set sweep.raise_max=6 --set analysis.enabled=false)
run window.log "${exact[@]}" --set sweep.theta_start=16 --set sweep.lower_rate=0.5 --set sweep.tilt_every=8000 --set output.file=\"$tmp/window.h5\"
run staged.log "${exact[@]}" --set sweep.theta_start=15.755828857421875 --set sweep.step=0.48828125 --set sweep.window=4000 \
  --set sweep.min_windows=2 --set sweep.max_windows=2 --set sweep.steady_tolerance=1e-9 --set output.file=\"$tmp/staged.h5\"
/usr/bin/python3 - "$tmp/window.h5" "$tmp/staged.h5" <<'PY'
import sys, h5py, numpy as np
w, s = (h5py.File(p, "r")["sweep"] for p in sys.argv[1:3])
n_st = len(s["theta"])
held = 16 - 0.5 * 2.0**-13 * (8000 * np.arange(n_st) + 8001 / 2)  # the ramp's angle at each window's mean force time
assert np.array_equal(s["theta"][()], held), (s["theta"][()], held)
assert list(s["outcome"][()]) == [3] * (n_st - 1) + [1] and list(w["outcome"][()]) == [1], (s["outcome"][()], w["outcome"][()])
assert w["stage_0"].attrs["tilt_rate"] == -0.5 and "analysis" not in w["stage_0"]
means = [w[f"stage_0/windows/w_{i}"].attrs["ke_mean"] for i in range(len(w["stage_0/windows"]))]
ke = w["stage_0/thermo/ke_trans"][()]
assert np.allclose(means, ke.reshape(-1, 8).mean(axis=1), rtol=1e-12), "a window's ke_mean is not the mean of its rows"
rows = lambda g, k: np.concatenate([g[f"stage_{i}/thermo/{k}"][()] for i in range(len(g["theta"]))])
n = len(rows(s, "step"))
m = len(rows(w, "step"))
assert m == 8 * n_st and n in (m, m - 4), (n, m, n_st)  # stopped in the same window (or its first half)
assert np.array_equal(rows(w, "step")[:n], rows(s, "step"))
for k in ("ke_trans", "ke_rot", "z_all", "vx"):
    assert np.array_equal(rows(w, k)[:n], rows(s, k)), (k, np.abs(rows(w, k)[:n] / rows(s, k) - 1).max())
print(f"lowering once per window: the staged lowering's {n} rows bit for bit, both stopped in window {n_st - 1}")
PY

# From 16 deg in steps of 100 (0.005 deg), the raise a continuous tilt; killed mid-lowering and resumed.
ramps=(--set sweep.theta_start=16 --set sweep.bisections=0 --set sweep.lower_rate=0.5 --set sweep.tilt_every=100 --set sweep.tilt_rate=8 --set sweep.raise_max=40)
run ramp.log "${ramps[@]}" --set output.file=\"$tmp/ramp.h5\"
grep -q "theta lowered continuously from 16 towards 6 deg at 0.5 deg per unit time (sweep.lower_rate), the gravity updated every 100 steps" \
  "$tmp/ramp.log" && grep -q "gravity: g = 1 at theta = 16 deg" "$tmp/ramp.log" || { echo "lowering: settings not logged"; cat "$tmp/ramp.log"; exit 1; }
line=$(grep "^lowering: the flow stopped between" "$tmp/ramp.log") || { echo "lowering: no stop line"; tail -5 "$tmp/ramp.log"; exit 1; }
"$repose" sweep "$tmp/sweep.toml" "${ramps[@]}" --set output.file=\"$tmp/ramp.h5\" --status > "$tmp/done.status" 2>&1
/usr/bin/python3 - "$tmp/ramp.h5" "$line" "$tmp/done.status" <<'PY'
import sys, h5py, numpy as np
sw = h5py.File(sys.argv[1], "r")["sweep"]
low, tilt = sw["stage_0"], sw["stage_1"]
assert len(sw["theta"]) == 2 and list(sw["outcome"][()]) == [1, 2], sw["outcome"][()]
step, ke, theta = (low["thermo/" + k][()] for k in ("step", "ke_trans", "theta"))
step0 = step[0] - 1000  # thermo every 1000 steps from the lowering's first step
assert np.allclose(theta, 16 - 0.5 * 1e-4 * (step - step0), rtol=0, atol=1e-12), theta
assert ke[-1] < 5e-5 < ke[0], (ke[0], ke[-1])
r = len(ke) - 1
while r > 0 and ke[r - 1] < 5e-5: r -= 1
lo, hi = theta[r], theta[r - 1]
assert (sw.attrs["theta_r_lo"], sw.attrs["theta_r_hi"]) == (lo, hi), (sw.attrs["theta_r_lo"], sw.attrs["theta_r_hi"], lo, hi)
rest = 16 - 0.5 * 1e-4 * (step[-1] - step0)  # where the lowering's last window left the pile
assert f"between {lo:.3f} and {hi:.3f} deg, {(16 - lo) / 0.5:.3f} time units after the lowering began at 16.000 deg; at rest at {rest:.3f}" in sys.argv[2], sys.argv[2]
assert abs(tilt.attrs["theta"] - rest) < 1e-9 and tilt["thermo/theta"][0] > rest, (tilt.attrs["theta"], rest)
assert tilt["thermo/step"][0] == step[-1] + 1000, "the tilt does not continue the pile the lowering left"
assert any(l.startswith(f"pile at rest at theta {rest:.3f} deg") for l in open(sys.argv[3])), open(sys.argv[3]).read()
assert 6 < lo < hi < 16 and sw.attrs["theta_m_lo"] > lo, (lo, hi, sw.attrs["theta_m_lo"])
print(f"lowering: stopped between {lo:.3f} and {hi:.3f} deg, at rest at {rest:.3f}; "
      f"the tilt from there started in ({sw.attrs['theta_m_lo']:.3f}, {sw.attrs['theta_m_hi']:.3f}]")
PY
"$repose" plot "$tmp/ramp.h5" --out "$tmp/plots" > "$tmp/plot.log" 2>&1 || { cat "$tmp/plot.log"; exit 1; }
[[ -s $tmp/plots/ramp_tilt.png && -s $tmp/plots/ramp_tilt.pdf ]] || { echo "no ramp figure"; ls "$tmp/plots"; exit 1; }
killed_and_resumed "$tmp/ramp.h5" "^now: lowering; stage 0 at theta 16.000 (a continuous lowering), now at theta" "lowering resumed" "${ramps[@]}"

refused lower_rate --set sweep.hold=true --set sweep.lower_rate=1 --set sweep.bisections=0
refused lower_rate --set sweep.raise_from=5 --set sweep.lower_rate=1 --set sweep.bisections=0
refused bisections --set sweep.lower_rate=1
echo "test_sweep_lower: passed"
