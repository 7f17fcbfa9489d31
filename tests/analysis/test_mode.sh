#!/usr/bin/env bash
# scripts/repose_mode.py (the elastic mode's coherence time, in STEM_stages.txt and the tau_c
# figure) against the process it models: x(t) of a noise-driven damped oscillator, sampled exactly
# (the one-step transition and noise covariance of the linear SDE, Van Loan's matrix exponential)
# every 0.1 tau for 92 tau, as a stage's z(t), with 30% white noise on top. With w0 = 8.2 and
# g = 1 (tau_mode = 2), over 30 independent records: the mean fit lies within 3 standard errors of
# 2, the errors the fit reports match the spread of the fits within 25%, the period is
# 2 pi / sqrt(w0^2 - g^2 / 4) within 0.5%. With tau_mode = 50, longer than the record can
# resolve, 9 records in 10 or more report no value but the bound D / (4 pi), which lies below
# 50; records of 1840 tau resolve it again (8 of them: their mean within 3 standard errors of 50).
# A record shorter than 20 periods gives no fit.
#   test_mode.sh SCRIPT_DIR
set -euo pipefail
/usr/bin/python3 - "$1" "$(dirname "$0")" <<'PY'
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
sys.path.insert(0, sys.argv[2])
from repose_mode import fit_mode
from oscillator import oscillator


rng = np.random.default_rng(2026)
t = 0.1 * np.arange(920)
fits = [fit_mode(t, oscillator(1.0, 8.2, 0.1, len(t), rng)) for _ in range(30)]
tau = np.array([f["tau"] for f in fits])
err = np.array([f["tau_err"] for f in fits])
period = np.array([f["period"] for f in fits])
assert all(f["resolved"] for f in fits)
assert abs(tau.mean() - 2.0) < 3 * tau.std() / np.sqrt(len(tau)), (tau.mean(), tau.std())
assert abs(err.mean() / tau.std() - 1) < 0.25, (err.mean(), tau.std())
assert abs(period.mean() / (2 * np.pi / np.sqrt(8.2 ** 2 - 0.25)) - 1) < 0.005, period.mean()
print(f"tau_mode 2: fits {tau.mean():.3f} +- {tau.std():.3f} (mean reported error {err.mean():.3f}), period {period.mean():.4f}")

long_lived = [fit_mode(t, oscillator(2 / 50, 8.2, 0.1, len(t), rng)) for _ in range(20)]
bound = (t[-1] - t[0]) / (4 * np.pi)
unresolved = [f for f in long_lived if not f["resolved"]]
assert len(unresolved) >= 18, [f["tau"] for f in long_lived]
assert all(f["tau"] == bound and np.isnan(f["tau_err"]) for f in unresolved) and bound < 50
t_long = 0.1 * np.arange(18400)
long_fits = [fit_mode(t_long, oscillator(2 / 50, 8.2, 0.1, len(t_long), rng)) for _ in range(8)]
tau_long = np.array([f["tau"] for f in long_fits])
assert all(f["resolved"] for f in long_fits)
assert abs(tau_long.mean() - 50) < 3 * tau_long.std() / np.sqrt(len(tau_long)), tau_long
print(f"tau_mode 50: {len(unresolved)} of 20 records of 92 tau give the bound {bound:.2f}; "
      f"8 of 1840 tau give {tau_long.mean():.1f} +- {tau_long.std():.1f}")

assert fit_mode(t[:150], oscillator(1.0, 8.2, 0.1, 150, rng)) is None  # 15 tau: under 20 periods
print("mode fit ok")
PY
