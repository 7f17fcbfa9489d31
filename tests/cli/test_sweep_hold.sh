#!/usr/bin/env bash
# `repose sweep` with sweep.hold = true (a hold: one stage at theta_start of max_windows windows,
# never judged steady) on the small chute of test_sweep. Its truth is the protocol it replaces:
# a sweep whose stage cannot be judged steady (min_windows = max_windows, steady_tolerance 1e-9)
# and so runs its full length. The hold must write that sweep's first stage bit for bit (thermo
# rows and every window's profiles), even with a steady_tolerance under which any stage is
# steady. It must end there (one stage, no theta_r) whatever theta_end is, and log so. Its
# checkpoint's /sweep_progress/flowing is the stage's end state, and a second hold (of 2 windows, fewer than the file's min_windows, which a hold ignores) starts from
# it. A hold with sweep.raise_from is refused, naming the key, with nothing written.
#   test_sweep_hold.sh REPOSE_BINARY
set -euo pipefail
repose=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$(dirname "$0")/small_sweep.toml" "$tmp/sweep.toml"
export OMP_NUM_THREADS=2 OMP_PROC_BIND=false
four=(--set sweep.min_windows=4 --set sweep.max_windows=4)
"$repose" sweep "$tmp/sweep.toml" "${four[@]}" --set sweep.steady_tolerance=1e-9 --set sweep.theta_end=18.0 \
  --set output.file=\"$tmp/full.h5\" > "$tmp/full.log" 2>&1 || { cat "$tmp/full.log"; exit 1; }
"$repose" sweep "$tmp/sweep.toml" "${four[@]}" --set sweep.hold=true --set sweep.steady_tolerance=10 \
  --set sweep.theta_end=30.0 --set output.file=\"$tmp/hold.h5\" > "$tmp/hold.log" 2>&1 || { cat "$tmp/hold.log"; exit 1; }
grep -q "^sweep: a hold (sweep.hold): one stage at theta = 24 deg of 4 windows" "$tmp/hold.log" &&
  grep -q "^hold: done at 24.000 deg (window limit)" "$tmp/hold.log" &&
  grep -q "^held at 24.000 deg; wrote $tmp/hold.h5" "$tmp/hold.log" && ! grep -q "theta_r in" "$tmp/hold.log" || { echo "hold: log lines missing"; cat "$tmp/hold.log"; exit 1; }
/usr/bin/python3 - "$tmp/full.h5" "$tmp/hold.h5" "$tmp/hold.h5.checkpoint" <<'PY'
import sys, h5py, numpy as np
full, hold, ck = (h5py.File(p, "r") for p in sys.argv[1:4])
assert list(hold["sweep/theta"][()]) == [24.0] and list(hold["sweep/outcome"][()]) == [3], hold["sweep/outcome"][()]
assert hold["sweep"].attrs["theta_r_lo"] == 0 and hold["sweep"].attrs["theta_r_hi"] == 0
assert len(full["sweep/theta"][()]) == 2, full["sweep/theta"][()]  # the reference went on to 18 deg
a, b = full["sweep/stage_0"], hold["sweep/stage_0"]
def datasets(g):
    out = {}
    g.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
    return out
da, db = datasets(a), datasets(b)
assert da.keys() == db.keys(), set(da) ^ set(db)
same = [n for n in da if np.array_equal(da[n], db[n])]
assert len(same) == len(da), sorted(set(da) - set(same))[:5]
assert len(b["windows"]) == 4
last = ck["sweep_progress/flowing"]
flowing = last["flag"][()] == 0
ke = 0.5 * (last["mass"][()][flowing, None] * last["v"][()][flowing] ** 2).sum() / flowing.sum()
ke_row = b["thermo/ke_trans"][()][-1]
assert abs(ke / ke_row - 1) < 1e-9, (ke, ke_row)  # the state at the stage's last thermo row
print(f"hold: stage 0 the same as the full-length sweep's, {len(da)} datasets bit for bit; the checkpoint's "
      f"end state has the last row's KE/N {ke:.6e}")
PY
"$repose" sweep "$tmp/sweep.toml" --set sweep.hold=true --set sweep.max_windows=2 --set sweep.theta_start=23 \
  --set scene.kind=\"state\" --set scene.state_file=\"$tmp/hold.h5.checkpoint\" \
  --set scene.state_group=\"/sweep_progress/flowing\" --set output.file=\"$tmp/next.h5\" > "$tmp/next.log" 2>&1 ||
  { cat "$tmp/next.log"; exit 1; }
grep -q "^hold: done at 23.000 deg (window limit)" "$tmp/next.log" || { echo "next hold: no end line"; tail -3 "$tmp/next.log"; exit 1; }
if "$repose" sweep "$tmp/sweep.toml" --set sweep.hold=true --set sweep.raise_from=10 --set output.file=\"$tmp/bad.h5\" \
  > "$tmp/bad.log" 2>&1; then echo "hold with raise_from accepted"; exit 1; fi
grep -q "'sweep.hold'.*cannot be combined with sweep.raise_from" "$tmp/bad.log" && ! ls "$tmp" | grep -q "^bad.h5" ||
  { echo "hold with raise_from: wrong refusal"; cat "$tmp/bad.log"; ls "$tmp"; exit 1; }
echo "test_sweep_hold: passed"
