#!/usr/bin/env bash
# The analysis results of one chute run on Serial and on OpenMP (2 threads) agree to reduction
# rounding: every /analysis dataset within a relative 1e-9 (P(f) counts exactly), /thermo too.
#   test_backends_agree.sh REPOSE_BINARY
set -euo pipefail
repose=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/chute.toml" <<TOML
[scene]
lx = 8.0
ly = 5.0
n_flowing = 400
[run]
steps = 60000
thermo_every = 20000
[analysis]
correlate_every = 50
force_every = 50
pf_every = 500
profile_every = 500
network_every = 30000
TOML
for backend in serial openmp; do
  OMP_NUM_THREADS=2 OMP_PROC_BIND=false "$repose" run "$tmp/chute.toml" --set run.backend=\"$backend\" \
    --set output.file=\"$tmp/$backend.h5\" > "$tmp/$backend.log" 2>&1 || { cat "$tmp/$backend.log"; exit 1; }
done
/usr/bin/python3 - "$tmp/serial.h5" "$tmp/openmp.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
checked = 0
for n in names:
    if not (n.startswith("analysis/") or n.startswith("thermo/")):
        continue
    x, y = a[n][()], b[n][()]
    assert x.shape == y.shape, (n, x.shape, y.shape)
    assert np.allclose(x, y, rtol=1e-9, atol=1e-12 * max(1.0, float(np.abs(x).max(initial=0.0)))), (n, np.abs(x - y).max())
    checked += 1
for must in ["analysis/msd/z", "analysis/vacf/z", "analysis/force_correlation/total", "analysis/pf/overall",
             "analysis/profiles/stress", "analysis/network/step_60000/normal_force"]:
    assert must in a, must
assert a["analysis/msd/z"].shape[0] > 30
assert a["analysis/network/step_60000/normal_force"].shape[0] > 50
assert a["analysis/force_correlation/total"][1] > 0.1
print(f"{checked} datasets agree between Serial and OpenMP")
PY
