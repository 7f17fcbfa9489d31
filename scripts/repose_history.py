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
mean velocity (--tables adds a sweep's stages, from `repose plot`'s tables), and fits
tau_mode = A u^p by weighted least squares in the logs over the resolved fits of the elastic line
(its period within 30% of the median of all resolved fits; a slow wander of z gives a line at
twice the period or more) of all the flows given (weights (tau / its error)^2; the errors of A
and p scaled up by the fit's reduced chi^2 where that exceeds 1): whether the mode's coherence
follows the speed alone, across angles and histories.
Each flow's report gives the mean of its windows' velocities from --from T on, with a standard
error that counts one independent window per statistical inefficiency of that series (1 + 2 sum
of its positive autocorrelations): whether two flows at one angle differ by more than their
wandering. With --profiles U0 U1 it also averages the velocity profiles of the windows from T on
whose mean velocity above z_0 is in [U0, U1), in each flow (error as above), and compares each
flow's shape (each window's profile over its mean velocity) with the first's bin by bin: whether two flows at one speed have one profile.

Usage: repose_history.py --flow LABEL STAGE.h5 [STAGE.h5 ...] [--flow LABEL ...]
       [--segments TAU] [--mode T0 T1] [--mode-every L [--tables LABEL STAGES.txt RHEOLOGY.txt]]
       [--from T] [--profiles U0 U1] [--out DIR] [--stem NAME]
Each --flow is one flow, its stage files in the order they ran. Writes DIR/NAME.txt (one row per
segment: label, start, end, mean velocity, std of z, share of z > 3.5) and DIR/NAME.png (each
window's mean velocity against time, and z's spread per segment), both atomically; with
--mode-every also DIR/NAME_mode.png (tau_mode against u, unresolved pieces as lower bounds), with
--profiles DIR/NAME_profiles.png."""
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
    boundaries and angles, each window's velocity profile (on the stages' common grid of depth
    bins, nan in bins above a stage's top bin) and the heights of the bins above the first
    stage's base (zeta) and its depth h."""
    missing = [r["theta"] for r in rows if "z_all" not in r or "t_windows" not in r]
    if missing:
        raise ValueError(f"a stage at {missing[0]:.3f} deg has no thermo z_all or fewer than 3 windows")
    grids = {(round(r["z"][0], 9), round(r["z"][1] - r["z"][0], 9)) for r in rows}
    if len(grids) > 1:
        raise ValueError(f"the stages' depth bins start and step differently, {sorted(grids)}: not one pile's chain")
    tallest = max(rows, key=lambda r: len(r["z"]))
    out = dict(thermo_t=[], z_all=[], t_windows=[], u_windows=[], u_profiles=[], bounds=[0.0], thetas=[],
               zeta=tallest["z"] - (rows[0]["z"] - rows[0]["zeta"])[0], h=rows[0]["h"])
    for r in rows:
        start, span = stage_clock(r["thermo_t"])
        shift = out["bounds"][-1] - start
        for key in ("thermo_t", "t_windows"):
            out[key].append(r[key] + shift)
        out["z_all"].append(r["z_all"])
        out["u_windows"].append(r["u_windows"])
        # a stage's grid may end lower (the top bin is where its pile reached); the bins above are empty
        out["u_profiles"].append(np.pad(r["u_profiles"], ((0, 0), (0, len(out["zeta"]) - len(r["z"]))),
                                        constant_values=np.nan))
        out["bounds"].append(out["bounds"][-1] + span)
        out["thetas"].append(r["theta"])
    for key in ("thermo_t", "z_all", "t_windows", "u_windows", "u_profiles"):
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
    """(where, mean velocity, the elastic mode's fit or None) of each whole piece of `length` tau
    (a shorter last piece would resolve less, and is left out)."""
    return [(f"{a:.1f}-{b:.1f}", u, mode_over(c, a, b)) for a, b, u, _, _ in segments(c, length)
            if b - a > length * (1 - 1e-9)]


