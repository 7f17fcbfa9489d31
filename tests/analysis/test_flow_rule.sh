#!/usr/bin/env bash
# The flow-rule fit (scripts/repose_flow_rule.py) against its closed form: sweep outputs made with
# h5py for piles of known height whose stop angles follow Pouliquen's law exactly (theta_1 = 20,
# theta_2 = 30 deg, L = 6 d) must give those parameters back (to 1e-3 deg, 1e-3 d), and the
# heights measured from the profiles must be the piles'; with 0.1 deg of seeded noise on the
# angles the fitted parameters must lie within 4 of their quoted standard errors.
#   test_flow_rule.sh SCRIPT_DIR
set -euo pipefail
scripts=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py, numpy as np
tmp = sys.argv[1]
t1, t2, L = np.tan(np.radians(20.0)), np.tan(np.radians(30.0)), 6.0
rng = np.random.default_rng(7)
for case, noise in (("exact", 0.0), ("noisy", 0.1)):
    for k, h in enumerate([3.0, 6.0, 10.0, 16.0, 25.0, 40.0]):
        theta = np.degrees(np.arctan(t1 + (t2 - t1) / (1 + h / L))) + noise * rng.standard_normal()
        half = 0.1 if noise else 0.005
        with h5py.File(f"{tmp}/{case}_{k}.h5", "w") as f:
            sw = f.create_group("sweep")
            sw.attrs["theta_r_lo"], sw.attrs["theta_r_hi"] = theta - half, theta + half
            for s, outcome in ((0, "steady"), (1, "stopped")):
                st = sw.create_group(f"stage_{s}")
                st.attrs["outcome"] = outcome
                z = np.arange(0.5, 60.0, 1.0)
                phi = np.where(z < h, 0.58, 0.0)  # a pile of height h (bins of 1 d)
                st["analysis/profiles/z"] = z
                st["analysis/profiles/packing_fraction"] = phi
PY
/usr/bin/python3 "$scripts/repose_flow_rule.py" "$tmp"/exact_*.h5 --out "$tmp" --stem exact > "$tmp/exact.log"
/usr/bin/python3 "$scripts/repose_flow_rule.py" "$tmp"/noisy_*.h5 --out "$tmp" --stem noisy > "$tmp/noisy.log"
/usr/bin/python3 - "$tmp" <<'PY'
import re, sys
tmp = sys.argv[1]
def fitted(stem):
    text = open(f"{tmp}/{stem}.txt").read()
    m = re.search(r"theta_1 = (\S+) \+- (\S+) deg, theta_2 = (\S+) \+- (\S+) deg, L = (\S+) \+- (\S+) d", text)
    rows = [list(map(float, l.split())) for l in text.splitlines() if not l.startswith("#")]
    return [float(v) for v in m.groups()], rows
(a1, e1, a2, e2, l, el), rows = fitted("exact")
assert abs(a1 - 20) < 1e-3 and abs(a2 - 30) < 1e-3 and abs(l - 6) < 1e-3, (a1, a2, l)
assert [round(r[0], 9) for r in rows] == [3.0, 6.0, 10.0, 16.0, 25.0, 40.0], rows
(b1, f1, b2, f2, m, fm), _ = fitted("noisy")
for got, want, err in ((b1, 20, f1), (b2, 30, f2), (m, 6, fm)):
    assert abs(got - want) < 4 * err, (got, want, err)
print(f"exact: theta_1 {a1}, theta_2 {a2}, L {l}; noisy: {b1} +- {f1}, {b2} +- {f2}, {m} +- {fm}")
PY
ls "$tmp"/exact.png "$tmp"/noisy.pdf > /dev/null
