#!/usr/bin/env bash
# The oscillation period and wave speed of scripts/repose_period.py against outputs made with
# h5py whose z(t) is a known sinusoid (period 0.7 tau, on a quadratic drift, with noise) over a
# pile of known height (25 d): T within 0.5%, h exact, c = 4 h / T and c / sqrt(k_n) with the
# configuration's k_n, the band amplitude within 3% of the sinusoid's 0.3 (the white noise of rms
# 0.1 adds ~0.01 in the band), the total rms that of sinusoid and noise, the undamped mode's
# coherence time only the lower bound the record gives; a file without profiles is refused with a
# message and a non-zero exit.
#   test_period.sh SCRIPT_DIR
source "$(dirname "$0")/lib.sh"
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py, numpy as np
tmp = sys.argv[1]
rng = np.random.default_rng(3)
t = np.arange(0.0, 40.0, 0.01)
z = 3.0 + 0.3 * np.sin(2 * np.pi * t / 0.7 + 0.4) + 0.02 * t - 4e-4 * t ** 2 + 0.1 * rng.standard_normal(len(t))
for name, profiles in (("run", True), ("bare", False)):
    with h5py.File(f"{tmp}/{name}.h5", "w") as f:
        f.attrs["config"] = "[contact]\nkn = 5.0e5\n"
        f["thermo/time"], f["thermo/z_all"] = t, z
        if profiles:
            zb = np.arange(-2.5, 60.0, 1.0)
            f["analysis/profiles/z"] = zb
            f["analysis/profiles/packing_fraction"] = np.where((zb > 0) & (zb < 25.0), 0.58, 0.0)
PY
out=$(/usr/bin/python3 "$scripts/repose_period.py" "$tmp/run.h5" --after 5)
echo "$out"
/usr/bin/python3 - "$out" <<'PY'
import sys
row = sys.argv[1].splitlines()[1].split()
kn, h, period, c, ratio, amplitude, rms, tau_mode, q, resolved = map(float, row[1:])
# A sinusoid that does not decay: the 35 tau after --after give only the bound 35 / (4 pi).
assert resolved == 0 and abs(tau_mode / (35 / (4 * 3.141592653589793)) - 1) < 1e-3, (tau_mode, resolved)
assert abs(amplitude / 0.3 - 1) < 0.03, amplitude
assert abs(rms / (0.3 ** 2 / 2 + 0.1 ** 2) ** 0.5 - 1) < 0.03, rms
assert kn == 5e5, kn
assert abs(h - 25.0) < 1e-9, h
assert abs(period / 0.7 - 1) < 5e-3, period
assert abs(c / (4 * h / period) - 1) < 1e-3 and abs(ratio / (c / kn ** 0.5) - 1) < 1e-3, (c, ratio)
PY
refused "needs /thermo and /analysis/profiles" repose_period.py "$tmp/bare.h5"
echo "period ok"
