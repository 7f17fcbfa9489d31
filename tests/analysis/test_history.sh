#!/usr/bin/env bash
# scripts/repose_history.py against holds made with h5py: one flow in three stage files (16, 16
# and 10 tau, each on its own clock from 0, as a chain of holds writes them) whose windows' mean
# velocity grows linearly in the chain's time, u = 0.4 + 0.01 t, and whose z alternates about 3
# with a spread that steps every 6 tau of the chain (0.1, 0.2, ... 0.7), so that segments straddle
# the stage boundaries at 16 and 32 tau.
# The chain must put every window at its time since the chain's start, give each 6 tau segment
# the mean of the closed-form velocities of the windows whose midpoints it holds, z's spread and
# its share above 3.5 exactly, and end the last segment with the chain; one stage alone must
# give what repose_rheology.segments gives; the report and figure must be written, a segment
# length that is not positive, an empty --mode interval and a stage without z refused, with
# nothing written. --mode: z in three stages of 60, 60 and 40 tau that continue one record of a
# noise-driven damped oscillator (tau_mode 4, period 0.77, oscillator.py's exact sampling) must
# give the fit of repose_mode.py to that record's rows in the interval, and the fit over the whole
# chain must find tau_mode within 3 of its errors of 4 (one stage resolves at most
# 60 / (4 pi) = 4.8 tau). --mode-every: a chain of six 100 tau pieces, each with its own
# velocity u and its own oscillator record with tau_mode = 2 u^-2, must give each piece's u
# exactly and the power law within 3 of its errors of A = 2, p = -2; the power law through exact
# points must be exact; a shorter last piece is left out; a piece length that is not positive
# is refused. --tables: a sweep's stages from `repose plot`'s STEM_stages.txt and
# STEM_rheology.txt joined on theta with u = u_surf (u_mean/u_surf); a fit at twice the median
# period (a wander of z) and an unresolved one kept out of the law, an angle listed twice left out.
# --from, --profiles: the statistical inefficiency of an AR(1) series against its closed form;
# three flows whose windows cycle through three speeds with one profile shape and 2% noise: the
# mean profile and shape of the windows at one speed exact, a flow with the same shape agreeing
# with the first and one with a tilted shape not; the report's rows and figure written, an empty
# speed range refused; a stage whose depth grid ends lower padded with empty bins, one whose grid
# starts elsewhere refused.
#   test_history.sh SCRIPT_DIR
set -euo pipefail
scripts=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 - "$tmp" "$scripts" "$(dirname "$0")" <<'PY'
import sys, h5py, numpy as np
tmp, scripts = sys.argv[1], sys.argv[2]
sys.path[:0] = [scripts, sys.argv[3]]
import repose_history as rh, repose_rheology as rr, repose_mode as rm
from oscillator import oscillator

z = np.arange(-2.5, 40.0, 1.0)
inside = (z > 0) & (z < 30.0)
phi = np.where(inside, 0.58, 0.0)
szz = np.where(inside, 6 / np.pi * 0.58 * (30.0 - z), 0.0)
u_of = lambda t: 0.4 + 0.01 * t
spread_of = lambda t: 0.1 * (np.floor(t / 6.0 + 1e-9) + 1)  # the chain's z spread at time t

def spread_rows(t_chain):  # z alternating about 3 by the chain's spread at each row
    return 3.0 + spread_of(t_chain) * (-1.0) ** np.arange(len(t_chain))

