"""The structure of a pile at rest, read from a Repose state (a run's checkpoint, a sweep
checkpoint's /sweep_progress/rest, a committed examples/states/ file).

Two piles at the same angle can differ in how they start to flow (theta_m depends on how the pile
was made, docs/results.md); these are the measures that tell such piles apart:
- phi: the packing fraction of the bulk, from the exact volume of every sphere inside horizontal
  slabs of 0.25 d, averaged from 4 d above the highest frozen centre to 4 d below the surface
  (where the slab profile falls below half the bulk's median), +- the slabs' standard deviation;
- z and z_all: overlapping pairs per flowing sphere, without and with the frozen base;
- rattlers: the fraction of flowing spheres with fewer than two contacts;
- mobilisation |f_t| / (mu f_n) of every contact between two spheres (f_n = k_n delta, f_t = k_t
  |xi| from the stored tangential displacement xi: the springs only, the dashpots are left out, so
  a pile must be at rest, KE/N printed beside): its mean, and the fractions above 0.9 and at the
  Coulomb limit (above 0.999). Contacts with the flat wall under the base are not counted.
k_n, k_t (default 2/7 k_n) and mu are read from the configuration the state file carries.
Contacts are found by brute force over the periodic plane with a k-d tree (scipy)."""
import argparse
import os
import sys
import tomllib

import h5py
import numpy as np
from scipy.spatial import cKDTree

SLAB = 0.25      # slab thickness of the packing-fraction profile [d]
MARGIN = 4.0     # bulk window: this far from the base's top and from the surface [d]
SLIDING = 0.999  # mobilisation counted as at the Coulomb limit


def read_state(path, group):
    with h5py.File(path, "r") as f:
        if group not in f or "x" not in f[group]:
            sys.exit(f"repose_pile: {path} has no state group {group} (a checkpoint, or --group /sweep_progress/rest)")
        g = f[group]
        s = {k: g[k][:] for k in ("x", "v", "radius", "mass", "flag", "gid", "history_pairs", "history_shear")}
        s["box"] = f["scene/box"][:]
        config = f.attrs.get("config", b"")
    contact = tomllib.loads(config.decode() if isinstance(config, bytes) else config).get("contact", {})
    kn = float(contact.get("kn", 2.0e5))
    s["kn"], s["kt"], s["mu"] = kn, float(contact.get("kt", 2.0 * kn / 7.0)), float(contact.get("mu", 0.5))
    return s


