#!/usr/bin/env bash
# scripts/repose_ramp_events.py against ramps made with h5py whose KE/N is a closed form, sampled
# every 0.1 time units. Truths:
# - a lowering at 0.02 deg/tau from 20 deg with KE/N = 0.2 exp(-t / 10) and a bump to 3e-4 at
#   t = 100: the last crossing of a level L is the last row at or before t = 10 ln(0.2 / L)
#   (the bump's end for L = 1e-4, whose first crossing came earlier); KE/N at an angle is the
#   mean of the closed form over the rows within the tolerance, found in time, not in angle;
# - a tilt at 0.025 deg/tau from 18.5 deg: a background of 1e-8, a slip of peak 5e-5 at t = 40
#   rung down by an oscillation of period 0.66 tau that takes it below 1e-5 twice a period,
#   and a start growing as 1e-8 exp((t - 80) / 2): the slip is one run with the default merge and
#   many with --merge 0, its peak is the largest row; the start's crossing of 1e-5 is the first
#   row after t = 80 + 2 ln 1000; 1e-2, never reached, has none;
# - the sweep's bracket and the stage's outcome are reported; --out writes the report;
# - a file with no ramp stage, one that is no sweep, a --levels that is no list and a negative
#   --tol are refused with a message, writing nothing.
#   test_ramp_events.sh SCRIPT_DIR
source "$(dirname "$0")/lib.sh"
/usr/bin/python3 - "$tmp" "$scripts" <<'PY'
import sys, h5py, numpy as np
tmp, scripts = sys.argv[1], sys.argv[2]
sys.path.insert(0, scripts)
import repose_ramp_events as re_

dt = 0.1
def write(path, t, theta, ke, rate, bracket, outcome, ramp=True):
    with h5py.File(path, "w") as f:
        sw = f.create_group("sweep")
        for k, v in bracket.items():
            sw.attrs[k] = v
        st = sw.create_group("stage_0")
        if ramp:
            st.attrs["tilt_rate"] = rate
        st.attrs["outcome"] = np.bytes_(outcome)
        for k, v in (("time", t), ("theta", theta), ("ke_trans", ke), ("vx", np.sqrt(ke))):
            st[f"thermo/{k}"] = v

# the lowering
t = dt * np.arange(1, 1501)
low_ke = lambda t: 0.2 * np.exp(-t / 10) + 3e-4 * np.exp(-((t - 100) / 1.0) ** 2)
write(f"{tmp}/low.h5", t, 20 - 0.02 * t, low_ke(t), -0.02, dict(theta_r_lo=17.0, theta_r_hi=17.002), "stopped")
low = re_.ramps_of(f"{tmp}/low.h5")[0]
for level in (1e-2, 1e-3):
    want = 20 - 0.02 * dt * np.floor(10 * np.log(0.2 / level) / dt + 1e-9)
    got = re_.last_crossing(low, level)
    assert abs(got - want) < 1e-9, (level, got, want)
bump_end = t[low_ke(t) > 1e-4][-1]
assert bump_end > 90 and abs(re_.last_crossing(low, 1e-4) - (20 - 0.02 * bump_end)) < 1e-9
for theta in (19.5, 19.0):
    tc = (20 - theta) / 0.02
    rows = t[np.abs(t - tc) < 0.01 / 0.02 - 1e-9]
    n, mean, peak, vx = re_.at_angle(low, theta, 0.01)
    assert n == len(rows) == 9 and abs(mean - low_ke(rows).mean()) < 1e-12 and abs(peak - low_ke(rows).max()) < 1e-12, (theta, n, mean)
print("lowering: last crossings at the closed form's rows, the bump's end for 1e-4, KE/N at angles")

# the tilt
t = dt * np.arange(1, 1001)
ring = 5e-5 * np.exp(-((t - 40) / 2.0) ** 2) * (1 + 0.95 * np.cos(2 * np.pi * (t - 40) / 0.66)) / 1.95
tilt_ke = 1e-8 + ring + np.where(t > 80, 1e-8 * np.exp((t - 80) / 2), 0)
write(f"{tmp}/tilt.h5", t, 18.5 + 0.025 * t, tilt_ke, 0.025, dict(theta_m_lo=20.85, theta_m_hi=20.8525), "started")
tilt = re_.ramps_of(f"{tmp}/tilt.h5")[0]
merged, split = re_.slips(tilt, 1e-5, 1.5), re_.slips(tilt, 1e-5, 0.0)
assert len(merged) == 2 and len(split) > 4, (merged, len(split))
slip = merged[0]
assert abs(slip[2] - tilt_ke[(t > 30) & (t < 50)].max()) < 1e-15 and 18.5 + 0.025 * 35 < slip[0] < slip[1] < 18.5 + 0.025 * 45, slip
first = t[t > 80 + 2 * np.log(1e3)][0]
assert abs(re_.last_crossing(tilt, 1e-5) - (18.5 + 0.025 * first)) < 1e-9 and re_.last_crossing(tilt, 1e-2) is None
assert abs(merged[1][0] - (18.5 + 0.025 * first)) < 1e-9
print(f"tilt: the rung-down slip is one run merged ({len(split)} unmerged), the start's crossing at the closed form's row")

lines = re_.report([("low", low), ("tilt", tilt)], [1e-2, 1e-3], [19.5], 0.01, 1e-5, 1.5)
text = "\n".join(lines)
assert "lowering at 0.02 deg/tau" in text and "theta_r in (17.000, 17.002]" in text and "outcome stopped" in text, text
assert "tilt at 0.025 deg/tau" in text and "theta_m in (20.850, 20.852]" in text and "1e-2: -" not in text and "0.01: -" in text, text
write(f"{tmp}/staged.h5", t, 18.5 + 0 * t, tilt_ke, 0, {}, "stopped", ramp=False)
with h5py.File(f"{tmp}/plain.h5", "w") as f:
    f["x"] = 1
PY
/usr/bin/python3 "$scripts/repose_ramp_events.py" low="$tmp/low.h5" tilt="$tmp/tilt.h5" --at 19.5,19 --out "$tmp/events.txt" > "$tmp/events.log"
grep -q "^low  at 19.5  rows 9" "$tmp/events.txt" && grep -q "^tilt  above 1e-05" "$tmp/events.txt" || { echo "no report"; cat "$tmp/events.log"; exit 1; }
refused "has no ramp stage" repose_ramp_events.py s="$tmp/staged.h5" --out "$tmp/no1.txt"
refused "is not a \`repose sweep\` output" repose_ramp_events.py p="$tmp/plain.h5" --out "$tmp/no2.txt"
refused "is not a comma-separated list" repose_ramp_events.py low="$tmp/low.h5" --levels 1e-3,x --out "$tmp/no3.txt"
refused "must not be negative" repose_ramp_events.py low="$tmp/low.h5" --tol -1 --out "$tmp/no4.txt"
refused "is not LABEL=FILE.h5" repose_ramp_events.py "$tmp/low.h5" --out "$tmp/no5.txt"
! ls "$tmp" | grep -q "^no[12345]" || { echo "a refused run wrote a file"; ls "$tmp"; exit 1; }
echo "ramp events ok"
