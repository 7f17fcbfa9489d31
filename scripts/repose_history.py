#!/usr/bin/env python3
"""A flow's history across a chain of holds: each hold one `repose sweep` stage that started from
the end state of the one before, read as one stage on one clock.

A long hold is run in pieces (a stage file each, docs/results.md "Flows brought down from
above"), and each piece's clock starts again at 0. This script puts the pieces end to end: every
stage starts where the one before ended (a stage's length is its thermo rows' span). Along the
chain it gives what `repose_rheology.py --segments` gives along one stage: the mean velocity
above z_0 of the windows whose midpoints fall in each segment, the standard deviation of z over
its thermo rows and their share above 3.5. Segments run across the stage boundaries, so a table
of one flow needs no pieces "left over from a hold". With --mode T0 T1 it also fits the pile's
elastic mode (repose_mode.py) to z over [T0, T1) of each chain: a record longer than any one hold
resolves a longer coherence time tau_mode (a record of length D resolves up to D / (4 pi)).
With --mode-every L it fits the mode in each whole piece of L tau of every chain, against the piece's
mean velocity, and fits tau_mode = A u^p by weighted least squares in the logs over the resolved
pieces of all the flows given (weights (tau / its error)^2; the errors of A and p scaled up by
the fit's reduced chi^2 where that exceeds 1): whether the mode's coherence follows the speed
alone, across angles and histories.

Usage: repose_history.py --flow LABEL STAGE.h5 [STAGE.h5 ...] [--flow LABEL ...]
       [--segments TAU] [--mode T0 T1] [--mode-every L] [--out DIR] [--stem NAME]
Each --flow is one flow, its stage files in the order they ran. Writes DIR/NAME.txt (one row per
segment: label, start, end, mean velocity, std of z, share of z > 3.5) and DIR/NAME.png (each
window's mean velocity against time, and z's spread per segment), both atomically; with
--mode-every also DIR/NAME_mode.png (tau_mode against u, unresolved pieces as lower bounds)."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from repose_mode import fit_mode  # noqa: E402
from repose_rheology import segments, stage_clock, stages_of  # noqa: E402


def chain(rows):
    """The stages' windows and thermo rows end to end, in the order given, on a clock that
    starts at 0 with the first stage: a dict with the keys that segments() reads, plus the stage
    boundaries and angles."""
    missing = [r["theta"] for r in rows if "z_all" not in r or "t_windows" not in r]
    if missing:
        raise ValueError(f"a stage at {missing[0]:.3f} deg has no thermo z_all or fewer than 3 windows")
    out = dict(thermo_t=[], z_all=[], t_windows=[], u_windows=[], bounds=[0.0], thetas=[])
    for r in rows:
        start, span = stage_clock(r["thermo_t"])
        shift = out["bounds"][-1] - start
        for key in ("thermo_t", "t_windows"):
            out[key].append(r[key] + shift)
        out["z_all"].append(r["z_all"])
        out["u_windows"].append(r["u_windows"])
        out["bounds"].append(out["bounds"][-1] + span)
        out["thetas"].append(r["theta"])
    for key in ("thermo_t", "z_all", "t_windows", "u_windows"):
        out[key] = np.concatenate(out[key])
    return out


def mode_over(c, t0, t1):
    """The elastic mode fitted to the chain's z over the thermo intervals centred in [t0, t1)."""
    t = c["thermo_t"]
    centre = t - 0.5 * (t[1] - t[0])
    held = (centre >= t0) & (centre < t1)
    return fit_mode(t[held], c["z_all"][held])


def mode_line(label, c, t0, t1):
    f = mode_over(c, t0, t1)
    head = f"# {label}: elastic mode over {t0:g} to {t1:g} tau: "
    if f is None:
        return head + "no fit (under 20 periods, or no ringing mode)"
    tau = f"{f['tau']:.2f} +- {f['tau_err']:.2f}" if f["resolved"] else f"> {f['tau']:.2f} (unresolved)"
    return head + f"tau_mode {tau}, Q {f['q']:.1f}, period {f['period']:.3f}, {f['cycles']:.0f} cycles"


def mode_pieces(c, length):
    """(start, end, mean velocity, the elastic mode's fit or None) of each whole piece of `length`
    tau (a shorter last piece would resolve less, and is left out)."""
    return [(a, b, u, mode_over(c, a, b)) for a, b, u, _, _ in segments(c, length) if b - a > length * (1 - 1e-9)]


def power_law(points):
    """(A, p, err A, err p) of tau = A u^p through (u, tau, tau_err) points, in the logs."""
    u, tau, err = (np.array(v, float) for v in zip(*points))
    x, y, w = np.log(u), np.log(tau), (tau / err) ** 2
    design = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(design.T @ (design * w[:, None]))
    coef = cov @ design.T @ (w * y)
    chi2 = np.sum(w * (y - design @ coef) ** 2) / max(len(x) - 2, 1)
    cov *= max(chi2, 1.0)
    a = np.exp(coef[0])
    return a, coef[1], a * np.sqrt(cov[0, 0]), np.sqrt(cov[1, 1])


def resolved_points(pieces):
    return [(u, f["tau"], f["tau_err"]) for _, _, u, f in pieces if f is not None and f["resolved"]]


