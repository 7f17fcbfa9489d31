#!/usr/bin/env bash
# `repose sweep` with sweep.tilt_rate (a continuous tilt from a pile at rest) on the small chute
# of test_sweep, from a pile that a hold at 5 deg brought to rest. Its truths:
# - the staged raise it generalises: a tilt whose gravity is updated once per window holds, in
#   window w, the ramp's angle at the window's mean force time; the staged raise whose stages are
#   those windows (two half-windows each, at those angles) runs the same trajectory, so their
#   thermo rows agree (to the round-off of the angles' sums; bit for bit while the pile is quiet);
# - the ramp itself: every thermo row's theta is theta0 + rate (t - t0);
# - the start angle: the rows either side of the last rise of KE/N past ke_start, recomputed
#   from the rows;
# - the figure of KE/N against the ramp's angle (`repose plot`);
# - resume: killed after a window and resumed, the tilt ends with the uninterrupted output;
# - refusals: with sweep.hold, a tilt_every that does not divide the window, a raise_from at
#   raise_max; each names the key and writes nothing.
#   test_sweep_tilt.sh REPOSE_BINARY
set -euo pipefail
repose=$1
here=$(dirname "$0")
source "$here/sweep_helpers.sh"
sed 's/^ke_stop = .*/ke_stop = 1e-4/' "$here/small_sweep.toml" > "$tmp/sweep.toml"
run pile.log --set sweep.hold=true --set sweep.theta_start=5 --set sweep.max_windows=40 --set output.file=\"$tmp/pile.h5\"
grep -q "^hold: done at 5.000 deg (stopped)" "$tmp/pile.log" || { echo "the pile did not come to rest"; tail -3 "$tmp/pile.log"; exit 1; }
from=(--set scene.kind=\"state\" --set scene.state_file=\"$tmp/pile.h5.checkpoint\")

# Once per window (0.8 time units, 1.6 deg) against the staged raise of its windows, to 19 deg.
run window.log "${from[@]}" --set sweep.raise_from=14 --set sweep.tilt_rate=2 --set sweep.tilt_every=8000 \
  --set sweep.raise_max=19 --set output.file=\"$tmp/window.h5\"
run staged.log "${from[@]}" --set sweep.raise_from=13.2001 --set sweep.raise_step=1.6 --set sweep.window=4000 \
  --set sweep.min_windows=2 --set sweep.max_windows=2 --set sweep.raise_max=19 --set output.file=\"$tmp/staged.h5\"
/usr/bin/python3 - "$tmp/window.h5" "$tmp/staged.h5" <<'PY'
import sys, h5py, numpy as np
w, s = (h5py.File(p, "r")["sweep"] for p in sys.argv[1:3])
assert len(w["theta"]) == 1 and w["stage_0"].attrs["tilt_rate"] == 2, w["theta"][()]
held = 14 + 2 * 1e-4 * (8000 * np.arange(3) + 8001 / 2)  # the ramp's angle at each window's mean force time
assert np.allclose(s["theta"][()], held, rtol=0, atol=1e-12), (s["theta"][()], held)
rows = lambda g, k: np.concatenate([g[f"stage_{i}/thermo/{k}"][()] for i in range(len(g["theta"]))])
n = 24  # the staged raise's three stages: three windows of 8 rows
assert len(rows(s, "step")) == n and np.array_equal(rows(w, "step")[:n], rows(s, "step")), (rows(w, "step"), rows(s, "step"))
for k in ("ke_trans", "ke_rot", "z_all", "vx"):
    a, b = rows(w, k)[:n], rows(s, k)
    assert np.allclose(a, b, rtol=1e-9, atol=0), (k, np.abs(a / b - 1).max())
print(f"tilt once per window: the staged raise's {n} rows, KE/N to {np.abs(rows(w, 'ke_trans')[:n] / rows(s, 'ke_trans') - 1).max():.1e}")
PY

# The ramp in steps of 100 (0.02 deg), killed after its second window and resumed.
tilt=(--set sweep.raise_from=14 --set sweep.tilt_rate=2 --set sweep.tilt_every=100)
run tilt.log "${from[@]}" "${tilt[@]}" --set output.file=\"$tmp/tilt.h5\"
grep -q "a continuous tilt at 2 deg per unit time (sweep.tilt_rate), the gravity updated every 100 steps (a staircase of 0.02 deg)" \
  "$tmp/tilt.log" && grep -q "gravity: g = 1 at theta = 14 deg" "$tmp/tilt.log" || { echo "tilt: settings not logged"; cat "$tmp/tilt.log"; exit 1; }
line=$(grep "^tilt: the flow started between" "$tmp/tilt.log") || { echo "tilt: no start line"; tail -5 "$tmp/tilt.log"; exit 1; }
/usr/bin/python3 - "$tmp/tilt.h5" "$line" <<'PY'
import sys, h5py, numpy as np
sw = h5py.File(sys.argv[1], "r")["sweep"]
st = sw["stage_0"]
step, ke, theta = (st["thermo/" + k][()] for k in ("step", "ke_trans", "theta"))
step0 = step[0] - 1000  # thermo every 1000 steps from the tilt's first step
assert np.allclose(theta, 14 + 2 * 1e-4 * (step - step0), rtol=0, atol=1e-12), theta
assert list(sw["outcome"][()]) == [2] and ke[-1] > 1e-2, (sw["outcome"][()], ke[-1])
r = len(ke) - 1
while r > 0 and ke[r - 1] > 1e-2: r -= 1
lo, hi = theta[r - 1], theta[r]
assert (sw.attrs["theta_m_lo"], sw.attrs["theta_m_hi"]) == (lo, hi), (sw.attrs["theta_m_lo"], sw.attrs["theta_m_hi"], lo, hi)
assert f"between {lo:.3f} and {hi:.3f} deg, {(hi - 14) / 2:.3f} time units after the tilt began at 14.000 deg" in sys.argv[2], sys.argv[2]
assert 14 < lo < hi < 30
print(f"tilt: started between {lo:.3f} and {hi:.3f} deg, rows on the ramp")
PY
"$repose" plot "$tmp/tilt.h5" --out "$tmp/plots" > "$tmp/plot.log" 2>&1 || { cat "$tmp/plot.log"; exit 1; }
[[ -s $tmp/plots/tilt_tilt.png && -s $tmp/plots/tilt_tilt.pdf ]] || { echo "no tilt figure"; ls "$tmp/plots"; exit 1; }
killed_and_resumed "$tmp/tilt.h5" "raising to theta_m; stage 0 at theta 14.000 (a continuous tilt), now at theta" "tilt resumed" "${from[@]}" "${tilt[@]}"

refused tilt_rate --set sweep.hold=true --set sweep.tilt_rate=1
refused tilt_every --set sweep.tilt_rate=1 --set sweep.tilt_every=3000
refused raise_from "${from[@]}" --set sweep.tilt_rate=1 --set sweep.raise_from=30
echo "test_sweep_tilt: passed"
