#!/usr/bin/env bash
# scripts/repose_rheology.py against sweep stages made with h5py from closed forms: a layer of
# phi = 0.58 from z = 0 to 30 with a Bagnold profile u_0 + c (h^1.5 - (h - z)^1.5), the stress of
# a uniform layer (sigma_zz = rho_p phi g cos theta (h - z)), mu(I) = 0.36 + 0.7 I, and windows
# whose velocity changes by a t about the stage's with a = g (sin theta - mu cos theta), as the momentum balance
# says, or relaxes as A exp(-t / tau).
# The fit must give back h, phi, u_0, u_surf, I, rho_p, the acceleration (measured from the
# windows and predicted from the stress, to round-off), u_mean / u_surf = 3/5 (to the
# midpoint rule's 2e-3), mu_s and b from the steady stages alone (a stage on its window limit
# with mu far off the line is left out), tau and u_ss of the exponential; the line's predicted
# steady velocity must be a steady layer's mean velocity, and its relaxation time must be the
# distance from steady over the deceleration of a layer off it (both to 2e-3); the descent
# chained through lowering stages must follow an RK4 solution of the momentum balance, stop
# included (1e-6); a line given with --line replaces the fitted one (the closed-form u_ss and tau
# under it); a file that is not a sweep output is refused.
#   test_rheology.sh SCRIPT_DIR
set -euo pipefail
scripts=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 - "$tmp" "$scripts" <<'PY'
import sys, h5py, numpy as np
tmp, scripts = sys.argv[1], sys.argv[2]
sys.path.insert(0, scripts)
import repose_rheology as rr

h, phi_b, windows, rows_per_window = 30.0, 0.58, 12, 20
z = np.arange(-2.5, 40.0, 1.0)
inside = (z > 0) & (z < h)
phi = np.where(inside, phi_b, 0.0)
mu_s, b = 0.36, 0.7
truth = []
def on_line(theta):  # the c of a layer whose I is on the mu(I) line at mu = tan theta: steady
    th = np.radians(theta)
    return (np.tan(th) - mu_s) / b * np.sqrt(phi_b * np.cos(th)) / 1.5
tau_true, amp = 7.0, 0.8
seg_z = np.array([0.2, 0.6, 1.0, 0.4])  # stage 0's z spread in its four 6 tau segments
# (theta, outcome, u_0, c, how the windows' velocity changes): four stages on the mu(I) line (one
# steady, one relaxing exponentially), one off it.
stages = [(21.0, "steady", 0.0, 0.040, "balance"), (22.0, "steady", 0.1, 0.050, "balance"),
          (23.0, "steady", -0.2, 0.062, "balance"), (24.0, "window limit", 0.0, 0.02, "balance"),
          (22.5, "steady", 0.0, on_line(22.5), "balance"), (21.5, "steady", 0.0, 0.045, "exponential")]
for k, (theta, outcome, u0, c, change) in enumerate(stages):
    th = np.radians(theta)
    I = 1.5 * c / np.sqrt(phi_b * np.cos(th))
    mu = mu_s + b * I if outcome == "steady" else 0.3
    a = np.sin(th) - mu * np.cos(th)
    U = np.where(inside, u0 + c * (h ** 1.5 - np.clip(h - z, 0, None) ** 1.5), 0.0)
    szz = np.where(inside, 6 / np.pi * phi_b * np.cos(th) * (h - z), 0.0)
    t0 = 100.0 * k
    mid = t0 + 2.0 * (np.arange(windows) + 0.5)
    shift = a * (mid - mid.mean()) if change == "balance" else amp * np.exp(-(mid - mid[0]) / tau_true)
    shift -= shift.mean()  # the stage's profile is U
    truth.append(dict(theta=theta, u0=u0, c=c, I=I, mu=mu, a=a, change=change))
    with h5py.File(f"{tmp}/s.h5.stage_{k}.h5", "w") as f:
        g = f.create_group(f"sweep/stage_{k}")
        g.attrs["theta"], g.attrs["outcome"] = theta, outcome
        g["thermo/time"] = t0 + 0.1 * (1 + np.arange(windows * rows_per_window))  # at each interval's end
        if k == 0:  # z alternating about 3 by seg_z[s] in segment s of 6 tau: std seg_z[s] exactly
            rows_z = np.arange(windows * rows_per_window)
            g["thermo/z_all"] = 3.0 + np.repeat(seg_z, 60) * (-1.0) ** rows_z

        def put(p, n, u):
            p["z"], p["packing_fraction"], p["samples"] = z, phi, np.array([float(n)])
            vel = np.zeros((len(z), 3)); vel[:, 0] = np.where(inside, u, 0.0); p["velocity"] = vel
            s = np.zeros((len(z), 3, 3)); s[:, 2, 2] = szz; s[:, 0, 2] = s[:, 2, 0] = -mu * szz
            p["stress"], p["stress_kinetic"] = s, np.zeros_like(s)
            p["inertial_number"], p["mu"] = np.where(inside, I, 0.0), np.where(inside, mu, 0.0)
        for w in range(windows):  # cumulative, as the sweep writes them: the mean of windows 0..w
            put(g.create_group(f"windows/w_{w}/analysis/profiles"), 20 * (w + 1), U + shift[:w + 1].mean())
        put(g.create_group("analysis/profiles"), 20 * windows, U)

