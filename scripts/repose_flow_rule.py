#!/usr/bin/env python3
"""The flow rule's stop curve h_stop(theta) from `repose sweep` outputs at several heights, with
Pouliquen's fit (Pouliquen, Phys. Fluids 11, 542 (1999); as used for these chutes by Silbert,
Landry and Grest, Phys. Fluids 15, 1 (2003)):

    tan theta_stop(h) = tan theta_1 + (tan theta_2 - tan theta_1) / (1 + h / L),
    equivalently  h_stop(theta) = L (tan theta_2 - tan theta) / (tan theta - tan theta_1).

Each sweep gives one point: theta_stop = the midpoint of its bracket [theta_r_lo, theta_r_hi],
with half its width as the standard error (at least 0.01 deg), and the pile's height
h = (integral of phi(z) dz) / phi_bulk from the packing-fraction profile of the first stage that
stopped (phi counts the flowing spheres; phi_bulk is the median of the bins above 80% of the
largest), in flowing diameters. The fit is a weighted least squares in tan theta (curve_fit);
the quoted errors are the square roots of the covariance's diagonal.

Usage: repose_flow_rule.py SWEEP.h5 [SWEEP.h5 ...] [--out DIR] [--stem NAME]
Writes DIR/NAME.txt (the points and the fit) and DIR/NAME.png, .pdf."""
import argparse
import os
import sys

import h5py
import numpy as np
from scipy.optimize import curve_fit


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def sweep_point(path):
    """(h, theta_stop, sigma) of one sweep output."""
    with h5py.File(path, "r") as f:
        if "sweep" not in f:
            sys.exit(f"repose_flow_rule: {path} is not a `repose sweep` output (no /sweep)")
        sw = f["sweep"]
        lo, hi = float(sw.attrs["theta_r_lo"]), float(sw.attrs["theta_r_hi"])
        if not hi > lo > 0:
            sys.exit(f"repose_flow_rule: {path}: the flow never stopped (no theta_r bracket)")
        stages = sorted((k for k in sw if k.startswith("stage_")), key=lambda k: int(k.split("_")[1]))
        stopped = [k for k in stages if text(sw[k].attrs["outcome"]) == "stopped"]
        if not stopped or "analysis/profiles/packing_fraction" not in sw[stopped[0]]:
            sys.exit(f"repose_flow_rule: {path}: no stopped stage with a packing-fraction profile")
        prof = sw[stopped[0]]["analysis/profiles"]
        h = pile_height(prof["z"][()], prof["packing_fraction"][()])
    return h, 0.5 * (lo + hi), max(0.5 * (hi - lo), 0.01)


def pile_height(z, phi):
    """(integral of phi dz) / phi_bulk, phi_bulk the median of the bins above 80% of the largest."""
    dz = z[1] - z[0] if len(z) > 1 else 1.0
    return phi.sum() * dz / np.median(phi[phi > 0.8 * phi.max()])


def tan_stop(h, t1, t2, length):
    return t1 + (t2 - t1) / (1.0 + h / length)


def fit(h, theta, sigma):
    """(theta_1, theta_2, L) and their standard errors, theta in degrees."""
    t, s = np.tan(np.radians(theta)), np.radians(sigma) / np.cos(np.radians(theta)) ** 2
    p0 = (t.min() * 0.95, t.max() * 1.05, np.median(h))
    p, cov = curve_fit(tan_stop, h, t, p0=p0, sigma=s, absolute_sigma=True, maxfev=20000)
    err = np.sqrt(np.diag(cov))
    # degrees for the angles: d theta = d tan / (1 + tan^2)
    deg = lambda v: np.degrees(np.arctan(v))
    return (deg(p[0]), deg(p[1]), p[2]), (np.degrees(err[0] / (1 + p[0] ** 2)), np.degrees(err[1] / (1 + p[1] ** 2)), err[2])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="+")
    ap.add_argument("--out", default=".")
    ap.add_argument("--stem", default="flow_rule")
    a = ap.parse_args()
    if len(a.sweeps) < 4:
        sys.exit("repose_flow_rule: the fit has three parameters; give sweeps at four heights or more")
    points = np.array([sweep_point(p) for p in a.sweeps])
    points = points[np.argsort(points[:, 0])]
    h, theta, sigma = points.T
    (t1, t2, length), (e1, e2, el) = fit(h, theta, sigma)
    os.makedirs(a.out, exist_ok=True)
    lines = ["# h [d]  theta_stop [deg]  sigma [deg]"] + [f"{x:.4f} {y:.4f} {s:.4f}" for x, y, s in points]
    lines.append(f"# Pouliquen fit: theta_1 = {t1:.3f} +- {e1:.3f} deg, theta_2 = {t2:.3f} +- {e2:.3f} deg, "
                 f"L = {length:.3f} +- {el:.3f} d")
    with open(os.path.join(a.out, f"{a.stem}.txt"), "w") as out:
        out.write("\n".join(lines) + "\n")
    print("\n".join(lines))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.errorbar(theta, h, xerr=sigma, fmt="o", label="sweeps")
    th = np.linspace(t1 + 0.05 * (t2 - t1), t2 - 1e-3, 200)
    tt = np.tan(np.radians(th))
    ax.plot(th, length * (np.tan(np.radians(t2)) - tt) / (tt - np.tan(np.radians(t1))),
            label=rf"Pouliquen: $\theta_1$ = {t1:.2f}, $\theta_2$ = {t2:.2f}, L = {length:.2f} d")
    ax.set_xlabel(r"$\theta$ [deg]")
    ax.set_ylabel(r"$h_{stop}$ [d]")
    ax.set_ylim(0, 1.2 * h.max())
    ax.legend(fontsize=7)
    for ext in ("png", "pdf"):
        path = os.path.join(a.out, f"{a.stem}.{ext}")
        fig.savefig(path, dpi=120, bbox_inches="tight")
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
