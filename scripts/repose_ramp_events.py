#!/usr/bin/env python3
"""Where a ramp's kinetic energy crosses its levels (a sweep's continuous lowering or tilt,
`sweep.lower_rate` or `sweep.tilt_rate`): the numbers docs/results.md tabulates for each ramp.

A ramp's stop or start is judged at one level (ke_stop, ke_start), but a flow that slows down
passes the decades of KE/N over a tail of a degree, and a pile tilted at rest slips below the
start criterion on its way. For every ramp stage of each sweep output this reports, from the
thermo rows (KE/N is the rows' ke_trans, the KE/N of the log):
- the stage's rate, its first and last angle and duration, its outcome and the sweep's bracket
  (theta_r for a lowering, theta_m for a tilt);
- the last crossing of each --levels value: for a lowering the angle of the last row above it
  (after which KE/N stays below), for a tilt the angle of the first row of the last run above it
  (where the start's growth passed it);
- each --at angle: the mean and the largest KE/N, and the mean vx, of the rows less than --tol
  deg from it;
- the slips: every run of rows above --slip, with its angles, its peak and when it began (time
  units after the stage's first row). Runs less than --merge time units apart are one slip: the
  pile's elastic oscillation (its shear mode has a period of 1.32 tau) takes KE/N below the
  level and back twice a period while the pile slips or rings down.

Usage: repose_ramp_events.py [--levels 1e-2,1e-3,1e-4,1e-5] [--at 20,19.5,...] [--tol 0.01]
       [--slip 1e-5] [--merge 1.5] [--out FILE] LABEL=SWEEP.h5 ...
Prints the report; --out also writes it to FILE, atomically."""
import argparse
import sys

import h5py
import numpy as np

from repose_ramp_balance import atomic, label_and_path


def ramps_of(path):
    """Every ramp stage of a sweep output: dicts of its thermo rows and attributes."""
    with h5py.File(path, "r") as f:
        if "sweep" not in f:
            sys.exit(f"repose_ramp_events: {path} is not a `repose sweep` output (no /sweep)")
        sweep = dict(f["sweep"].attrs)
        found = []
        for name in sorted((k for k in f["sweep"] if k.startswith("stage_")), key=lambda k: int(k[6:])):
            st = f["sweep"][name]
            if "tilt_rate" not in st.attrs:
                continue
            th = st["thermo"]
            outcome = st.attrs.get("outcome", b"")
            found.append(dict(stage=name, rate=float(st.attrs["tilt_rate"]),
                              outcome=outcome.decode() if isinstance(outcome, bytes) else str(outcome),
                              theta=th["theta"][()], time=th["time"][()], ke=th["ke_trans"][()],
                              vx=th["vx"][()] if "vx" in th else np.full(len(th["time"]), np.nan),
                              sweep=sweep))
    if not found:
        sys.exit(f"repose_ramp_events: {path} has no ramp stage (sweep.lower_rate or sweep.tilt_rate)")
    return found


def last_crossing(ramp, level):
    """The angle where KE/N last crossed `level` in the ramp's direction, or None."""
    above = ramp["ke"] > level
    if ramp["rate"] < 0:
        rows = np.flatnonzero(above)
        return ramp["theta"][rows[-1]] if len(rows) else None
    below = np.flatnonzero(~above)
    if not above.any() or (len(below) and below[-1] == len(above) - 1):
        return None
    return ramp["theta"][below[-1] + 1 if len(below) else 0]


def slips(ramp, level, merge):
    """(theta first, theta last, peak KE/N, theta of the peak, time of the first row) of every
    run of rows above `level`, runs less than `merge` time units apart joined."""
    above = np.concatenate([[False], ramp["ke"] > level, [False]])
    edges = np.flatnonzero(np.diff(above.astype(int)))
    runs = []
    for a, b in zip(edges[::2], edges[1::2]):
        if runs and ramp["time"][a] - ramp["time"][runs[-1][1] - 1] < merge:
            runs[-1][1] = b
        else:
            runs.append([a, b])
    out = []
    for a, b in runs:
        peak = a + int(np.argmax(ramp["ke"][a:b]))
        out.append((ramp["theta"][a], ramp["theta"][b - 1], ramp["ke"][peak], ramp["theta"][peak],
                    ramp["time"][a] - ramp["time"][0]))
    return out


