#!/usr/bin/env bash
# Checkpoints written before a thermo column existed still resume. old_checkpoint.py cuts a fresh
# checkpoint's rows back to an older width and reseals it; the resumed output then has the missing
# columns of those rows as "not recorded" (vx, vy, vz: NaN; hard: 0, soft) and every other column,
# and the particles, as the uninterrupted run has them, bit for bit:
# - a run's /thermo_rows at 13 columns (before hard) and at 14 (before vx, vy, vz);
# - a sweep's stage rows, /sweep_progress/stage/thermo, at 5 columns (before vx), mid-stage.
#   test_old_checkpoints.sh REPOSE_BINARY
set -euo pipefail
repose=$1
here=$(dirname "$0")
source "$here/sweep_helpers.sh"

cat > "$tmp/run.toml" <<TOML
[scene]
lx = 8.0
ly = 5.0
n_flowing = 400
[run]
steps = 3000
thermo_every = 500
[output]
file = "$tmp/straight.h5"
TOML
"$repose" run "$tmp/run.toml" > "$tmp/straight.log" 2>&1
at=(--set output.file=\"$tmp/first.h5\")
"$repose" run "$tmp/run.toml" "${at[@]}" --set run.steps=2000 > "$tmp/first.log" 2>&1
for width in 13 14; do
  cp "$tmp/first.h5.checkpoint" "$tmp/old$width.checkpoint"
  /usr/bin/python3 "$here/old_checkpoint.py" "$tmp/old$width.checkpoint" /thermo_rows $width
  "$repose" run "$tmp/run.toml" --set output.file=\"$tmp/old$width.h5\" --set output.checkpoint=\"$tmp/old$width.checkpoint\" \
    --resume > "$tmp/old$width.log" 2>&1 || { cat "$tmp/old$width.log"; exit 1; }
done
/usr/bin/python3 - "$tmp/straight.h5" "$tmp/old13.h5" "$tmp/old14.h5" <<'PY'
import sys, h5py, numpy as np
straight = h5py.File(sys.argv[1], "r")
old_rows = 5  # steps 0, 500, ..., 2000 came from the checkpoint
for path in sys.argv[2:]:
    f = h5py.File(path, "r")
    for k in straight["thermo"]:
        a, b = straight["thermo"][k][()], f["thermo"][k][()]
        if k in ("vx", "vy", "vz"):
            assert np.isnan(b[:old_rows]).all() and np.isfinite(a).all(), (path, k, b)
            a, b = a[old_rows:], b[old_rows:]
        assert np.array_equal(a, b), (path, k, a, b)
    for k in ("position", "velocity", "angular_velocity"):
        assert np.array_equal(straight["particles/final"][k][()], f["particles/final"][k][()]), (path, k)
print(f"old run checkpoints: 13 and 14 columns resume; vx, vy, vz not recorded for their {old_rows} rows, the rest bit for bit")
PY

# A sweep's stage rows before vx: a continuous lowering (one stage) killed after its window 1.
cp "$here/small_sweep.toml" "$tmp/sweep.toml"
lower=(--set sweep.theta_start=16 --set sweep.lower_rate=0.5 --set sweep.bisections=0 --set sweep.raise_max=6 --set analysis.enabled=false)
run reference.log "${lower[@]}" --set output.file=\"$tmp/reference.h5\"
"$repose" sweep "$tmp/sweep.toml" "${lower[@]}" --set output.file=\"$tmp/killed.h5\" > "$tmp/killed.log" 2>&1 &
pid=$!
signal_when "window 1 " "$tmp/killed.log" KILL
[[ $rc -ne 0 ]] || { echo "the sweep finished before the kill"; exit 1; }
rows=$(/usr/bin/python3 -c "import h5py,sys; print(h5py.File(sys.argv[1],'r')['sweep_progress/stage/thermo'].shape[0])" "$tmp/killed.h5.checkpoint")
/usr/bin/python3 "$here/old_checkpoint.py" "$tmp/killed.h5.checkpoint" /sweep_progress/stage/thermo 5
run resumed.log "${lower[@]}" --set output.file=\"$tmp/killed.h5\" --resume
/usr/bin/python3 - "$tmp/reference.h5" "$tmp/killed.h5" "$rows" <<'PY'
import sys, h5py, numpy as np
a, b, old_rows = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r"), int(sys.argv[3])
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
for n in names:
    x, y = a[n][()], b[n][()]
    if n.endswith("thermo/vx"):
        assert np.isnan(y[:old_rows]).all() and np.isfinite(x).all(), (n, y[:old_rows + 1])
        x, y = x[old_rows:], y[old_rows:]
    assert np.array_equal(x, y), n
print(f"old sweep checkpoint: stage rows of 5 columns resume mid-stage; vx not recorded for their {old_rows} rows, {len(names)} datasets bit for bit")
PY
for f in reference killed; do
  /usr/bin/python3 -c "import h5py,sys,numpy as np; g=h5py.File(sys.argv[1],'r')['engine']; o=np.argsort(g['gid'][()]); np.save(sys.argv[2], np.concatenate([g[k][()][o].ravel() for k in ('x','v','omega')]))" \
    "$tmp/$f.h5.checkpoint" "$tmp/$f.npy"
done
cmp -s "$tmp/reference.npy" "$tmp/killed.npy" || { echo "old sweep checkpoint: the final particles differ"; exit 1; }
echo "old checkpoints ok"
