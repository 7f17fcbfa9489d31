#!/usr/bin/env bash
# scripts/repose_pile.py against states made with h5py whose answers are known: a simple
# tetragonal lattice (in-plane spacing 0.98, vertical 0.97, 16 layers) on a frozen layer in a
# periodic 5.88 x 5.88 plane, plus one loose sphere above it. z and z_all from counting the
# lattice's bonds; the rattler fraction (the loose sphere); phi against a fine quadrature of the
# spheres' cross-sections over the window the script chose, and against the lattice's (pi/6)/(a^2 c);
# the height within half a slab of the top layer's top; KE/N; the mobilisation from springs set to
# 0.3 (in-plane), 1 (vertical bonds) and 0.95 (bonds to the base) of mu k_n delta with the k_n, k_t
# and mu of the configuration the file carries (not the defaults), a spring of a pair out of contact
# ignored; the table file; a missing group and a pile too shallow for a bulk refused.
#   test_pile.sh SCRIPT_DIR
source "$(dirname "$0")/lib.sh"
/usr/bin/python3 - "$tmp" <<'PY'
import sys, h5py, numpy as np
tmp = sys.argv[1]
a, c, m, layers = 0.98, 0.97, 6, 16
kn, kt, mu = 1.0e5, 3.0e4, 0.4
def write(name, layers):
    ix, iy = np.meshgrid(np.arange(m), np.arange(m), indexing="ij")
    cols = []
    for k in range(layers + 1):  # layer 0 frozen
        cols.append(np.column_stack([ix.ravel() * a, iy.ravel() * a, np.full(m * m, k * c), np.full(m * m, k == 0)]))
    cols.append([[0.5 * a, 0.5 * a, layers * c + 3.0, 0]])  # the loose sphere
    p = np.vstack(cols)
    n = len(p)
    x, flag = p[:, :3], p[:, 3].astype(np.int64)
    gid = np.arange(n, dtype=np.int64) + 100
    v = np.zeros((n, 3)); v[:, 0] = 0.01  # KE/N = 5e-5 with m = 1
    site = lambda i, j, k: k * m * m + (i % m) * m + (j % m)
    pairs, shear = [], []
    def spring(s, t, frac, overlap, axis):
        xi = np.zeros(3); xi[axis] = frac * mu * kn * overlap / kt
        pairs.append([gid[s], gid[t]]); shear.append(xi)
    for k in range(layers + 1):
        for i in range(m):
            for j in range(m):
                s = site(i, j, k)
                if k > 0:
                    spring(s, site(i + 1, j, k), 0.3, 1 - a, 1)
                    spring(s, site(i, j + 1, k), 0.3, 1 - a, 0)
                    spring(s, site(i, j, k - 1), 1.0 if k > 1 else 0.95, 1 - c, 0)
    pairs.append([gid[-1], gid[0]]); shear.append([0.1, 0, 0])  # out of contact: ignored
    with h5py.File(f"{tmp}/{name}.h5", "w") as f:
        f.attrs["config"] = f"[contact]\nkn = {kn}\nkt = {kt}\nmu = {mu}\n"
        g = f.create_group("engine")
        g["x"], g["v"], g["flag"], g["gid"] = x, v, flag, gid
        g["radius"], g["mass"] = np.full(n, 0.5), np.ones(n)
        g["history_pairs"], g["history_shear"] = np.array(pairs, np.int64), np.array(shear)
        f["scene/box"] = np.array([[0, 0, 0], [m * a, m * a, 0]])
write("lattice", layers)
write("shallow", 3)
PY
out=$(/usr/bin/python3 "$scripts/repose_pile.py" "$tmp/lattice.h5" --out "$tmp/table.txt")
echo "$out"
/usr/bin/python3 - "$out" "$tmp" "$scripts" <<'PY'
import sys, numpy as np
out, tmp, scripts = sys.argv[1:]
sys.path.insert(0, scripts)
import repose_pile
a, c, m, layers = 0.98, 0.97, 6, 16
row = out.splitlines()[1].split()
assert row[0].endswith("lattice.h5") and open(f"{tmp}/table.txt").read() == out + "\n"
r = repose_pile.describe(f"{tmp}/lattice.h5", "/engine")
n = m * m * layers + 1
bonds = 2 * m * m * layers + m * m * (layers - 1)  # in-plane, vertical between flowing layers
assert r["n"] == n and int(row[1]) == n
assert abs(r["z"] - 2 * bonds / n) < 1e-12 and abs(r["z_all"] - (2 * bonds + m * m) / n) < 1e-12, (r["z"], r["z_all"])
assert abs(r["rattlers"] - 1 / n) < 1e-12, r["rattlers"]
assert abs(r["ke"] - 0.5 * 0.01 ** 2) < 1e-15, r["ke"]
# the surface: within half a slab of the top layer's top, seen from the frozen layer's centres
assert abs(r["h"] - (layers * c + 0.5)) <= 0.125 + 1e-9, r["h"]
# phi: the cross-sections integrated by the midpoint rule over the script's window
top = r["h"] - 4.0
zs = np.linspace(4.0, top, 200001); zs = 0.5 * (zs[1:] + zs[:-1])
centres = np.arange(layers + 1) * c
area = np.clip(0.25 - (zs[:, None] - centres[None, :]) ** 2, 0, None).sum(axis=1) * np.pi * m * m
phi = area.mean() / (m * a) ** 2
assert abs(r["phi"] - phi) < 1e-6, (r["phi"], phi)
assert abs(r["phi"] / (np.pi / 6 / (a * a * c)) - 1) < 0.01, r["phi"]
# mobilisation: in-plane 0.3, vertical 1.0, base bonds 0.95 of the limit
inplane, vertical, base = 2 * m * m * layers, m * m * (layers - 1), m * m
total = inplane + vertical + base
assert r["contacts"] == total, r["contacts"]
assert abs(r["mob"] - (0.3 * inplane + vertical + 0.95 * base) / total) < 1e-9, r["mob"]
assert abs(r["mob90"] - (vertical + base) / total) < 1e-12 and abs(r["sliding"] - vertical / total) < 1e-12
PY
refused "has no state group /sweep_progress/rest" repose_pile.py "$tmp/lattice.h5" --group /sweep_progress/rest
refused "no bulk to measure phi in" repose_pile.py "$tmp/shallow.h5"
echo "pile ok"
