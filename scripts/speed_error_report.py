#!/usr/bin/env python3
"""The speed-against-error report: runs benchmarks/bench_speed_error (or reads its output) and
writes the markdown table and the Pareto plots (wall time per simulated tau against each error,
the defaults marked) for docs/performance.md.

Usage: speed_error_report.py BENCH_BINARY_OR_OUTPUT.txt [--out DIR] [--bench-args "--tau 4 ..."]"""
import argparse
import os
import shlex
import subprocess

import numpy as np

COLUMNS = ["sweep", "kn", "gamma_n", "dt", "tc_over_dt", "rate", "wall_per_tau", "e_error", "tc_error", "ledger", "overlap",
           "phi", "phi_se", "v_top", "v_top_se"]
ERRORS = [("e_error", "restitution error (binary impact)"), ("tc_error", "contact-time error"),
          ("ledger", "energy-ledger residual per tau"), ("overlap", "mean overlap / d"),
          ("phi_error", "bulk packing fraction: |difference| from the sweep's converged end"),
          ("v_top_error", "top-of-layer velocity: |difference| / converged value")]


def read(source, bench_args=""):
    text = open(source).read() if source.endswith(".txt") else \
        subprocess.run([source] + shlex.split(bench_args), capture_output=True, text=True, check=True).stdout
    rows = []
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        parts = line.split()
        rows.append(dict(zip(COLUMNS, [parts[0]] + [float(v) for v in parts[1:]])))
    return text, rows


def add_flow_errors(rows):
    """Each point's flow measures against its sweep's converged end (t_c/dt = 200; k_n = 2e7), and
    the spread of the default point over the chutes of the "seed" rows (the realisation noise)."""
    ref = {}
    for sweep in {r["sweep"] for r in rows} - {"seed"}:
        pts = [r for r in rows if r["sweep"] == sweep]
        ref[sweep] = max(pts, key=(lambda r: r["tc_over_dt"]) if sweep.endswith("dt") else (lambda r: r["kn"]))
    for r in rows:
        if r["sweep"] in ref:
            r["phi_error"] = abs(r["phi"] - ref[r["sweep"]]["phi"])
            r["v_top_error"] = abs(r["v_top"] - ref[r["sweep"]]["v_top"]) / ref[r["sweep"]]["v_top"]
    same = [r for r in rows if r["sweep"] == "seed"] + [r for r in rows if is_default(r) and r["sweep"] == "dt"]
    if len(same) < 2:
        return None
    phi, v = np.array([r["phi"] for r in same]), np.array([r["v_top"] for r in same])
    return {"phi": phi.std(ddof=1), "v_top": v.std(ddof=1) / v.mean(), "n": len(same)}


def fmt(x, spec):
    return "-" if np.isnan(x) else format(x, spec)


def is_default(r):
    return abs(r["kn"] - 2e5) < 1 and abs(r["tc_over_dt"] - 50) < 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source")
    ap.add_argument("--out", default=".")
    ap.add_argument("--bench-args", default="", help="arguments for the benchmark binary")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    text, rows = read(a.source, a.bench_args)
    noise = add_flow_errors(rows)
    with open(os.path.join(a.out, "speed_error.txt"), "w") as f:
        f.write(text)
    table = ["| sweep | k_n | t_c/dt | particle-steps/s | wall s per tau | e error | t_c error | ledger per tau | mean overlap / d "
             "| bulk phi | phi error | v_top | v_top error |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        mark = " (default)" if is_default(r) and r["sweep"] != "seed" else ""
        flow_err = (f"{r['phi_error']:.4f} | {r['v_top']:.3f} +- {r['v_top_se']:.3f} | {100 * r['v_top_error']:.1f}%"
                    if "phi_error" in r else f"- | {r['v_top']:.3f} +- {r['v_top_se']:.3f} | -")
        table.append(f"| {r['sweep']}{mark} | {r['kn']:.0e} | {r['tc_over_dt']:.0f} | {r['rate']:.2e} | {r['wall_per_tau']:.3g} | "
                     f"{fmt(r['e_error'], '.1e')} | {fmt(r['tc_error'], '.1e')} | {fmt(r['ledger'], '.1e')} | {r['overlap']:.1e} | "
                     f"{r['phi']:.4f} +- {r['phi_se']:.4f} | {flow_err} |")
    if noise:
        table.append("")
        table.append(f"Realisation noise (the default point on {noise['n']} random chutes): bulk phi {noise['phi']:.4f}, "
                     f"v_top {100 * noise['v_top']:.1f}% (standard deviations).")
    with open(os.path.join(a.out, "speed_error.md"), "w") as f:
        f.write("\n".join(table) + "\n")
    print("\n".join(table))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for ax, (key, label) in zip(axes.flat, ERRORS):
        if noise and key in ("phi_error", "v_top_error"):
            ax.axvline(noise[key.replace("_error", "")], color="0.5", ls="--", label="realisation noise")
        for sweep, marker, name in (("dt", "o-", "dt sweep (k_n = 2e5)"), ("kn", "s-", "k_n sweep (t_c/dt = 50)"),
                                     ("lammps-dt", "^:", "LAMMPS 2 ranks, dt sweep"), ("lammps-kn", "v:", "LAMMPS 2 ranks, k_n sweep")):
            pts = [r for r in rows if r["sweep"] == sweep and r.get(key, 0) > 0]
            if pts:
                ax.loglog([r[key] for r in pts], [r["wall_per_tau"] for r in pts], marker, label=name)
        d = [r for r in rows if is_default(r) and r["sweep"] in ("dt", "kn") and r.get(key, 0) > 0]
        if d:
            ax.loglog([d[0][key]], [d[0]["wall_per_tau"]], "r*", markersize=14, label="default")
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel("wall seconds per tau (400 spheres)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        path = os.path.join(a.out, f"speed_error.{ext}")
        fig.savefig(path, dpi=110)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