def write(path, start, windows, z_rows=spread_rows, u_of=u_of, profiles=None):
    """A stage of `windows` windows of 2 tau (thermo rows every 0.1 tau) that starts at `start`
    on the chain's clock and at 0 on its own, its z the rows z_rows gives at the rows' centres
    on the chain's clock (None: no z), its windows' velocity u_of at their midpoints there, or
    each window's velocity profile the rows of `profiles` give (windows x bins); returns its
    window midpoints on the chain's clock."""
    rows = 20 * windows
    mids = start + 2.0 * (np.arange(windows) + 0.5)
    with h5py.File(path, "w") as f:
        g = f.create_group("sweep/stage_0")
        g.attrs["theta"], g.attrs["outcome"] = 20.5, "window limit"
        g["thermo/time"] = 0.1 * (1 + np.arange(rows))
        if z_rows is not None:
            g["thermo/z_all"] = z_rows(start + 0.1 * (0.5 + np.arange(rows)))
        def put(p, n, u):
            p["z"], p["packing_fraction"], p["samples"] = z, phi, np.array([float(n)])
            vel = np.zeros((len(z), 3)); vel[:, 0] = np.where(inside, u, 0.0); p["velocity"] = vel  # u: one or per bin
            s = np.zeros((len(z), 3, 3)); s[:, 2, 2] = szz; s[:, 0, 2] = s[:, 2, 0] = -0.37 * szz
            p["stress"], p["stress_kinetic"] = s, np.zeros_like(s)
            p["inertial_number"], p["mu"] = np.where(inside, 0.02, 0.0), np.where(inside, 0.37, 0.0)
        cum = (lambda w: u_of(mids[:w]).mean()) if profiles is None else (lambda w: profiles[:w].mean(0))
        for w in range(windows):  # cumulative, as the sweep writes them
            put(g.create_group(f"windows/w_{w}/analysis/profiles"), 20 * (w + 1), cum(w + 1))
        put(g.create_group("analysis/profiles"), 20 * windows, cum(windows))
    return mids

lengths = [8, 8, 5]
starts = np.concatenate([[0.0], 2.0 * np.cumsum(lengths)[:-1]])
paths = [f"{tmp}/hold_{k}.h5.stage_0.h5" for k in range(3)]
mids = np.concatenate([write(p, s, n) for p, s, n in zip(paths, starts, lengths)])
c = rh.chain([r for p in paths for r in rr.stages_of([p])])
assert np.allclose(c["bounds"], [0, 16, 32, 42], rtol=0, atol=1e-9), c["bounds"]
assert np.max(np.abs(c["t_windows"] - mids)) < 1e-9, (c["t_windows"], mids)
assert np.max(np.abs(c["u_windows"] - u_of(mids))) < 1e-12, c["u_windows"] - u_of(mids)
segs = rh.segments(c, 6.0)
assert len(segs) == 7 and abs(segs[-1][1] - 42.0) < 1e-9, segs
for k, (a, b, u, zs, hi) in enumerate(segs):
    held = (mids >= a) & (mids < b)
    assert abs(a - 6.0 * k) < 1e-9 and abs(u - u_of(mids[held]).mean()) < 1e-12, (k, a, u)
    assert abs(zs - 0.1 * (k + 1)) < 1e-9 and hi == (0.5 if k >= 5 else 0.0), (k, zs, hi)
print("chain: window times, velocities and 6 tau segments across two stage boundaries exact;",
      "segment velocities", [round(s[2], 4) for s in segs])
one = rr.stages_of([paths[0]])
assert rh.segments(rh.chain(one), 5.0) == rr.segments(one[0], 5.0)
write(f"{tmp}/no_z.h5", 0.0, 4, z_rows=None)

record = 3.0 + 0.05 * oscillator(2 / 4.0, 8.2, 0.1, 1600, np.random.default_rng(7), noise=0.0)
rows_of = lambda t_chain: record[np.rint(t_chain / 0.1 - 0.5).astype(int)]
osc = [f"{tmp}/osc_{k}.h5.stage_0.h5" for k in range(3)]
for p, s, n in zip(osc, [0.0, 60.0, 120.0], [30, 30, 20]):
    write(p, s, n, rows_of)
c = rh.chain([r for p in osc for r in rr.stages_of([p])])
t_all = 0.1 * (1 + np.arange(1600))
for t0, t1 in [(0.0, 160.0), (50.0, 130.0)]:
    held = (t_all - 0.05 >= t0) & (t_all - 0.05 < t1)
    assert rh.mode_over(c, t0, t1) == rm.fit_mode(t_all[held], record[held]), (t0, t1)
whole = rh.mode_over(c, 0.0, 160.0)
assert whole["resolved"] and abs(whole["tau"] - 4.0) < 3 * whole["tau_err"], whole
print(f"--mode: tau_mode {whole['tau']:.2f} +- {whole['tau_err']:.2f} over the 160 tau chain (true 4)")

