#!/usr/bin/env bash
# scripts/repose_ramp_balance.py against ramps made with h5py whose centre-of-mass velocity obeys
# a known depth-averaged model: dvx/dt = g (sin theta - mu(vx) cos theta), mu(vx) = 0.33 + 0.06 vx,
# g = 0.8, theta lowered from 20.1 deg at 0.05 and at 0.01 deg per time unit, integrated with
# fine RK4 steps and sampled every 0.1 time units until vx falls below 0.02. Truths:
# - the basal friction from the rows is mu(vx) at every row (to 2e-5: the centred line fit's
#   slope error), for both rates, and the two rates agree bin by bin (quasi-steady by construction);
# - a third ramp whose friction is 0.01 higher at every speed is told apart: its difference from
#   the first is -0.01 in every shared bin, at many times its error;
# - with independent noise of 1e-4 on every vx, the bins' means lie within 4 of their standard
#   errors of the exact friction;
# - --steady: a hold whose profiles give vx = sum phi u / sum phi = V, at the model's steady angle
#   for V (tan theta = mu(V)), lies on the ramps' friction (within the bin's spread, 0.0015); a hold
#   at 0.5 deg more lies tan(theta + 0.5) - tan(theta) above it;
# - the report and figure are written; a file whose vx is not recorded (NaN), one without a ramp
#   stage, a --steady file without profiles and a window that is not positive are refused with a
#   message, writing nothing.
#   test_ramp_balance.sh SCRIPT_DIR
source "$(dirname "$0")/lib.sh"
/usr/bin/python3 - "$tmp" "$scripts" <<'PY'
import sys, h5py, numpy as np
tmp, scripts = sys.argv[1], sys.argv[2]
sys.path.insert(0, scripts)
import repose_ramp_balance as rb

g = 0.8
def ramp(rate, shift=0.0, dt=1e-3, every=100):
    theta0 = 20.1
    mu = lambda u: 0.33 + shift + 0.06 * u
    f = lambda t, u: g * (np.sin(np.radians(theta0 - rate * t)) - mu(u) * np.cos(np.radians(theta0 - rate * t)))
    u, t, rows = (np.tan(np.radians(theta0)) - 0.33 - shift) / 0.06, 0.0, []
    k = 0
    while u > 0.02:
        if k % every == 0:
            rows.append((t, theta0 - rate * t, u))
        k1 = f(t, u); k2 = f(t + dt / 2, u + dt / 2 * k1); k3 = f(t + dt / 2, u + dt / 2 * k2); k4 = f(t + dt, u + dt * k3)
        u += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += dt
        k += 1
    return np.array(rows)

def write(path, rows, rate, vx=None, tilt=True):
    with h5py.File(path, "w") as f:
        f.attrs["config"] = f"[gravity]\ng = {g}\ntheta = 20.1\n"
        st = f.create_group("sweep/stage_0")
        if tilt:
            st.attrs["tilt_rate"] = -rate
        for k, col in (("time", 0), ("theta", 1), ("vx", 2)):
            st[f"thermo/{k}"] = rows[:, col] if k != "vx" or vx is None else vx

fast, slow, stiff = ramp(0.05), ramp(0.01), ramp(0.05, shift=0.01)
for name, rows, rate in (("fast", fast, 0.05), ("slow", slow, 0.01), ("stiff", stiff, 0.05)):
    write(f"{tmp}/{name}.h5", rows, rate)
for name, rows in (("fast", fast), ("slow", slow)):
    r = rb.ramps_of(f"{tmp}/{name}.h5")[0]
    t, theta, vx, mu = rb.basal_friction(r, 2.0)
    worst = np.abs(mu - (0.33 + 0.06 * vx)).max()
    assert worst < 2e-5 and len(vx) > 0.9 * len(rows), (name, worst, len(vx), len(rows))
    print(f"{name}: mu_b = mu(vx) at {len(vx)} rows to {worst:.1e}")
