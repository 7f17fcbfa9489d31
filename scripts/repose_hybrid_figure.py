#!/usr/bin/env python3
"""The figure of the three hybrid demonstrations (examples/hybrid_*.toml), from their outputs:
the cooling gas's temperature against Haff's law, the steep chute and the poured gas with their
kinetic energy and coordination; grey bands mark the event-driven phases.
Usage: repose_hybrid_figure.py [--dir out] [--png docs/figures/hybrid_demos.png]"""
import argparse
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from repose_plot import shade_hard_phases  # noqa: E402


def thermo(path):
    with h5py.File(path, "r") as f:
        return {k: f["thermo"][k][()] for k in f["thermo"]}


def haff(t, T0, phi, e):
    g0 = (1 - phi / 2) / (1 - phi) ** 3
    a2 = 16 * (1 - e) * (1 - 2 * e * e) / (81 - 17 * e + 30 * e * e * (1 - e))
    t0 = math.sqrt(math.pi) / (4 * phi * g0 * (1 - e * e) * math.sqrt(T0)) / (1 + 3 * a2 / 16)
    return [T0 / (1 + x / t0) ** 2 for x in t]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dir", default="out")
    ap.add_argument("--png", default="docs/figures/hybrid_demos.png")
    a = ap.parse_args()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
    gas = thermo(os.path.join(a.dir, "hybrid_cooling_gas.h5"))
    ax = axes[0]
    T = 2.0 / 3.0 * gas["ke_trans"]
    ax.loglog(gas["time"][1:], T[1:], label="hybrid")
    ax.loglog(gas["time"][1:], haff(gas["time"][1:], T[0], 0.2, 0.3), "k--", lw=1, label="Haff (homogeneous)")
    shade_hard_phases(ax, gas["time"], gas)
    ax.set_xlabel(r"$t / \tau$")
    ax.set_ylabel(r"granular temperature $T = m\langle v^2\rangle/3$")
    ax.set_title("cooling gas: event-driven, collapses, soft")
    ax.legend()
    for ax, name, title in ((axes[1], "hybrid_steep_chute", "chute at 45 deg: dilutes, event-driven"),
                            (axes[2], "hybrid_pour", "poured gas: settles, soft")):
        th = thermo(os.path.join(a.dir, f"{name}.h5"))
        ax.semilogy(th["time"], th["ke_trans"], label="KE / N")
        shade_hard_phases(ax, th["time"], th)
        ax.set_xlabel(r"$t / \tau$")
        ax.set_ylabel(r"translational KE per sphere $[m g d]$")
        twin = ax.twinx()
        twin.plot(th["time"], th["z_all"], color="C1", label="z (soft phase)")
        twin.set_ylabel("coordination z", color="C1")
        ax.set_title(title)
        ax.legend(loc="lower right")
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.png) or ".", exist_ok=True)
    fig.savefig(a.png, dpi=110)
    print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
