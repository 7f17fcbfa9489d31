#!/usr/bin/env python3
"""Runs of one protocol at different system sizes side by side (the paper's point that "the
observed features are not a system size artifact", its Fig. 2 with N = 8000 and 160000).

Per run: the flowing spheres N and the plane's area Lx Ly; between --after and --until tau, the kinetic energy
per flowing sphere (mean, and its fluctuation: the rms of KE(t) / mean with a cubic trend
removed), the mean coordination number z (with base contacts), the period T and amplitude A_z of
the oscillation of z(t) (repose_period.py: spectral peak, and sqrt(2) x the rms in the band
0.7-1.3 / T), and tau_c of C_z(t) (the time after which |C_z| / C_z(0) stays below 1/e, as
repose_sweep.py). A mode that spans the plane keeps A_z as the area grows; independent patches
shrink it as 1 / sqrt(area). The figure overlays KE/N(t), z(t) and C_z(t) / C_z(0).

--tile LX LY: also the coordination number of each LX x LY tile of the plane in the final frame
(/particles/final; pairs closer than the sum of their radii, base contacts counted, as z_all),
as mean, standard deviation, smallest and largest over the tiles: tiles ringing in phase agree,
tiles at random phases spread by about the oscillation's amplitude.

Usage: repose_compare.py RUN.h5 [RUN.h5 ...] [--after T] [--until T] [--tile LX LY] [--out DIR] [--stem NAME]
Writes DIR/NAME.txt (the table) and DIR/NAME.png, .pdf."""
import argparse
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from repose_period import band_amplitude, detrended, spectral_period  # noqa: E402
from repose_sweep import tau_of  # noqa: E402


def summary(path, after, until=np.inf):
    with h5py.File(path, "r") as f:
        for need in ("thermo/time", "particles/final/frozen", "particles/all/box/edges", "analysis/vacf/z"):
            if need not in f:
                sys.exit(f"repose_compare: {path} has no {need} (a chute run with the analysis stage)")
        t, ke, z = f["thermo/time"][()], f["thermo/ke_trans"][()], f["thermo/z_all"][()]
        n = int(np.sum(f["particles/final/frozen"][()] == 0))
        edges = f["particles/all/box/edges"][()]
        lag, cz = f["analysis/vacf/lag_time"][()], f["analysis/vacf/z"][()]
    curves = (t, ke, z, lag, cz)
    keep = (t > after) & (t <= until)
    if keep.sum() < 64:
        sys.exit(f"repose_compare: {path}: fewer than 64 thermo rows in {after} < t <= {until}")
    t, ke, z = t[keep], ke[keep], z[keep]
    period = spectral_period(t, z)
    return dict(path=path, n=n, area=edges[0] * edges[1], ke=ke.mean(), ke_rms=np.std(detrended(t, ke)) / ke.mean(),
                z=z.mean(), period=period, amplitude=band_amplitude(t, z, period), tau_c=tau_of(lag, cz),
                curves=curves)


def tile_coordination(path, tile):
    """z_all of each tile x tile[1] area of the plane in the final frame (flowing spheres'
    contacts, base included), as an array over the tiles."""
    from scipy.spatial import cKDTree
    with h5py.File(path, "r") as f:
        fin = f["particles/final"]
        x, r, frozen = fin["position"][()], fin["radius"][()], fin["frozen"][()]
        edges = f["particles/all/box/edges"][()]
    p = np.c_[np.mod(x[:, 0], edges[0]), np.mod(x[:, 1], edges[1]), x[:, 2] - x[:, 2].min()]
    tree = cKDTree(p, boxsize=[edges[0], edges[1], 2.0 * np.ptp(p[:, 2]) + 4.0 * r.max() + 1.0])
    pairs = tree.query_pairs(2.0 * r.max(), output_type="ndarray")
    d = p[pairs[:, 0]] - p[pairs[:, 1]]
    for k in (0, 1):
        d[:, k] -= edges[k] * np.round(d[:, k] / edges[k])
    touching = pairs[np.einsum("ij,ij->i", d, d) < (r[pairs[:, 0]] + r[pairs[:, 1]]) ** 2]
    contacts = np.bincount(touching.ravel(), minlength=len(x))
    flowing = frozen == 0
    nx, ny = int(round(edges[0] / tile[0])), int(round(edges[1] / tile[1]))
    cell = np.minimum((p[:, 0] // tile[0]).astype(int), nx - 1) * ny + np.minimum((p[:, 1] // tile[1]).astype(int), ny - 1)
    return np.bincount(cell[flowing], contacts[flowing], nx * ny) / np.bincount(cell[flowing], minlength=nx * ny)


def table(rows):
    lines = ["# run  N  area [d^2]  KE/N [m g d]  rms(KE)/KE  z  T [tau]  A_z  tau_c [tau]"]
    for r in rows:
        lines.append(f"{r['path']}  {r['n']}  {r['area']:.1f}  {r['ke']:.4g}  {r['ke_rms']:.4f}  {r['z']:.3f}  "
                     f"{r['period']:.4f}  {r['amplitude']:.4f}  {r['tau_c']:.3f}")
    if "tiles" in rows[0]:
        lines.append("# final frame, z of each tile: run  tiles  mean  std  min  max")
        for r in rows:
            z = r["tiles"]
            lines.append(f"{r['path']}  {len(z)}  {z.mean():.3f}  {z.std():.3f}  {z.min():.3f}  {z.max():.3f}")
    return "\n".join(lines) + "\n"


def figure(rows, out, stem):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    for r in rows:
        t, ke, z, lag, cz = r["curves"]
        label = f"N = {r['n']} ({os.path.splitext(os.path.basename(r['path']))[0]})"
        ax[0].plot(t, ke, label=label)
        ax[1].plot(t, z, lw=0.8, label=label)
        ax[2].plot(lag, cz / cz[0], label=label)
    ax[0].set(xlabel="t / tau", ylabel="KE / N  [m g d]")
    ax[1].set(xlabel="t / tau", ylabel="z (with base contacts)")
    ax[2].set(xlabel="t / tau", ylabel="C_z(t) / C_z(0)", xscale="log")
    ax[2].axhline(np.exp(-1.0), color="grey", lw=0.5)
    ax[2].axhline(-np.exp(-1.0), color="grey", lw=0.5)
    for a in ax:
        a.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{stem}.{ext}"), dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--after", type=float, default=1.0, help="skip the start-up before this time [tau]")
    ap.add_argument("--until", type=float, default=np.inf, help="and stop here [tau]")
    ap.add_argument("--tile", type=float, nargs=2, metavar=("LX", "LY"))
    ap.add_argument("--out", default=".")
    ap.add_argument("--stem", default="compare")
    a = ap.parse_args()
    rows = [summary(p, a.after, a.until) for p in a.runs]
    if a.tile:
        for r in rows:
            r["tiles"] = tile_coordination(r["path"], a.tile)
    os.makedirs(a.out, exist_ok=True)
    text = table(rows)
    with open(os.path.join(a.out, f"{a.stem}.txt"), "w") as f:
        f.write(text)
    print(text, end="")
    figure(rows, a.out, a.stem)


if __name__ == "__main__":
    main()