rows = rr.stages_of([f"{tmp}/s.h5.stage_{k}.h5" for k in range(len(stages))])
assert len(rows) == len(stages)
for r, t in zip(rows, truth):
    close = lambda x, y, tol=1e-9: abs(x - y) <= tol * max(1.0, abs(y))
    assert close(r["h"], h) and close(r["phi"], phi_b), (r["h"], r["phi"])
    assert close(r["u0"], t["u0"]) and close(r["u_surf"], t["u0"] + t["c"] * h ** 1.5), (r["u0"], r["u_surf"], t)
    assert close(r["I_bagnold"], t["I"]) and close(r["I"], t["I"]) and close(r["mu"], t["mu"]), (r["I_bagnold"], t)
    assert close(r["rho"], 1.0) and r["rms_fit"] < 1e-9, (r["rho"], r["rms_fit"])
    assert close(r["a_pred"], t["a"]) and r["a_pred_err"] < 1e-9, (r["a_pred"], t["a"])
    if t["change"] == "balance":
        assert close(r["a_meas"], t["a"]) and r["a_err"] < 1e-9, (r["a_meas"], t["a"])
    else:  # u_ss + A exp(-t / tau) through the windows
        assert abs(r["relax"][2] - tau_true) < 1e-5 * tau_true, r["relax"]
        assert close(r["relax"][0], r["u_end"] - amp * np.exp(-(windows - 1) * 2.0 / tau_true), 1e-6), r["relax"]
    if t["u0"] == 0:
        assert abs(r["u_mean"] / r["u_surf"] - 0.6) < 2e-3, r["u_mean"] / r["u_surf"]
# Segments of 6 tau of stage 0 (24 tau, 3 windows each): the windows' velocity, which changes at
# a, averaged over each segment's three window midpoints; z's spread and its share above 3.5.
segs = rr.segments(rows[0], 6.0)
r0, mids = rows[0], 2.0 * (np.arange(windows) + 0.5)
assert [(s[0], s[1]) for s in segs] == [(0, 6), (6, 12), (12, 18), (18, 24)], segs
for s, (a_, b_, u, zs, hi) in enumerate(segs):
    u_true = r0["u_windows"].mean() + truth[0]["a"] * (mids[3 * s:3 * s + 3].mean() - mids.mean())
    assert abs(u - u_true) < 1e-12 and abs(zs - seg_z[s]) < 1e-12 and hi == (0.5 if seg_z[s] > 0.5 else 0.0), (s, u, u_true, zs, hi)
assert "z_all" not in rows[1]
last = rr.segments(rows[0], 5.0)  # 24 tau in segments of 5: the fifth is the stage's last 4 tau
assert len(last) == 5 and abs(last[-1][0] - 20) < 1e-12 and abs(last[-1][1] - 24) < 1e-9, last
print("segments: velocity, z std and z > 3.5 per 6 tau segment", [(round(s[2], 4), round(s[3], 2), s[4]) for s in segs])
fit = rr.mu_of_i(rows)
assert abs(fit[0] - mu_s) < 1e-9 and abs(fit[1] - b) < 1e-9, fit
# What the line predicts: the steady layer's own mean velocity, and for a layer off steady the
# relaxation time that its deceleration and distance from steady imply.
u_ss, tau = rr.predicted_relaxation(rows[4], mu_s, b)
assert abs(u_ss / rows[4]["u_mean"] - 1) < 2e-3, (u_ss, rows[4]["u_mean"])
u_ss, tau = rr.predicted_relaxation(rows[0], mu_s, b)
assert abs((rows[0]["u_mean"] - u_ss) / -truth[0]["a"] / tau - 1) < 2e-3, (u_ss, tau, rows[0]["u_mean"], truth[0]["a"])
print("rheology: h, u_0, u_surf, I, rho_p, a (measured and predicted), mu_s, b recovered; u_mean/u_surf",
      [round(r["u_mean"] / r["u_surf"], 5) for r in rows])