def inefficiency(x):
    """The statistical inefficiency of a series, 1 + 2 sum of its autocorrelations up to the
    first that is not positive: how many of its points make one independent one."""
    d = np.asarray(x, float) - np.mean(x)
    var = d @ d
    s = 1.0
    for k in range(1, len(d) // 2):
        rho = (d[:-k] @ d[k:]) / var if var > 0 else 0.0
        if rho <= 0:
            break
        s += 2 * rho
    return s


def later(c, t_from):
    """The windows whose midpoints are at or after t_from on the chain's clock."""
    return c["t_windows"] >= t_from


def mean_line(label, c, t_from):
    u = c["u_windows"][later(c, t_from)]
    if len(u) < 2:
        return f"# {label}: fewer than 2 windows from {t_from:g} tau"
    s = inefficiency(u)
    return (f"# {label}: windows from {t_from:g} tau: {len(u)}, mean velocity above z_0 {u.mean():.3f} +- "
            f"{u.std(ddof=1) * np.sqrt(s / len(u)):.3f} (one independent per {s:.1f} windows), std {u.std(ddof=1):.3f}, "
            f"range {u.min():.3f} to {u.max():.3f}")


def equal_speed(c, lo, hi, t_from):
    """The windows from t_from whose mean velocity above z_0 is in [lo, hi): a dict of zeta, their
    mean velocity profile u and its standard error, their mean shape (each window's profile over
    its mean velocity) and its error, their number and their mean velocity. The errors in each bin
    count one independent window per statistical inefficiency of the shape in that bin along all
    windows from t_from, which a slow wander of the speed leaves alone."""
    keep = later(c, t_from)
    sel = keep & (c["u_windows"] >= lo) & (c["u_windows"] < hi)
    n = int(sel.sum())
    if n < 2:
        return None
    shape = c["u_profiles"] / c["u_windows"][:, None]
    s = np.array([inefficiency(col) if np.all(np.isfinite(col)) else np.nan for col in shape[keep].T])
    err = lambda x: x.std(0, ddof=1) * np.sqrt(s / n)
    prof = c["u_profiles"][sel]
    return dict(zeta=c["zeta"], u=prof.mean(0), err=err(prof), shape=shape[sel].mean(0), shape_err=err(shape[sel]),
                n=n, mean=c["u_windows"][sel].mean(), inside=(c["zeta"] > 0) & (c["zeta"] < c["h"]))


def profile_report(flows, lo, hi, t_from):
    lines = [f"# the velocity profile at one speed: the windows from {t_from:g} tau with mean velocity above z_0 in "
             f"[{lo:g}, {hi:g}): profile label zeta u err shape err (shape: u over the window's mean velocity)"]
    got = []
    for label, c in flows:
        p = equal_speed(c, lo, hi, t_from)
        if p is None:
            lines.append(f"# {label}: fewer than 2 windows at that speed")
            continue
        lines.append(f"# {label}: {p['n']} windows, their mean velocity {p['mean']:.3f}")
        lines += [f"profile {label} {p['zeta'][k]:.2f} {p['u'][k]:.4f} {p['err'][k]:.4f} {p['shape'][k]:.4f} "
                  f"{p['shape_err'][k]:.4f}" for k in np.nonzero(p["inside"])[0]]
        got.append((label, p))
    for label, p in got[1:]:
        ref_label, ref = got[0]
        both = p["inside"] & ref["inside"]
        dev = (p["shape"] - ref["shape"])[both] / np.hypot(p["shape_err"], ref["shape_err"])[both]
        k = np.argmax(np.abs(dev))
        lines.append(f"# {label} against {ref_label}: the shapes' (difference / its error) rms {np.sqrt(np.mean(dev ** 2)):.2f} "
                     f"over {both.sum()} bins, largest {dev[k]:+.2f} at zeta {p['zeta'][both][k]:.2f}")
    return "\n".join(lines) + "\n", got


def profile_figure(got, lo, hi, plt):
    fig, ax = plt.subplots(figsize=(5, 5))
    for label, p in got:
        k = p["inside"]
        ax.errorbar(p["u"][k], p["zeta"][k], xerr=p["err"][k], fmt=".-", ms=3, lw=0.8,
                    label=f"{label}: {p['n']} windows, mean {p['mean']:.3f}")
    return labelled(fig, ax, "velocity ($\\sqrt{gd}$)", "height above the base (d)",
                    f"windows with mean velocity above $z_0$ in [{lo:g}, {hi:g})")


def labelled(fig, ax, xlabel, ylabel, title):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def columns(path):
    """{name: column of strings} of a table whose header is its first line, '# name name ...'."""
    with open(path) as f:
        lines = [l.split() for l in f if l.strip()]
    names = lines[0][1:]
    rows = [l for l in lines[1:] if l[0] != "#" and len(l) == len(names)]
    return {n: [r[k] for r in rows] for k, n in enumerate(names)}


def stage_entries(stages_txt, rheology_txt):
    """(theta, mean velocity, mode fit) of each stage of a sweep's STEM_stages.txt (the mode) and
    STEM_rheology.txt (the velocity: the whole layer's mass-weighted mean, u_surf times
    u_mean/u_surf, within about 1% of the mean above z_0), joined on theta; an angle listed twice
    in either is left out."""
    st, rh = columns(stages_txt), columns(rheology_txt)
    once = lambda col: {t for t in col if col.count(t) == 1}
    speed = {t: float(us) * float(ratio) for t, us, ratio in zip(rh["theta"], rh["u_surf"], rh["u_mean/u_surf"])}
    out = []
    for k, t in enumerate(st["theta"]):
        if t in once(st["theta"]) and t in once(rh["theta"]) and st["tau_mode"][k] != "-":
            num = lambda name: np.nan if st[name][k] == "-" else float(st[name][k])
            fit = dict(tau=num("tau_mode"), tau_err=num("tau_mode_err"), period=num("mode_period"),
                       q=num("mode_q"), resolved=st["mode_resolved"][k] == "1")
            out.append((t, speed[t], fit))
    return out


def power_law(points):
    """(A, p, err A, err p, reduced chi^2) of tau = A u^p through (u, tau, tau_err) points, in
    the logs."""
    u, tau, err = (np.array(v, float) for v in zip(*points))
    x, y, w = np.log(u), np.log(tau), (tau / err) ** 2
    design = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(design.T @ (design * w[:, None]))
    coef = cov @ design.T @ (w * y)
    chi2 = np.sum(w * (y - design @ coef) ** 2) / max(len(x) - 2, 1)
    cov *= max(chi2, 1.0)
    a = np.exp(coef[0])
    return a, coef[1], a * np.sqrt(cov[0, 0]), np.sqrt(cov[1, 1]), chi2


def elastic(sets):
    """Each entry of every (label, entries) set marked: 'law' (resolved, its period within 30% of
    the median period of all resolved fits: the elastic mode's line, not a slow wander of z),
    'bound' (the elastic line, unresolved: tau_mode is longer), 'other' (another line) or 'none'
    (no fit)."""
    periods = [f["period"] for _, entries in sets for _, _, f in entries if f is not None and f["resolved"]]
    median = np.median(periods) if periods else np.nan
    def kind(f):
        if f is None:
            return "none"
        if not abs(f["period"] / median - 1) < 0.3:
            return "other"
        return "law" if f["resolved"] else "bound"
    return [(label, [(w, u, f, kind(f)) for w, u, f in entries]) for label, entries in sets]


def law_points(marked):
    return [(u, f["tau"], f["tau_err"]) for _, entries in marked for _, u, f, k in entries if k == "law"]


def mode_report(marked, every):
    lines = [f"# the elastic mode in pieces of {every:g} tau of each chain and in the sweep tables' stages: "
             "mode label piece_or_theta u tau_mode err period kind (law: in the power law)"]
    for label, entries in marked:
        for w, u, f, k in entries:
            fit = "none nan nan" if f is None else f"{f['tau']:.3f} {f['tau_err']:.3f} {f['period']:.3f}"
            lines.append(f"mode {label} {w} {u:.3f} {fit} {k}")
    points = law_points(marked)
    if len(points) >= 3:
        a, p, ea, ep, chi2 = power_law(points)
        lines.append(f"# tau_mode = A u^p over {len(points)} resolved fits of the elastic line: "
                     f"A = {a:.3f} +- {ea:.3f}, p = {p:.3f} +- {ep:.3f}, reduced chi^2 {chi2:.2f}")
    return "\n".join(lines) + "\n"


def mode_figure(marked, every, plt):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for label, entries in marked:
        law = [(u, f["tau"], f["tau_err"]) for _, u, f, k in entries if k == "law"]
        colour = ax.errorbar(*zip(*law), fmt="o", ms=4, label=label)[0].get_color() if law else \
            ax.plot([], [], "o", label=label)[0].get_color()
        for kind, marker in (("bound", "^"), ("other", "x")):
            pts = [(u, f["tau"]) for _, u, f, k in entries if k == kind]
            if pts:
                ax.plot(*zip(*pts), marker, mfc="none", color=colour)
    points = law_points(marked)
    if len(points) >= 3:
        a, p = power_law(points)[:2]
        u = np.geomspace(min(q[0] for q in points), max(q[0] for q in points), 50)
        ax.plot(u, a * u ** p, "k--", lw=0.8, label=f"{a:.2f} u^{p:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    return labelled(fig, ax, "mean velocity ($\\sqrt{gd}$)", "tau_mode ($\\tau$)",
                    f"pieces of {every:g} $\\tau$ and sweep stages; open: lower bounds, x: another line")


def report(flows, length, mode=None, t_from=0.0):
    lines = [f"# segments of {length:g} tau along each chain of holds: label start end u_mean_above_z0 z_std z_above_3.5"]
    for label, c in flows:
        lines.append(f"# {label}: {len(c['thetas'])} stages at {sorted(set(c['thetas']))} deg, "
                     f"{c['bounds'][-1]:.1f} tau; first / last window {c['u_windows'][0]:.3f} / {c['u_windows'][-1]:.3f}")
        lines.append(mean_line(label, c, t_from))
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
    ap.add_argument("--tables", nargs=3, action="append", default=[], metavar=("LABEL", "STAGES.txt", "RHEOLOGY.txt"),
                    help="with --mode-every: also a sweep's stages, from repose plot's STEM_stages.txt and STEM_rheology.txt")
    ap.add_argument("--from", dest="t_from", type=float, default=0.0, metavar="T",
                    help="the windows' mean velocity and --profiles from time T of each chain's clock on")
    ap.add_argument("--profiles", nargs=2, type=float, metavar=("U0", "U1"),
                    help="also the velocity profile of the windows with mean velocity above z_0 in [U0, U1)")
    ap.add_argument("--out", default=".")
    ap.add_argument("--stem", default="history")
    a = ap.parse_args()
    if not a.segments > 0:
        sys.exit(f"repose_history: --segments {a.segments:g}: the segment length must be a positive time in tau")
    if a.mode is not None and not a.mode[1] > a.mode[0]:
        sys.exit(f"repose_history: --mode {a.mode[0]:g} {a.mode[1]:g}: the interval must end after it starts")
    if a.mode_every is not None and not a.mode_every > 0:
        sys.exit(f"repose_history: --mode-every {a.mode_every:g}: the piece length must be a positive time in tau")
    if a.profiles is not None and not a.profiles[1] > a.profiles[0]:
        sys.exit(f"repose_history: --profiles {a.profiles[0]:g} {a.profiles[1]:g}: the speed range must end above its start")
    if any(len(f) < 2 for f in a.flow):
        sys.exit("repose_history: each --flow needs a label and at least one stage file")
    try:
        flows = [(f[0], chain([r for path in f[1:] for r in stages_of([path])])) for f in a.flow]
    except ValueError as e:
        sys.exit(f"repose_history: {e}")
    text = report(flows, a.segments, a.mode, a.t_from)
    if a.profiles:
        more, got = profile_report(flows, *a.profiles, a.t_from)
        text += more
    if a.mode_every:
        sets = [(label, mode_pieces(c, a.mode_every)) for label, c in flows]
        sets += [(label, stage_entries(st, rh)) for label, st, rh in a.tables]
        marked = elastic(sets)
        text += mode_report(marked, a.mode_every)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = figure(flows, a.segments, plt)
    os.makedirs(a.out, exist_ok=True)
    base = os.path.join(a.out, a.stem)
    write_atomically(base + ".png", lambda p: fig.savefig(p, dpi=120, format="png"))
    if a.mode_every:
        write_atomically(base + "_mode.png", lambda p: mode_figure(marked, a.mode_every, plt).savefig(p, dpi=120, format="png"))
    if a.profiles:
        write_atomically(base + "_profiles.png", lambda p: profile_figure(got, *a.profiles, plt).savefig(p, dpi=120, format="png"))
    write_atomically(base + ".txt", lambda p: open(p, "w").write(text))
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