def contact_pairs(x, radius, box):
    """(i, j, delta) of every overlapping pair i < j, periodic in x and y."""
    lo, hi = box
    lengths = hi[:2] - lo[:2]
    zspan = x[:, 2].max() - x[:, 2].min() + 10.0 * radius.max()
    pos = np.column_stack([np.mod(x[:, :2] - lo[:2], lengths), x[:, 2] - x[:, 2].min()])
    tree = cKDTree(pos, boxsize=[lengths[0], lengths[1], 2.0 * zspan])
    pairs = tree.query_pairs(2.0 * radius.max(), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    d = pos[j] - pos[i]
    d[:, :2] -= lengths * np.round(d[:, :2] / lengths)
    delta = radius[i] + radius[j] - np.linalg.norm(d, axis=1)
    keep = delta > 0
    return i[keep], j[keep], delta[keep]


def slab_volume(zc, r, a, b):
    """Volume of the spheres (centres zc, radii r) between the planes z = a and z = b."""
    lo, hi = np.clip(a - zc, -r, r), np.clip(b - zc, -r, r)
    return np.pi * (r * r * (hi - lo) - (hi ** 3 - lo ** 3) / 3.0)


def packing(s):
    """(phi of the bulk, its slab standard deviation, the surface height, the base's top)."""
    flowing = s["flag"] == 0
    zc, r = s["x"][:, 2], s["radius"]
    area = np.prod(s["box"][1, :2] - s["box"][0, :2])
    base_top = zc[~flowing].max() if (~flowing).any() else zc.min() - r.max()
    edges = np.arange(base_top, zc[flowing].max() + r.max() + SLAB, SLAB)
    phi = np.array([slab_volume(zc, r, a, a + SLAB).sum() for a in edges[:-1]]) / (area * SLAB)
    half = 0.5 * np.median(phi[phi > 0.3]) if (phi > 0.3).any() else 0.0
    dense = np.nonzero(phi >= half)[0]
    surface = edges[dense[-1] + 1] if len(dense) else base_top
    bulk = (edges[:-1] >= base_top + MARGIN) & (edges[1:] <= surface - MARGIN)
    if not bulk.any():
        sys.exit(f"repose_pile: the pile is under {2 * MARGIN:g} d deep: no bulk to measure phi in")
    return phi[bulk].mean(), phi[bulk].std(), surface, base_top


def mobilisation(s, i, j, delta):
    """|f_t| / (mu f_n) of the sphere-sphere contacts that carry a tangential spring."""
    gid = s["gid"]
    index = {int(g): k for k, g in enumerate(gid)}
    overlap = {(min(gid[a], gid[b]), max(gid[a], gid[b])): dl for a, b, dl in zip(i, j, delta)}
    ratios = []
    for (g1, g2), xi in zip(s["history_pairs"], s["history_shear"]):
        key = (min(g1, g2), max(g1, g2))
        if key in overlap and g1 in index and g2 in index:
            ratios.append(s["kt"] * np.linalg.norm(xi) / (s["mu"] * s["kn"] * overlap[key]))
    return np.array(ratios)


def describe(path, group):
    s = read_state(path, group)
    flowing = s["flag"] == 0
    n = int(flowing.sum())
    i, j, delta = contact_pairs(s["x"], s["radius"], s["box"])
    count = np.bincount(i, minlength=len(flowing)) + np.bincount(j, minlength=len(flowing))
    both = flowing[i] & flowing[j]
    z = 2.0 * both.sum() / n
    z_all = (2.0 * both.sum() + (flowing[i] ^ flowing[j]).sum()) / n
    phi, phi_std, surface, base_top = packing(s)
    ratio = mobilisation(s, i, j, delta)
    ke = 0.5 * np.sum(s["mass"][flowing] * np.sum(s["v"][flowing] ** 2, axis=1)) / n
    return dict(path=path, n=n, ke=ke, phi=phi, phi_std=phi_std, h=surface - base_top, z=z, z_all=z_all,
                rattlers=float(np.mean(count[flowing] < 2)), contacts=len(ratio),
                mob=float(ratio.mean()) if len(ratio) else float("nan"),
                mob90=float(np.mean(ratio > 0.9)) if len(ratio) else float("nan"),
                sliding=float(np.mean(ratio > SLIDING)) if len(ratio) else float("nan"))


HEADER = ("# state  N  KE/N  phi bulk  +- (slabs)  h [d]  z  z_all  rattlers  contacts with springs  "
          "<|f_t|/mu f_n>  > 0.9  at the limit")


def row(r):
    return (f"{r['path']}  {r['n']}  {r['ke']:.3e}  {r['phi']:.4f}  {r['phi_std']:.4f}  {r['h']:.2f}  {r['z']:.3f}  "
            f"{r['z_all']:.3f}  {r['rattlers']:.4f}  {r['contacts']}  {r['mob']:.4f}  {r['mob90']:.4f}  {r['sliding']:.4f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("states", nargs="+", help="state files (HDF5)")
    ap.add_argument("--group", default="/engine", help="the state's group (a sweep checkpoint: /sweep_progress/rest)")
    ap.add_argument("--out", help="also write the table to this file")
    a = ap.parse_args()
    lines = [HEADER] + [row(describe(p, a.group)) for p in a.states]
    print("\n".join(lines))
    if a.out:
        with open(a.out + ".partial", "w") as f:  # written whole, then renamed: never half a table
            f.write("\n".join(lines) + "\n")
        os.replace(a.out + ".partial", a.out)


if __name__ == "__main__":
    main()