def mode_report(flows, every):
    lines, points = [f"# the elastic mode in pieces of {every:g} tau: mode label start end u tau_mode err resolved"], []
    for label, c in flows:
        pieces = mode_pieces(c, every)
        points += resolved_points(pieces)
        for a, b, u, f in pieces:
            fit = "none nan 0" if f is None else f"{f['tau']:.3f} {f['tau_err']:.3f} {int(f['resolved'])}"
            lines.append(f"mode {label} {a:.1f} {b:.1f} {u:.3f} {fit}")
    if len(points) >= 3:
        a, p, ea, ep = power_law(points)
        lines.append(f"# tau_mode = A u^p over {len(points)} resolved pieces: A = {a:.3f} +- {ea:.3f}, p = {p:.3f} +- {ep:.3f}")
    return "\n".join(lines) + "\n"


def mode_figure(flows, every, plt):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    points = []
    for label, c in flows:
        pieces = mode_pieces(c, every)
        points += resolved_points(pieces)
        ok = [(u, f["tau"], f["tau_err"]) for _, _, u, f in pieces if f is not None and f["resolved"]]
        bound = [(u, f["tau"]) for _, _, u, f in pieces if f is not None and not f["resolved"]]
        line = ax.errorbar(*zip(*ok), fmt="o", ms=4, label=label) if ok else ax.plot([], [], "o", label=label)[0]
        colour = line[0].get_color() if ok else line.get_color()
        if bound:
            ax.plot(*zip(*bound), "^", mfc="none", color=colour)
    if len(points) >= 3:
        a, p, _, _ = power_law(points)
        u = np.geomspace(min(q[0] for q in points), max(q[0] for q in points), 50)
        ax.plot(u, a * u ** p, "k--", lw=0.8, label=f"{a:.2f} u^{p:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("mean velocity above $z_0$ ($\\sqrt{gd}$)")
    ax.set_ylabel(f"tau_mode ($\\tau$), pieces of {every:g} $\\tau$ (open: lower bounds)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def report(flows, length, mode=None):
    lines = [f"# segments of {length:g} tau along each chain of holds: label start end u_mean_above_z0 z_std z_above_3.5"]
    for label, c in flows:
        lines.append(f"# {label}: {len(c['thetas'])} stages at {sorted(set(c['thetas']))} deg, "
                     f"{c['bounds'][-1]:.1f} tau; first / last window {c['u_windows'][0]:.3f} / {c['u_windows'][-1]:.3f}")
        if mode:
            lines.append(mode_line(label, c, *mode))
        for a, b, u, zs, hi in segments(c, length):
            lines.append(f"{label} {a:.1f} {b:.1f} {u:.3f} {zs:.2f} {hi:.3f}")
    return "\n".join(lines) + "\n"


def figure(flows, length, plt):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for label, c in flows:
        line, = top.plot(c["t_windows"], c["u_windows"], ".-", ms=3, lw=0.8, label=label)
        seg = np.array(segments(c, length))
        bottom.step(np.append(seg[:, 0], seg[-1, 1]), np.append(seg[:, 3], seg[-1, 3]), where="post",
                    color=line.get_color())
        for b in c["bounds"][1:-1]:
            top.axvline(b, color=line.get_color(), lw=0.4, ls=":")
    top.set_ylabel("mean velocity above $z_0$ ($\\sqrt{gd}$)")
    top.legend(fontsize=8)
    bottom.set_ylabel(f"std of z ({length:g} $\\tau$ segments)")
    bottom.set_xlabel("time since the chain's start ($\\tau$)")
    fig.tight_layout()
    return fig


def write_atomically(path, write):
    tmp = path + ".tmp"
    write(tmp)
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--flow", nargs="+", action="append", required=True, metavar=("LABEL", "STAGE.h5"),
                    help="a label, then the flow's stage files in the order they ran")
    ap.add_argument("--segments", type=float, default=25.0, metavar="TAU")
    ap.add_argument("--mode", nargs=2, type=float, metavar=("T0", "T1"),
                    help="also fit the elastic mode to z over [T0, T1) of each chain's clock")
    ap.add_argument("--mode-every", type=float, metavar="L",
                    help="also fit the elastic mode in pieces of L tau, and tau_mode = A u^p over them")
    ap.add_argument("--out", default=".")
    ap.add_argument("--stem", default="history")
    a = ap.parse_args()
    if not a.segments > 0:
        sys.exit(f"repose_history: --segments {a.segments:g}: the segment length must be a positive time in tau")
    if a.mode is not None and not a.mode[1] > a.mode[0]:
        sys.exit(f"repose_history: --mode {a.mode[0]:g} {a.mode[1]:g}: the interval must end after it starts")
    if a.mode_every is not None and not a.mode_every > 0:
        sys.exit(f"repose_history: --mode-every {a.mode_every:g}: the piece length must be a positive time in tau")
    if any(len(f) < 2 for f in a.flow):
        sys.exit("repose_history: each --flow needs a label and at least one stage file")
    try:
        flows = [(f[0], chain([r for path in f[1:] for r in stages_of([path])])) for f in a.flow]
    except ValueError as e:
        sys.exit(f"repose_history: {e}")
    text = report(flows, a.segments, a.mode)
    if a.mode_every:
        text += mode_report(flows, a.mode_every)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = figure(flows, a.segments, plt)
    os.makedirs(a.out, exist_ok=True)
    base = os.path.join(a.out, a.stem)
    write_atomically(base + ".png", lambda p: fig.savefig(p, dpi=120, format="png"))
    if a.mode_every:
        write_atomically(base + "_mode.png", lambda p: mode_figure(flows, a.mode_every, plt).savefig(p, dpi=120, format="png"))
    write_atomically(base + ".txt", lambda p: open(p, "w").write(text))
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
