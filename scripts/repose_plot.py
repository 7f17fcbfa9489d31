#!/usr/bin/env python3
"""Figures from a Repose run's HDF5 output (PNG and PDF): kinetic energy per flowing particle
against time (the paper's Fig. 2 for one angle), coordination number z(t) with and without base
contacts, and the energy ledger. Usage: repose plot OUTPUT.h5 [--out DIR]"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, out, name):
    for ext in ("png", "pdf"):
        path = os.path.join(out, f"{name}.{ext}")
        fig.savefig(path, dpi=120, bbox_inches="tight")
        print(f"wrote {path}")
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("output")
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with h5py.File(a.output, "r") as f:
        if "thermo" not in f:
            sys.exit(f"repose plot: {a.output} has no /thermo group (is it a Repose output?)")
        th = {k: f["thermo"][k][()] for k in f["thermo"]}
        stem = os.path.splitext(os.path.basename(a.output))[0]
        t = th["time"]

        fig, ax = plt.subplots(figsize=(6, 4))
        ax.semilogy(t, th["ke_trans"], label="translational")
        ax.semilogy(t, th["ke_rot"], label="rotational")
        ax.set_xlabel(r"$t / \tau$")
        ax.set_ylabel(r"kinetic energy per flowing particle $[m g d]$")
        ax.legend()
        ax.set_title(stem)
        save(fig, a.out, f"{stem}_kinetic_energy")

        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(t, th["z_flowing"], label="flowing partners")
        ax.plot(t, th["z_all"], label="with base contacts")
        ax.axhline(4.0, color="gray", ls="--", lw=0.8, label=r"$z_c = 4$")
        ax.set_xlabel(r"$t / \tau$")
        ax.set_ylabel("coordination number z")
        ax.legend()
        save(fig, a.out, f"{stem}_coordination")

        fig, ax = plt.subplots(figsize=(6, 4))
        for k, lab in (("diss_normal", "normal damping"), ("diss_tangential", "tangential damping"),
                       ("diss_sliding", "Coulomb sliding")):
            ax.plot(t, th[k] - th[k][0], label=lab)
        total = sum(th[k] for k in ("ke_trans", "ke_rot", "pe_grav", "elastic", "diss_normal",
                                    "diss_tangential", "diss_sliding"))
        ax.plot(t, total - total[0], "k--", label="ledger residual")
        ax.set_xlabel(r"$t / \tau$")
        ax.set_ylabel(r"energy per flowing particle $[m g d]$")
        ax.legend()
        save(fig, a.out, f"{stem}_energy_ledger")


if __name__ == "__main__":
    main()