# The descent: a layer lowered 21 -> 20 -> 19 -> 18 deg (below theta_s = atan 0.36 = 19.8 it
# decelerates and stops), its windows' mean velocity the solution of the momentum balance
# du/dt = sin theta - (mu_s + b I(u)) cos theta, I(u) = 2.5 u / (h^1.5 sqrt(phi cos theta)), held
# at 0 once it stops, integrated here with RK4 (200 steps between windows). The chained
# prediction from the second stage's first window (the first stage, a start from rest in a
# sweep, is not part of it) must follow it to 1e-6 and stop where it stops.
def rk4(u, theta, dt, steps=200):
    th = np.radians(theta)
    f = lambda u: np.sin(th) - (mu_s + b * 2.5 * u / (h ** 1.5 * np.sqrt(phi_b * np.cos(th)))) * np.cos(th)
    hstep = dt / steps
    for _ in range(steps):
        k1 = f(u); k2 = f(u + 0.5 * hstep * k1); k3 = f(u + 0.5 * hstep * k2); k4 = f(u + hstep * k3)
        u = u + hstep / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if u <= 0:
            return 0.0
    return u
descent_thetas, rows_per_w, u, clock = [22.0, 21.0, 20.0, 19.0, 18.0], 20, 0.9, 0.0
files, ends = [], []
for k, theta in enumerate(descent_thetas):
    th = np.radians(theta)
    t = clock + 0.1 * (1 + np.arange(windows * rows_per_w))
    span = 0.1 * len(t)
    mid = clock + (np.arange(windows) + 0.5) * span / windows  # the windows' midpoints
    us = []
    for w in range(windows):
        u = rk4(u, theta, mid[w] - (clock if w == 0 else mid[w - 1]))
        us.append(u)
    u = rk4(u, theta, clock + span - mid[-1])
    ends.append(u)
    clock += span
    I = 0.05
    files.append(f"{tmp}/d.h5.stage_{k}.h5")
    with h5py.File(files[-1], "w") as f:
        g = f.create_group(f"sweep/stage_{k}")
        g.attrs["theta"], g.attrs["outcome"] = theta, "steady" if us[-1] > 0 else "stopped"
        g["thermo/time"] = t
        szz = np.where(inside, 6 / np.pi * phi_b * np.cos(th) * (h - z), 0.0)
        def put(p, n, v):
            p["z"], p["packing_fraction"], p["samples"] = z, phi, np.array([float(n)])
            vel = np.zeros((len(z), 3)); vel[:, 0] = np.where(inside, v, 0.0); p["velocity"] = vel
            s = np.zeros((len(z), 3, 3)); s[:, 2, 2] = szz; s[:, 0, 2] = s[:, 2, 0] = -(mu_s + b * I) * szz
            p["stress"], p["stress_kinetic"] = s, np.zeros_like(s)
            p["inertial_number"], p["mu"] = np.where(inside, I, 0.0), np.where(inside, mu_s + b * I, 0.0)
        for w in range(windows):
            put(g.create_group(f"windows/w_{w}/analysis/profiles"), 20 * (w + 1), np.mean(us[:w + 1]))
        put(g.create_group("analysis/profiles"), 20 * windows, np.mean(us))
rows = rr.stages_of(files)
chain = rr.descent(rows, mu_s, b)
assert [c[0] for c in chain] == [k for k in range(1, len(descent_thetas)) for _ in range(windows)], chain
meas, pred = np.array([c[2] for c in chain]), np.array([c[3] for c in chain])
assert meas[0] > 0 and meas[-1] == 0.0, meas  # it flows, then stops
assert np.max(np.abs(pred - meas)) < 1e-6, np.max(np.abs(pred - meas))
assert rr.relative_rms(pred, meas) < 1e-6
print(f"descent: {len(chain)} windows predicted to {np.max(np.abs(pred - meas)):.1e}, stopped at window "
      f"{int(np.argmax(meas == 0))}")