def at_angle(ramp, theta, tol):
    """(rows, mean KE/N, largest KE/N, mean vx) of the rows within tol deg of theta."""
    sel = np.abs(ramp["theta"] - theta) < tol - 1e-9  # a row exactly tol away is out, whatever its round-off
    if not sel.any():
        return 0, np.nan, np.nan, np.nan
    return int(sel.sum()), ramp["ke"][sel].mean(), ramp["ke"][sel].max(), ramp["vx"][sel].mean()


def report(labelled, levels, angles, tol, slip, merge):
    lines = []
    for label, r in labelled:
        kind = "lowering" if r["rate"] < 0 else "tilt"
        lo, hi = ("theta_r_lo", "theta_r_hi") if kind == "lowering" else ("theta_m_lo", "theta_m_hi")
        bracket = (r["sweep"].get(lo, 0.0), r["sweep"].get(hi, 0.0))
        said = f"in ({bracket[0]:.3f}, {bracket[1]:.3f}]" if bracket[1] > 0 else "not found"
        lines.append(f"# {label}: /sweep/{r['stage']}, {kind} at {abs(r['rate']):g} deg/tau from {r['theta'][0]:.3f} "
                     f"to {r['theta'][-1]:.3f} deg, {r['time'][-1] - r['time'][0]:.1f} tau, outcome {r['outcome']}; "
                     f"{lo[:7]} {said}")
        crossings = [last_crossing(r, v) for v in levels]
        lines.append(f"{label}  last crossing  " + "  ".join(
            f"{v:g}: {'-' if c is None else f'{c:.3f}'}" for v, c in zip(levels, crossings)))
        for theta in angles:
            n, mean, peak, vx = at_angle(r, theta, tol)
            lines.append(f"{label}  at {theta:g}  rows {n}  KE/N mean {mean:.3g}  max {peak:.3g}  vx {vx:.3g}")
        for first, last, peak, where, t in slips(r, slip, merge):
            lines.append(f"{label}  above {slip:g}  {first:.3f} to {last:.3f} deg  peak {peak:.3g} at {where:.3f}  from {t:.1f} tau")
    return lines


def numbers(text, name):
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        sys.exit(f"repose_ramp_events: {name} '{text}' is not a comma-separated list of numbers")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ramps", nargs="+", metavar="LABEL=SWEEP.h5")
    ap.add_argument("--levels", default="1e-2,1e-3,1e-4,1e-5")
    ap.add_argument("--at", default="")
    ap.add_argument("--tol", type=float, default=0.01)
    ap.add_argument("--slip", type=float, default=1e-5)
    ap.add_argument("--merge", type=float, default=1.5)
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    levels, angles = numbers(a.levels, "--levels"), numbers(a.at, "--at")
    if a.tol < 0 or a.merge < 0 or a.slip <= 0 or any(v <= 0 for v in levels):
        sys.exit(f"repose_ramp_events: --tol ({a.tol}) and --merge ({a.merge}) must not be negative, "
                 f"--slip ({a.slip}) and --levels positive")
    labelled = []
    for label, path in (label_and_path(item, "repose_ramp_events") for item in a.ramps):
        found = ramps_of(path)
        labelled += [(f"{label}:{r['stage']}" if len(found) > 1 else label, r) for r in found]
    lines = report(labelled, levels, angles, a.tol, a.slip, a.merge)
    if a.out:
        atomic(a.out, lambda tmp: open(tmp, "w").write("\n".join(lines) + "\n"))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
