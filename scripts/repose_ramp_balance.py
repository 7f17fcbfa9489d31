#!/usr/bin/env python3
"""The momentum balance of a ramp (a sweep's continuous lowering or tilt, `sweep.lower_rate` or
`sweep.tilt_rate`): whether the basal friction of a flow that slows down follows its speed alone.

The flowing spheres as one body obey M dvx/dt = M g sin(theta) - F_x, F_x the downslope force of
the base (and of any wall) on them. So the basal friction coefficient mu_b = F_x / (M g cos theta)
is tan(theta) - (dvx/dt) / (g cos theta) at every moment, from the thermo rows' vx alone (their
centre-of-mass velocity). In a steady flow mu_b = tan(theta). Depth-averaged models
(Savage-Hutter, Pouliquen-Forterre) close the balance with mu_b a function of the speed alone,
the steady one; then every ramp's mu_b against vx falls on one curve, whatever its rate, and a
faster ramp stops lower only because its flow carries more momentum past the angle of repose.
If the curves part, the friction remembers more than the speed (the flow's structure lags too).
--steady adds flows held at one angle (a hold's stage file with depth profiles): their mean
velocity vx = sum phi u_x / sum phi over the depth bins of the stage's averaged profiles (equal
bins of one material: the mass-weighted mean), where steady flow has mu_b = tan(theta); the report
gives each ramp's mu_b in that speed's bin minus tan(theta), in units of its error.

dvx/dt is the slope of a straight line fitted to vx over --window T time units centred on each
row (rows whose window would leave the stage are dropped), and the row's speed is that line's
value at its centre, so that the pile's elastic oscillation (a period of about 1 tau) is averaged
out of both. The rows are then binned in vx (bins
of --bin width, from 0): in each bin the mean mu_b, its standard error (the rows' spread over the
square root of the bin's time span in windows, the number of independent slopes) and the range of
theta. Where two ramps share a bin the report gives their difference in units of its error.

Usage: repose_ramp_balance.py [--window T] [--bin W] [--steady LABEL=STAGE.h5 ...] [--out DIR] [--stem NAME]
       LABEL=SWEEP.h5 ...
Writes DIR/NAME.txt (one row per ramp and bin, then the pairwise differences) and DIR/NAME.png
(mu_b against vx; vx against theta), both atomically."""
import argparse
import os
import sys
import tomllib

import h5py
import numpy as np


def ramps_of(path):
    """Every ramp stage of a sweep output: dicts of theta, time, vx (rows) and rate."""
    with h5py.File(path, "r") as f:
        if "sweep" not in f:
            sys.exit(f"repose_ramp_balance: {path} is not a `repose sweep` output (no /sweep)")
        config = f.attrs["config"]
        g = tomllib.loads(config if isinstance(config, str) else config.decode()).get("gravity", {}).get("g", 1.0)
        found = []
        for name in sorted(k for k in f["sweep"] if k.startswith("stage_")):
            st = f["sweep"][name]
            if "tilt_rate" not in st.attrs:
                continue
            th = st["thermo"]
            if "vx" not in th or not np.isfinite(th["vx"][()]).all():
                sys.exit(f"repose_ramp_balance: {path}: /sweep/{name}/thermo has no vx in every row "
                         "(written before Repose recorded it, or resumed from such a checkpoint)")
            found.append(dict(theta=th["theta"][()], time=th["time"][()], vx=th["vx"][()], g=g,
                              rate=float(st.attrs["tilt_rate"]), stage=name))
    if not found:
        sys.exit(f"repose_ramp_balance: {path} has no ramp stage (sweep.lower_rate or sweep.tilt_rate)")
    return found


def steady_of(path):
    """(theta, vx) of every stage of a hold's file that has depth profiles."""
    found = []
    with h5py.File(path, "r") as f:
        for name in sorted(k for k in f.get("sweep", {}) if k.startswith("stage_")):
            st = f["sweep"][name]
            if "analysis/profiles/packing_fraction" not in st:
                continue
            phi = st["analysis/profiles/packing_fraction"][()]
            u = st["analysis/profiles/velocity"][()][:, 0]
            found.append((float(st.attrs["theta"]), float(np.sum(phi * u) / np.sum(phi))))
    if not found:
        sys.exit(f"repose_ramp_balance: {path} has no stage with depth profiles (a hold run with the analysis)")
    return found


def basal_friction(ramp, window):
    """(time, theta, vx, mu_b) at the rows whose centred window of `window` time units fits in
    the stage, dvx/dt and vx from a straight-line fit over it (its slope, its value at the row)."""
    t, vx, theta = ramp["time"], ramp["vx"], ramp["theta"]
    half = window / 2
    keep = (t - t[0] >= half) & (t[-1] - t >= half)
    rows = np.flatnonzero(keep)
    if len(rows) == 0:
        sys.exit(f"repose_ramp_balance: {ramp['stage']} spans {t[-1] - t[0]:.3g} time units, less than --window {window}")
    fits = np.array([np.polyfit(t[sel] - t[i], vx[sel], 1)
                     for i in rows for sel in [np.abs(t - t[i]) <= half + 1e-9 * window]])
    rad = np.radians(theta[rows])
    mu = np.tan(rad) - fits[:, 0] / (ramp["g"] * np.cos(rad))
    return t[rows], theta[rows], fits[:, 1], mu


