#!/usr/bin/env bash
# `repose run` under mpirun: a chute on 2 ranks writes one output file (parallel HDF5, each rank
# its own particles) whose particle frames and final particles are bitwise those of the same run
# on one process, and whose in-situ analysis results (every /analysis dataset) agree with it to
# reduction rounding (relative 1e-9; F(t) bit for bit), its MSD, C(t) and F(t) stores shared out
# over the ranks (rank 0 holding half); its checkpoint, written on 2 ranks, continues on
# one process (and one written on one process continues on 3 ranks) to the same end, bit for bit;
# stopped by SIGUSR1 through mpirun, it checkpoints on every rank at one step and resumes; the
# 2-rank log times the sample gather.
#   test_mpi_run.sh REPOSE_BINARY MPIEXEC [MPIEXEC_FLAGS...]
set -euo pipefail
repose=$1; shift
mpiexec=("$@")
tmp=$(mktemp -d)
source "$(dirname "$0")/signal_when.sh"
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/run.toml" <<TOML
[scene]
lx = 12.0
ly = 6.0
n_flowing = 1200
initial_speed = 1.0
[run]
steps = 3000
thermo_every = 500
[output]
snapshot_every = 1000
[analysis]
correlate_every = 50
msd_thin_level = 2
msd_thin = 7
force_every = 50
pf_every = 500
profile_every = 500
network_every = 1500
TOML
export OMP_NUM_THREADS=1 OMP_PROC_BIND=false
"$repose" run "$tmp/run.toml" --set output.file=\"$tmp/one.h5\" > "$tmp/one.log" 2>&1 || { cat "$tmp/one.log"; exit 1; }
"${mpiexec[@]}" -np 2 "$repose" run "$tmp/run.toml" --set output.file=\"$tmp/two.h5\" > "$tmp/two.log" 2>&1 || { cat "$tmp/two.log"; exit 1; }
grep -q "2 MPI ranks" "$tmp/two.log" || { echo "the 2-rank log does not name its decomposition"; cat "$tmp/two.log"; exit 1; }
grep -q "analysis time:.* gather [0-9.]* s;" "$tmp/two.log" || { echo "the 2-rank log does not time the sample gather"; cat "$tmp/two.log"; exit 1; }
(( $(grep -c "shared out over 2 MPI ranks by particle id" "$tmp/two.log") == 2 )) || { echo "MSD, C(t) and F(t) are not shared out"; cat "$tmp/two.log"; exit 1; }
# Rank 0 holds half the MSD and C(t) store: its 600 particles' levels 0 and 1 (20 x 12 bytes and
# 24 of origins each) and 86 of the 172 rows of the 13 levels thinned to 1 in 7 (4 x 12 bytes
# each): (600 x 264 + 86 x 624) / 1200 = 176 bytes per particle of the scene.
grep -q "correlator memory per flowing particle of the scene, held by rank 0 of 2: msd+vacf 176 B" "$tmp/two.log" ||
  { echo "rank 0 does not hold half the store"; cat "$tmp/two.log"; exit 1; }
# Half the run on 2 ranks, the rest on one process; half on one process, the rest on 3 ranks.
"${mpiexec[@]}" -np 2 "$repose" run "$tmp/run.toml" --set run.steps=1500 --set output.file=\"$tmp/a.h5\" > "$tmp/a1.log" 2>&1 || { cat "$tmp/a1.log"; exit 1; }
"$repose" run "$tmp/run.toml" --resume --set output.file=\"$tmp/a.h5\" > "$tmp/a2.log" 2>&1 || { cat "$tmp/a2.log"; exit 1; }
"$repose" run "$tmp/run.toml" --set run.steps=1500 --set output.file=\"$tmp/b.h5\" > "$tmp/b1.log" 2>&1 || { cat "$tmp/b1.log"; exit 1; }
"${mpiexec[@]}" -np 3 "$repose" run "$tmp/run.toml" --resume --set output.file=\"$tmp/b.h5\" > "$tmp/b2.log" 2>&1 || { cat "$tmp/b2.log"; exit 1; }
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py, numpy as np
tmp = sys.argv[1]
def final(name):
    with h5py.File(f"{tmp}/{name}.h5", "r") as f:
        g = f["particles/final"]
        order = np.argsort(g["id"][...])
        ranks = f.attrs["mpi_ranks"]
        return {k: g[k][...][order] for k in ("position", "velocity", "angular_velocity")}, ranks
def frames(name):
    with h5py.File(f"{tmp}/{name}.h5", "r") as f:
        return f["particles/all/position/value"][...], f["particles/all/id"][...]