# The forecast from the 20 deg stage, under a protocol of fixed stages of 12 windows of 2 tau in
# steps of 1 deg: the 19 and 18 deg stages as the RK4 solution has them, the stop included.
sweep = dict(step=1.0, theta_end=18.0, window=20000, min_windows=12, max_windows=12)
ahead = rr.forecast(rows[:3], mu_s, b, sweep, 1e-4)
assert [a[0] for a in ahead] == [19.0, 18.0][:len(ahead)] and ahead[-1][2] == "stopped", ahead
assert abs(ahead[0][3] - ends[3]) < 1e-6, (ahead, ends)
assert (ahead[0][2] == "stopped") == (ends[3] == 0.0), (ahead, ends)
# With the change test (1%): each stage, integrated here with RK4 window by window, ends at the
# first window from min_windows = 3 on where the last two changes of u^2 and the change across
# the last 3 windows are below 1%, or where u reaches 0.
sweep.update(min_windows=3, max_windows=200, steady_tolerance=0.01)
u = rk4(rows[1]["u_windows"][-1], 21.0, 1.0)
for theta, n, outcome, u_end, _ in rr.forecast(rows[:2], mu_s, b, sweep, 1e-4):
    e = []
    while True:
        u = rk4(u, theta, 2.0)
        e.append(u * u)
        if u == 0 or (len(e) >= 3 and all(abs(e[-1 - k] - e[-2 - k]) < 0.01 * e[-2 - k] for k in (0, 1))
                      and abs(e[-1] - e[-3]) < 0.01 * e[-3]):
            break
    assert (n, outcome == "stopped") == (len(e), u == 0) and abs(u_end - u) < 1e-6, (theta, n, outcome, len(e), u_end, u)
print("forecast: the RK4 stages' end velocities, the stop, and the change test's stage lengths",
      [(a[0], a[1], a[2]) for a in rr.forecast(rows[:2], mu_s, b, sweep, 1e-4)])
PY
/usr/bin/python3 "$scripts/repose_rheology.py" "$tmp"/s.h5.stage_*.h5 --out "$tmp/out" > "$tmp/log"
test -s "$tmp/out/rheology.txt" && test -s "$tmp/out/rheology.png"
grep -q 'mu_s = 0.3600' "$tmp/out/rheology.txt"
# --segments: stage 0's four segments in the report, the third with z's spread 1.00 and half its
# rows above 3.5; a segment length that is not positive is refused before anything is written.
/usr/bin/python3 "$scripts/repose_rheology.py" "$tmp"/s.h5.stage_*.h5 --out "$tmp/out4" --segments 6 > /dev/null
test "$(grep -cE '^# 0 21.000 [0-9]+ [0-9]+ ' "$tmp/out4/rheology.txt")" = 4
grep -q '^# 0 21.000 12 18 [0-9.]* 1.00 0.500$' "$tmp/out4/rheology.txt"
if /usr/bin/python3 "$scripts/repose_rheology.py" "$tmp"/s.h5.stage_*.h5 --out "$tmp/out5" --segments 0 2> "$tmp/err"; then
  echo "--segments 0 was accepted"; exit 1
fi
grep -q 'segment length must be a positive' "$tmp/err" && test ! -e "$tmp/out5/rheology.txt"
# --line: the given line, not the fitted one, in the report and in the relaxation rows. The
# exponential stage (21.5 deg) must get the closed-form u_ss and tau of a layer of phi 0.58 and
# h 30 under mu = 0.35 + 0.8 I.
/usr/bin/python3 "$scripts/repose_rheology.py" "$tmp"/s.h5.stage_*.h5 --out "$tmp/out3" --line 0.35 0.8 > /dev/null
grep -q 'given (--line), not fitted: mu_s = 0.3500, b = 0.800' "$tmp/out3/rheology.txt"
/usr/bin/python3 - "$tmp/out3/rheology.txt" <<'PY'
import sys, numpy as np
row = [l.split() for l in open(sys.argv[1]) if l.startswith("# 5 21.500 ")]
assert len(row) == 1, row
th, h, phi = np.radians(21.5), 30.0, 0.58
u_ss = 0.4 * (np.tan(th) - 0.35) / 0.8 * np.sqrt(phi * np.cos(th)) * h ** 1.5
tau = h ** 1.5 * np.sqrt(phi * np.cos(th)) / (2.5 * 0.8 * np.cos(th))
assert abs(float(row[0][-2]) - u_ss) < 1e-3 and abs(float(row[0][-1]) - tau) < 0.1, (row, u_ss, tau)
print(f"--line: u_ss {row[0][-2]} (closed form {u_ss:.3f}), tau {row[0][-1]} ({tau:.1f})")
PY
/usr/bin/python3 - "$tmp/plain.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "w") as f:
    f["thermo/time"] = [0.0, 1.0]
PY
if /usr/bin/python3 "$scripts/repose_rheology.py" "$tmp/plain.h5" --out "$tmp/out2" 2> "$tmp/err"; then
  echo "a file without /sweep was accepted"; exit 1
fi
grep -q 'not a `repose sweep` output' "$tmp/err"
test ! -e "$tmp/out2/rheology.txt"
echo "test_rheology: passed"