def binned(t, theta, vx, mu, width, window):
    """Per vx bin [k w, (k+1) w): (centre, mean mu_b, standard error, rows, theta min, theta max)."""
    out = []
    k = np.floor(vx / width).astype(int)
    dt = np.median(np.diff(t)) if len(t) > 1 else window
    for b in np.unique(k):
        sel = k == b
        n = int(sel.sum())
        independent = max(1.0, n * dt / window)
        err = mu[sel].std(ddof=1) / np.sqrt(independent) if n > 1 else np.nan
        out.append(((b + 0.5) * width, mu[sel].mean(), err, n, theta[sel].min(), theta[sel].max()))
    return out


def report(labelled, window, width, steady=()):
    lines = [f"# basal friction mu_b = tan(theta) - (dvx/dt) / (g cos theta); dvx/dt over {window:g} tau; vx bins of {width:g}",
             "# label  rate[deg/tau]  vx  mu_b  +-  rows  theta_min  theta_max"]
    tables = {}
    for label, ramp in labelled:
        table = binned(*basal_friction(ramp, window), width, window)
        tables[label] = {int(round(r[0] / width - 0.5)): r for r in table}  # the bin index
        lines += [f"{label}  {ramp['rate']:+.4g}  {c:.4f}  {m:.5f}  {e:.5f}  {n}  {lo:.3f}  {hi:.3f}" for c, m, e, n, lo, hi in table]
    labels = list(tables)
    lines.append("# label_a  label_b  vx  mu_b(a) - mu_b(b)  in units of its error")
    for i, a in enumerate(labels):
        for b in labels[i + 1:]:
            for key in sorted(set(tables[a]) & set(tables[b])):
                ra, rb = tables[a][key], tables[b][key]
                diff, err = ra[1] - rb[1], np.hypot(ra[2], rb[2])
                lines.append(f"{a}  {b}  {ra[0]:.4f}  {diff:+.5f}  {diff / err if err > 0 else np.nan:+.2f}")
    if steady:
        lines.append("# steady  theta  vx  tan(theta)  ramp  mu_b(ramp in that bin) - tan(theta)  in units of its error")
    for name, theta, vx in steady:
        tan = np.tan(np.radians(theta))
        for label in labels:
            r = tables[label].get(int(np.floor(vx / width)))
            if r is not None:
                lines.append(f"{name}  {theta:.3f}  {vx:.4f}  {tan:.5f}  {label}  {r[1] - tan:+.5f}  {(r[1] - tan) / r[2] if r[2] > 0 else np.nan:+.2f}")
    return lines, tables


def atomic(path, write):
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def figure(labelled, window, path, steady=()):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, ramp in labelled:
        t, theta, vx, mu = basal_friction(ramp, window)
        a.plot(vx, mu, lw=0.8, label=f"{label} ({ramp['rate']:+g} deg/tau)")
        b.plot(ramp["theta"], ramp["vx"], lw=0.4, alpha=0.5, color=a.lines[-1].get_color())
        b.plot(theta, vx, lw=1.0, color=a.lines[-1].get_color(), label=f"{label}, over {window:g} tau")
    for name, theta, vx in steady:
        a.plot(vx, np.tan(np.radians(theta)), "ks", ms=4)
        a.annotate(f"{name} (steady)", (vx, np.tan(np.radians(theta))), fontsize=7, xytext=(3, 3), textcoords="offset points")
    a.set_xlabel("vx (centre of mass, sqrt(g d))")
    a.set_ylabel("mu_b = tan theta - (dvx/dt) / (g cos theta)")
    a.legend(fontsize=8)
    b.set_xlabel("theta (deg)")
    b.set_ylabel("vx (thin: every row)")
    b.legend(fontsize=8)
    b.invert_xaxis()
    fig.tight_layout()
    atomic(path, lambda tmp: fig.savefig(tmp, dpi=120, format="png"))


def label_and_path(item, who="repose_ramp_balance"):
    label, sep, path = item.partition("=")
    if not sep:
        sys.exit(f"{who}: '{item}' is not LABEL=FILE.h5")
    return label, path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ramps", nargs="+", metavar="LABEL=SWEEP.h5")
    ap.add_argument("--window", type=float, default=2.0)
    ap.add_argument("--bin", type=float, default=0.05)
    ap.add_argument("--out", default=".")
    ap.add_argument("--stem", default="ramp_balance")
    ap.add_argument("--steady", action="append", default=[], metavar="LABEL=STAGE.h5")
    a = ap.parse_args(argv)
    if a.window <= 0 or a.bin <= 0:
        sys.exit(f"repose_ramp_balance: --window ({a.window}) and --bin ({a.bin}) must be positive")
    labelled, steady = [], []
    for label, path in map(label_and_path, a.ramps):
        found = ramps_of(path)
        labelled += [(f"{label}:{r['stage']}" if len(found) > 1 else label, r) for r in found]
    for label, path in map(label_and_path, a.steady):
        found = steady_of(path)
        steady += [(f"{label}:{k}" if len(found) > 1 else label, theta, vx) for k, (theta, vx) in enumerate(found)]
    lines, _ = report(labelled, a.window, a.bin, steady)
    txt = os.path.join(a.out, a.stem + ".txt")
    atomic(txt, lambda tmp: open(tmp, "w").write("\n".join(lines) + "\n"))
    figure(labelled, a.window, os.path.join(a.out, a.stem + ".png"), steady)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