lines, tables = rb.report([(n, rb.ramps_of(f"{tmp}/{n}.h5")[0]) for n in ("fast", "slow", "stiff")], 2.0, 0.05)
pairs = [l.split() for l in lines if not l.startswith("#") and len(l.split()) == 5]
same = [float(p[3]) for p in pairs if p[:2] == ["fast", "slow"]]
apart = [(float(p[3]), float(p[4])) for p in pairs if p[:2] == ["fast", "stiff"]]
assert len(same) >= 8 and max(abs(d) for d in same) < 1e-3, same
assert len(apart) >= 8 and all(abs(d + 0.01) < 1e-3 and z < -10 for d, z in apart), apart
print(f"fast and slow agree in {len(same)} bins (to {max(abs(d) for d in same):.1e}); the stiffer friction is -0.01 off in {len(apart)} bins")

rng = np.random.default_rng(5)
noisy = fast[:, 2] + 1e-4 * rng.standard_normal(len(fast))
write(f"{tmp}/noisy.h5", fast, 0.05, vx=noisy)
r = rb.ramps_of(f"{tmp}/noisy.h5")[0]
t, theta, vx, mu = rb.basal_friction(r, 2.0)
exact = {}
for c, m, e, n, lo, hi in rb.binned(t, theta, vx, mu, 0.05, 2.0):
    sel = np.floor(vx / 0.05) == np.floor(c / 0.05)
    want = (0.33 + 0.06 * vx[sel]).mean()
    assert abs(m - want) < 4 * e, (c, m, want, e)
print("noisy vx: every bin within 4 standard errors of the exact friction")

write(f"{tmp}/old.h5", fast, 0.05, vx=np.where(np.arange(len(fast)) < 10, np.nan, fast[:, 2]))
write(f"{tmp}/staged.h5", fast, 0.05, tilt=False)

z = np.arange(40) * 1.0
phi = np.where(z < 36, 0.58, 0.2)
u = 0.1 + 0.02 * (36**1.5 - np.clip(36 - z, 0, None)**1.5) / 36**0.5
V = np.sum(phi * u) / np.sum(phi)
steady_theta = np.degrees(np.arctan(0.33 + 0.06 * V))
for name, theta in (("on", steady_theta), ("above", steady_theta + 0.5)):
    with h5py.File(f"{tmp}/{name}.h5", "w") as f:
        st = f.create_group("sweep/stage_0")
        st.attrs["theta"] = theta
        st["analysis/profiles/packing_fraction"] = phi
        st["analysis/profiles/velocity"] = np.stack([u, 0 * u, 0 * u], axis=1)
assert rb.steady_of(f"{tmp}/on.h5") == [(steady_theta, V)], (rb.steady_of(f"{tmp}/on.h5"), V)
lines, _ = rb.report([("fast", rb.ramps_of(f"{tmp}/fast.h5")[0])], 2.0, 0.05,
                     [("on", steady_theta, V), ("above", steady_theta + 0.5, V)])
gap = {l.split()[0]: float(l.split()[5]) for l in lines if l.split()[0] in ("on", "above")}
rise = np.tan(np.radians(steady_theta + 0.5)) - np.tan(np.radians(steady_theta))
assert abs(gap["on"]) < 1.5e-3 and abs(gap["above"] + rise) < 1.5e-3, (gap, rise)
print(f"steady flows: vx {V:.4f} on the ramp's friction ({gap['on']:+.1e}), 0.5 deg above it {gap['above']:+.4f} (tan step {rise:.4f})")
PY
/usr/bin/python3 "$scripts/repose_ramp_balance.py" fast="$tmp/fast.h5" slow="$tmp/slow.h5" --steady on="$tmp/on.h5" --out "$tmp" --stem rb > "$tmp/rb.log"
[[ -s $tmp/rb.png ]] && grep -q "^fast  slow  " "$tmp/rb.txt" && grep -q "^on  .*  slow  " "$tmp/rb.txt" || { echo "no report or figure"; ls "$tmp"; cat "$tmp/rb.txt"; exit 1; }
refused "has no vx in every row" repose_ramp_balance.py old="$tmp/old.h5" --out "$tmp" --stem no1
refused "has no ramp stage" repose_ramp_balance.py staged="$tmp/staged.h5" --out "$tmp" --stem no2
refused "has no stage with depth profiles" repose_ramp_balance.py fast="$tmp/fast.h5" --steady x="$tmp/staged.h5" --out "$tmp" --stem no4
refused "must be positive" repose_ramp_balance.py fast="$tmp/fast.h5" --window 0 --out "$tmp" --stem no3
! ls "$tmp" | grep -q "^no[1234]" || { echo "a refused run wrote a file"; ls "$tmp"; exit 1; }
echo "ramp balance ok"