# --mode-every: six pieces of 100 tau in three stages of 200 tau, the windows' velocity u_k in
# piece k, z an oscillator record of its own in each piece with tau_mode = 2 u_k^-2: the pieces'
# u exact, and the power law fitted to their modes within 3 of its errors of A = 2, p = -2.
a, b, _, _, chi2 = rh.power_law([(u, 2.0 * u ** -2.0, 0.1) for u in (0.5, 1.0, 2.0)])
assert abs(a - 2.0) < 1e-12 and abs(b + 2.0) < 1e-12 and chi2 < 1e-20, (a, b, chi2)  # exact points
speeds = np.array([0.8, 1.0, 1.2, 1.4, 1.7, 2.0])
rng = np.random.default_rng(11)
pieces_z = np.concatenate([3.0 + 0.05 * oscillator(u ** 2.0, 8.2, 0.1, 1000, rng, noise=0.0) for u in speeds])  # g = 2 / tau
piece_u = lambda t: speeds[np.minimum((np.asarray(t) // 100).astype(int), 5)]
pw = [f"{tmp}/pw_{k}.h5.stage_0.h5" for k in range(3)]
for k, p in enumerate(pw):
    write(p, 200.0 * k, 100, lambda t: pieces_z[np.rint(t / 0.1 - 0.5).astype(int)], piece_u)
c = rh.chain([r for p in pw for r in rr.stages_of([p])])
pieces = rh.mode_pieces(c, 100.0)
assert [q[0] for q in pieces] == [f"{100 * k:.1f}-{100 * (k + 1):.1f}" for k in range(6)], pieces
assert np.max(np.abs(np.array([q[1] for q in pieces]) - speeds)) < 1e-12
marked = rh.elastic([("pw", pieces)])
assert [e[3] for e in marked[0][1]] == ["law"] * 6, marked
a, b, ea, eb, chi2 = rh.power_law(rh.law_points(marked))
assert abs(a - 2.0) < 3 * ea and abs(b + 2.0) < 3 * eb, (a, b, ea, eb)
assert len(rh.mode_pieces(c, 250.0)) == 2  # 600 tau in pieces of 250: the last 100 tau left out
print(f"--mode-every: tau_mode = {a:.2f} +- {ea:.2f} u^({b:.2f} +- {eb:.2f}) over six pieces (true 2 u^-2)")

# --tables: a sweep's stages from `repose plot`'s two tables, joined on theta, u = u_surf times
# u_mean/u_surf: 21.0 and 20.5 deg on the law, 20.0 unresolved (a bound), 21.5 a line at twice
# the period (another line, a wander of z), 19.5 listed twice in the rheology (left out), 22.0
# without a mode fit.
with open(f"{tmp}/s_stages.txt", "w") as f:
    f.write("# theta z_mean tau_mode tau_mode_err mode_period mode_q mode_resolved\n")
    for theta, tau, err, period, res in [("22.000", "-", "-", "-", "-"), ("21.500", "1.5", "0.2", "1.6", "1"),
                                         ("21.000", f"{2.0 / 1.5 ** 2:.6f}", "0.05", "0.70", "1"),
                                         ("20.500", f"{2.0 / 1.2 ** 2:.6f}", "0.1", "0.72", "1"),
                                         ("20.000", "4.0", "-", "0.75", "0"), ("19.500", "3.0", "0.5", "0.74", "1")]:
        f.write(f"{theta} 2.9 {tau} {err} {period} 9.0 {res}\n")
with open(f"{tmp}/s_rheology.txt", "w") as f:
    f.write("# stage theta outcome u_surf u_mean/u_surf\n")
    for k, (theta, u) in enumerate([("22.000", 2.0), ("21.500", 1.8), ("21.000", 1.5), ("20.500", 1.2),
                                    ("20.000", 0.5), ("19.500", 0.4), ("19.500", 0.3)]):
        f.write(f"{k} {theta} steady {2 * u:.6f} 0.5\n")
    f.write("# mu(I) = mu_s + b I: a comment line after the table\n")
entries = rh.stage_entries(f"{tmp}/s_stages.txt", f"{tmp}/s_rheology.txt")
assert [(e[0], round(e[1], 9)) for e in entries] == [("21.500", 1.8), ("21.000", 1.5), ("20.500", 1.2), ("20.000", 0.5)], entries
kinds = {e[0]: e[3] for e in rh.elastic([("pw", pieces), ("tab", entries)])[1][1]}
assert kinds == {"21.500": "other", "21.000": "law", "20.500": "law", "20.000": "bound"}, kinds
print("--tables: stages joined on theta, the wander and the unresolved stage kept out of the law")

# --from and --profiles: the inefficiency of an AR(1) series with lag-one correlation 0.8 is
# (1 + 0.8) / (1 - 0.8) = 9, of white noise 1. Three flows of 60 windows whose window speeds
# cycle through 0.5, 1 and 2 times a profile g(zeta) = 1.5 sqrt(zeta / 30) (mean 1 over the
# layer), each bin and window with its own 2% noise; flow "tilted" has g times
# 1 + 0.1 (zeta / 30 - 0.5). At speeds in [0.7, 1.4) each flow's mean profile must be the mean
# of the 20 middle windows' profiles and its shape that of their profiles over their speeds;
# "same" must agree with "first" in shape (rms of difference / error near 1) and "tilted" must not.
rng = np.random.default_rng(5)
x = np.zeros(20000)
for k in range(1, len(x)):
    x[k] = 0.8 * x[k - 1] + rng.normal()
assert abs(rh.inefficiency(x) / 9.0 - 1) < 0.15 and rh.inefficiency(rng.normal(size=20000)) < 1.2, rh.inefficiency(x)
g = np.where(inside, 1.5 * np.sqrt(np.clip(z, 0, None) / 30.0), 0.0)
speed = np.tile([0.5, 1.0, 2.0], 20)
flows = {}
for label, tilt in [("first", 0.0), ("same", 0.0), ("tilted", 0.1)]:
    prof = speed[:, None] * g * (1 + tilt * (z / 30.0 - 0.5)) * (1 + 0.02 * rng.normal(size=(60, len(z))))
    write(f"{tmp}/prof_{label}.h5", 0.0, 60, profiles=prof)
    c = rh.chain(rr.stages_of([f"{tmp}/prof_{label}.h5"]))
    p = rh.equal_speed(c, 0.7, 1.4, 0.0)
    mid = speed == 1.0
    assert p["n"] == 20 and np.allclose(p["u"][inside], prof[mid].mean(0)[inside], rtol=1e-12, atol=0), label
    assert np.allclose(p["shape"][inside], (prof[mid] / c["u_windows"][mid, None]).mean(0)[inside], rtol=1e-12, atol=0)
    flows[label] = c
    assert rh.equal_speed(c, 0.7, 1.4, 120.0) is None  # no window from 120 tau on, the end (--from)
text, got = rh.profile_report(list(flows.items()), 0.7, 1.4, 0.0)
rms = {l.split()[1]: float(l.split("rms ")[1].split()[0]) for l in text.splitlines() if " against first" in l}
assert 0.6 < rms["same"] < 1.5 and rms["tilted"] > 3, rms
print("--profiles: one speed's mean profile and shape exact; shapes", rms)

def regrid(path, change):  # every profile of a stage file passed through change(name, data)
    with h5py.File(path, "r+") as f:
        groups = []
        f.visititems(lambda n, o: groups.append(o) if n.endswith("analysis/profiles") else None)
        for grp in groups:
            for name in list(grp):
                data = change(name, grp[name][()])
                del grp[name]
                grp[name] = data
# a stage whose grid ends a bin lower (its pile reached less high) joins the chain with that bin
# empty; one whose grid starts half a bin higher is refused (below, from the command line)
write(f"{tmp}/short.h5", 42.0, 4)
regrid(f"{tmp}/short.h5", lambda name, d: d if name == "samples" else d[:-1])
c = rh.chain([r for p in [paths[0], f"{tmp}/short.h5"] for r in rr.stages_of([p])])
assert c["u_profiles"].shape == (12, len(z)) and np.all(np.isnan(c["u_profiles"][8:, -1]))
assert np.allclose(c["u_profiles"][:, inside], u_of(np.append(mids[:8], 42 + 2.0 * (np.arange(4) + 0.5)))[:, None], rtol=1e-12, atol=0)
write(f"{tmp}/shifted.h5", 42.0, 4)
regrid(f"{tmp}/shifted.h5", lambda name, d: d + 0.5 if name == "z" else d)
print("chain of profiles: a grid that ends lower padded with empty bins")
PY
out=$tmp/out
/usr/bin/python3 "$scripts/repose_history.py" --flow "chain" "$tmp"/hold_{0,1,2}.h5.stage_0.h5 \
  --flow "first alone" "$tmp/hold_0.h5.stage_0.h5" --segments 6 --out "$out" > /dev/null
test -s "$out/history.png" && test "$(grep -c '^chain ' "$out/history.txt")" = 7
grep -q '^chain 36.0 42.0 [0-9.]* 0.70 0.500$' "$out/history.txt"
test "$(grep -c '^first alone ' "$out/history.txt")" = 3
grep -q '^# chain: 3 stages at \[20.5\] deg, 42.0 tau; first / last window 0.410 / 0.810$' "$out/history.txt"
refused() {  # refused: exits non-zero with the message, and writes nothing
  local msg=$1; shift
  if /usr/bin/python3 "$scripts/repose_history.py" "$@" --out "$tmp/none" 2> "$tmp/err"; then
    echo "accepted: $*"; exit 1
  fi
  grep -q "$msg" "$tmp/err" && test ! -e "$tmp/none"
}
refused 'segment length must be a positive' --flow x "$tmp/hold_0.h5.stage_0.h5" --segments 0
refused 'stage at 20.500 deg has no thermo z_all' --flow x "$tmp/hold_0.h5.stage_0.h5" "$tmp/no_z.h5"
refused 'needs a label and at least one stage file' --flow x
refused 'interval must end after it starts' --flow x "$tmp/hold_0.h5.stage_0.h5" --mode 10 10
/usr/bin/python3 "$scripts/repose_history.py" --flow osc "$tmp"/osc_{0,1,2}.h5.stage_0.h5 --mode 0 160 \
  --out "$tmp/osc" > /dev/null
/usr/bin/python3 "$scripts/repose_history.py" --flow pw "$tmp"/pw_{0,1,2}.h5.stage_0.h5 --mode-every 100 \
  --out "$tmp/pw" > /dev/null
test -s "$tmp/pw/history_mode.png" && test "$(grep -c '^mode pw .* law$' "$tmp/pw/history.txt")" = 6
grep -qE '^# tau_mode = A u\^p over 6 resolved fits of the elastic line: A = [0-9.]+ \+- [0-9.]+, p = -[0-9.]+' "$tmp/pw/history.txt"
/usr/bin/python3 "$scripts/repose_history.py" --flow pw "$tmp"/pw_{0,1,2}.h5.stage_0.h5 --mode-every 100 \
  --tables tab "$tmp/s_stages.txt" "$tmp/s_rheology.txt" --out "$tmp/pwt" > /dev/null
grep -q '^mode tab 21.500 1.800 1.500 0.200 1.600 other$' "$tmp/pwt/history.txt"
grep -q '^# tau_mode = A u^p over 8 resolved fits of the elastic line' "$tmp/pwt/history.txt"
refused 'piece length must be a positive' --flow x "$tmp/hold_0.h5.stage_0.h5" --mode-every -1
/usr/bin/python3 "$scripts/repose_history.py" --flow first "$tmp/prof_first.h5" --flow tilted "$tmp/prof_tilted.h5" \
  --profiles 0.7 1.4 --from 20 --out "$tmp/prof" > /dev/null
test -s "$tmp/prof/history_profiles.png" && test "$(grep -c '^profile tilted ' "$tmp/prof/history.txt")" = 30
grep -qE '^# first: windows from 20 tau: 50, mean velocity above z_0 1\.1[0-9]* \+- [0-9.]+ \(one independent per' "$tmp/prof/history.txt"
refused 'depth bins start and step differently' --flow x "$tmp/hold_0.h5.stage_0.h5" "$tmp/shifted.h5"
refused 'speed range must end above its start' --flow x "$tmp/hold_0.h5.stage_0.h5" --profiles 1.4 0.7
grep -qE '^# osc: elastic mode over 0 to 160 tau: tau_mode [0-9.]+ \+- [0-9.]+, Q [0-9.]+, period 0.7' "$tmp/osc/history.txt"
echo "test_history: passed"
