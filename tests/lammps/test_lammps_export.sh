#!/usr/bin/env bash
# `repose export` read back by LAMMPS itself (Debian's lmp): a flowing chute's checkpoint as a
# data file and its particle frames as a dump. LAMMPS' read_data must give every atom's id, type,
# radius, position, image, velocity and spin to the last bit and its mass to round-off (LAMMPS
# derives it from diameter and density); `rerun` of the dump must give every frame's positions,
# images and velocities to the last bit. Bad requests exit non-zero naming the file.
#   test_lammps_export.sh REPOSE_BINARY LMP_BINARY CHECK_INPUT
set -euo pipefail
repose=$1
lmp=$2
check_in=$(realpath "$3")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/chute.toml" <<TOML
[scene]
lx = 6.0
ly = 5.0
n_flowing = 120
[gravity]
theta = 30.0
[run]
steps = 40000
thermo_every = 5000
[output]
file = "$tmp/chute.h5"
snapshot_every = 10000
TOML
OMP_PROC_BIND=false "$repose" run "$tmp/chute.toml" > "$tmp/run.log" 2>&1 || { cat "$tmp/run.log"; exit 1; }
"$repose" export "$tmp/chute.h5.checkpoint" --lammps-data "$tmp/chute.data" > "$tmp/data.log"
"$repose" export "$tmp/chute.h5" --lammps-dump "$tmp/chute.dump" > "$tmp/dump.log"
grep -q "tangential springs not written" "$tmp/data.log" || { echo "export did not say the springs stay behind"; cat "$tmp/data.log"; exit 1; }
grep -q "4 frames" "$tmp/dump.log" || { echo "dump: expected 4 frames"; cat "$tmp/dump.log"; exit 1; }
(cd "$tmp" && "$lmp" -log none -screen none -var data chute.data -var dump chute.dump -var out lmp -in "$check_in") \
  || { echo "LAMMPS could not read the exported files"; exit 1; }
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py, numpy as np
tmp = sys.argv[1]

def frames(path):
    """LAMMPS dump snapshots: (step, column names, rows sorted by id)."""
    lines = open(path).read().split("\n")
    out, k = [], 0
    while k < len(lines) and lines[k].startswith("ITEM: TIMESTEP"):
        step, n = int(lines[k + 1]), int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        rows = np.array([[float(v) for v in l.split()] for l in lines[k + 9:k + 9 + n]])
        out.append((step, cols, rows[np.argsort(rows[:, 0])]))
        k += 9 + n
    return out

def column(cols, rows, *names):
    return np.stack([rows[:, cols.index(c)] for c in names], axis=1)

with h5py.File(f"{tmp}/chute.h5.checkpoint", "r") as ck:
    e = ck["engine"]
    order = np.argsort(e["gid"][()])
    gid, flag = e["gid"][()][order], e["flag"][()][order]
    x, v, w = e["x"][()][order], e["v"][()][order], e["omega"][()][order]
    radius, mass, image = e["radius"][()][order], e["mass"][()][order], e["image"][()][order]
(_, cols, rows), = frames(f"{tmp}/lmp.data.dump")
assert (column(cols, rows, "id")[:, 0] == gid + 1).all()
assert (column(cols, rows, "type")[:, 0] == np.where(flag != 0, 2, 1)).all()
assert np.array_equal(column(cols, rows, "radius")[:, 0], radius)
assert np.array_equal(column(cols, rows, "x", "y", "z"), x), "positions"
assert np.array_equal(column(cols, rows, "ix", "iy"), image), "images"
assert (image != 0).any(), "no sphere crossed a periodic face: the images are not tested"
assert np.array_equal(column(cols, rows, "vx", "vy", "vz"), v), "velocities"
assert np.array_equal(column(cols, rows, "omegax", "omegay", "omegaz"), w), "spins"
assert (w != 0).any()
rel = np.abs(column(cols, rows, "mass")[:, 0] / mass - 1).max()
assert rel < 1e-14, rel
print(f"data file: {len(gid)} atoms ({int((flag != 0).sum())} frozen) read by LAMMPS bit for bit, mass to {rel:.1e}")

with h5py.File(f"{tmp}/chute.h5", "r") as out:
    a = out["particles/all"]
    steps, ids = a["position/step"][()], a["id"][()]
    pos, vel, img = a["position/value"][()], a["velocity/value"][()], a["image/value"][()]
lmp = frames(f"{tmp}/lmp.rerun.dump")
assert [f[0] for f in lmp] == list(steps), ([f[0] for f in lmp], steps)
for k, (step, cols, rows) in enumerate(lmp):
    assert (column(cols, rows, "id")[:, 0] == ids + 1).all()
    assert np.array_equal(column(cols, rows, "x", "y", "z"), pos[k]), f"positions, frame {k}"
    assert np.array_equal(column(cols, rows, "vx", "vy", "vz"), vel[k]), f"velocities, frame {k}"
    assert np.array_equal(column(cols, rows, "ix", "iy", "iz"), img[k]), f"images, frame {k}"
print(f"dump: {len(lmp)} frames (steps {list(steps)}) read by LAMMPS' rerun bit for bit")
PY
set +e
"$repose" export "$tmp/chute.h5" --lammps-data "$tmp/bad.data" > "$tmp/bad.log" 2>&1; rc1=$?
"$repose" export "$tmp/chute.h5.checkpoint" --lammps-dump "$tmp/bad.dump" >> "$tmp/bad.log" 2>&1; rc2=$?
"$repose" export "$tmp/chute.h5.checkpoint" --group /nowhere --lammps-data "$tmp/bad.data" >> "$tmp/bad.log" 2>&1; rc3=$?
"$repose" export "$tmp/chute.h5.checkpoint" >> "$tmp/bad.log" 2>&1; rc4=$?
set -e
[[ $rc1 -ne 0 && $rc2 -ne 0 && $rc3 -ne 0 && $rc4 -eq 2 ]] || { echo "bad exports: exit $rc1 $rc2 $rc3 $rc4"; cat "$tmp/bad.log"; exit 1; }
grep -q "chute.h5: not a Repose checkpoint" "$tmp/bad.log" && grep -q "no particle frames" "$tmp/bad.log" \
  && grep -q "holds no engine state '/nowhere'" "$tmp/bad.log" && grep -q "give one of --lammps-data and --lammps-dump" "$tmp/bad.log" \
  || { echo "unclear errors"; cat "$tmp/bad.log"; exit 1; }
[[ ! -e $tmp/bad.data && ! -e $tmp/bad.dump ]] || { echo "a refused export left a file"; exit 1; }
echo "lammps export ok"