ref, r1 = final("one")
(x1, id1), (x2, id2) = frames("one"), frames("two")
assert x1.shape == x2.shape == (3, len(id1), 3), (x1.shape, x2.shape)
assert np.array_equal(id1, id2) and np.array_equal(x1.view(np.uint64), x2.view(np.uint64)), "frames differ"
print(f"two: {x2.shape[0]} particle frames bitwise equal to the one-process run")
assert r1 == 1, r1
for name, ranks in (("two", 2), ("a", 1), ("b", 3)):
    got, r = final(name)
    assert r == ranks, (name, r)
    for k in ref:
        if not np.array_equal(ref[k].view(np.uint64), got[k].view(np.uint64)):
            bad = np.argwhere(ref[k] != got[k])[0]
            sys.exit(f"{name}: {k} differs from the one-process run at row {bad}")
    print(f"{name} ({ranks} rank(s) at the end): final particles bitwise equal to the one-process run")
    with h5py.File(f"{tmp}/one.h5", "r") as a, h5py.File(f"{tmp}/{name}.h5", "r") as b:
        names = []
        a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) and n.startswith("analysis/") else None)
        assert len(names) > 20, names
        for n in names:
            assert n in b, (name, n, "missing")
            x, y = a[n][()], b[n][()]
            assert x.shape == y.shape, (name, n, x.shape, y.shape)
            assert np.allclose(x, y, rtol=1e-9, atol=1e-12 * max(1.0, float(np.abs(x).max(initial=0.0)))), (name, n, np.abs(x - y).max())
            # F(t)'s integer sums, added over the ranks, are the one-process sums.
            assert not n.startswith("analysis/force_correlation/") or np.array_equal(x, y), (name, n, "not bit for bit")
    print(f"{name}: {len(names)} /analysis datasets agree with the one-process run")
PY
# A new run from this run's state, replicated 2 x 1 (scene.kind = "state"): on 2 ranks the same
# final particles, bit for bit, as on one process.
state=(--set 'scene.kind="state"' --set "scene.state_file=\"$tmp/one.h5.checkpoint\"" --set scene.replicate_x=2
       --set run.steps=500 --set analysis.enabled=false)
"$repose" run "$tmp/run.toml" "${state[@]}" --set output.file=\"$tmp/s1.h5\" > "$tmp/s1.log" 2>&1 || { cat "$tmp/s1.log"; exit 1; }
"${mpiexec[@]}" -np 2 "$repose" run "$tmp/run.toml" "${state[@]}" --set output.file=\"$tmp/s2.h5\" > "$tmp/s2.log" 2>&1 || { cat "$tmp/s2.log"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/same_final.py" "$tmp/s1.h5" "$tmp/s2.h5" "state scene replicated 2 x 1: on 2 ranks as on one process"
# SIGUSR1 to mpirun (forwarded to every rank): all ranks stop at one thermo line with a
# checkpoint and exit 128 + 10; resumed on 2 ranks, the run ends with the one-process run's final
# particles, bit for bit.
long=(--set run.steps=12000)
"$repose" run "$tmp/run.toml" "${long[@]}" --set output.file=\"$tmp/u1.h5\" > "$tmp/u1.log" 2>&1 || { cat "$tmp/u1.log"; exit 1; }
"${mpiexec[@]}" -np 2 "$repose" run "$tmp/run.toml" "${long[@]}" --set output.file=\"$tmp/u2.h5\" > "$tmp/u2.log" 2>&1 &
pid=$!
signal_when "KE/N" "$tmp/u2.log" USR1
[[ $rc -eq 138 ]] || { echo "SIGUSR1: exit $rc, not 138"; cat "$tmp/u2.log"; exit 1; }
(( $(grep -c "stopped by SIGUSR1 at step" "$tmp/u2.log") == 1 )) || { echo "not one stop message"; cat "$tmp/u2.log"; exit 1; }
"${mpiexec[@]}" -np 2 "$repose" run "$tmp/run.toml" "${long[@]}" --resume --set output.file=\"$tmp/u2.h5\" >> "$tmp/u2.log" 2>&1 || { cat "$tmp/u2.log"; exit 1; }
[[ ! -e $tmp/u2.h5.partial ]] || { echo "the stopped attempt's partial output was left behind"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/same_final.py" "$tmp/u1.h5" "$tmp/u2.h5" "stopped by SIGUSR1 on 2 ranks and resumed: as one process uninterrupted"
# A wrong grid is refused with the key named, and the job stops with the configuration exit code.
set +e
"${mpiexec[@]}" -np 2 "$repose" run "$tmp/run.toml" --set parallel.px=3 --set parallel.py=1 > "$tmp/bad.log" 2>&1
code=$?
set -e
[[ $code -eq 2 ]] || { echo "a 3 x 1 grid on 2 ranks was accepted"; exit 1; }
grep -q "parallel.px" "$tmp/bad.log" || { echo "the refusal does not name the grid"; cat "$tmp/bad.log"; exit 1; }
echo "a 3 x 1 grid on 2 ranks is refused (exit $code)"
# Subdomains thinner than the interaction range plus skin (6 / 4 = 1.5 < 2 x 0.5 + 1.0) are refused.
set +e
"${mpiexec[@]}" -np 4 "$repose" run "$tmp/run.toml" --set parallel.px=1 --set parallel.py=4 --set run.skin=1.0 > "$tmp/thin.log" 2>&1
code=$?
set -e
[[ $code -ne 0 ]] || { echo "subdomains 1.5 wide with a range of 2 were accepted"; exit 1; }
grep -q "below the interaction range plus skin" "$tmp/thin.log" || { echo "the refusal does not say why"; cat "$tmp/thin.log"; exit 1; }
echo "subdomains thinner than the interaction range are refused (exit $code)"
