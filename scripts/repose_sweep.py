"""The sweep's figures and fits (imported by repose_plot.py): kinetic energy against time at each
angle (the paper's Fig. 2), and for every stage that ran the in-situ analysis, overlaid with one
colour per angle: Delta z^2(t) (Fig. 3), z(t) with base contacts (Fig. 4a), C(t)/C(0) of v_z
(Fig. 4b) and F(t) (Fig. 4c); P(f) overall, high-z and low-z of the stage with the most
configurations in both classes (Fig. 6); tau_c against theta with the fits tau_c ~ (theta - theta_r)^-gamma
and tau_c ~ tau_0 exp(A (theta - theta_r)^-p) (Fig. 7), with error bars from a block bootstrap.

tau_c: the decay time of the envelope of C(t)/C(0) of v_z (the reference sheet's definition),
from the stage's final correlator, taken as the time after which |C(t)| / C(0) stays below 1/e:
the first lag where E(t) = max over s >= t of |C(s)| / C(0) falls below 1/e (linear
interpolation between the correlator's lags). For a monotone decay E = C, so tau_c is the first
crossing of C below 1/e; for a C(t) that oscillates (near theta_r, with the pile's elastic mode,
docs/results.md) it is the end of the last swing above 1/e, which lies up to half a period before
the 1/e time of a smooth envelope through the peaks (tests/analysis/test_tau_c.sh). Envelopes
through the peaks proper were tried and dropped: noise at long lags splits a decay into lobes.
The first crossing of C itself below 1/e, which ends within the first quarter period of an
oscillation, is listed beside it as tau_1e, and so is tau_KE, the e-folding time of the stage's
kinetic energy (-1 / the slope of a straight line through ln KE(t); negative: a growing flow),
which unlike tau_c does not follow the pile's elastic period (docs/results.md). Error bars: each stage's windows are the
blocks; a bootstrap sample draws as many windows with replacement, sums their correlator sums
and origins (differences of the cumulative per-window results; lags longer than a window mix
neighbouring blocks, which the bootstrap then treats as independent) and recomputes tau_c; the
fits are repeated on every bootstrap sample, and the quoted errors are the standard deviations."""
import os

import numpy as np

from repose_mode import fit_mode

RESAMPLES = 200


def envelope(lag, c):
    """max over s >= t of |c(s)| / c(0), on c's lags."""
    return lag, np.maximum.accumulate(np.abs(c[::-1]))[::-1] / c[0]


def normalised(lag, c):
    return lag, c / c[0]


def tau_of(lag, c, curve=envelope):
    """First crossing below 1/e of the points curve(lag, c), joined by straight lines; nan if none."""
    if len(c) < 2 or not c[0] > 0:
        return np.nan
    t, r = curve(lag, c)
    below = np.nonzero(r < np.exp(-1.0))[0]
    if len(below) == 0 or below[0] == 0:
        return np.nan
    k = below[0]
    t0, t1, r0, r1 = t[k - 1], t[k], r[k - 1], r[k]
    return t0 + (np.exp(-1.0) - r0) * (t1 - t0) / (r1 - r0)


def window_blocks(stage):
    """Per-window (sums, origins) of C_z on the final lag grid (a window's lags are a prefix)."""
    final = stage["analysis/vacf"]
    lag = final["lag_time"][()]
    sums, origins = [], []
    prev_s, prev_o = np.zeros(len(lag)), np.zeros(len(lag))
    names = sorted(stage["windows"], key=lambda k: int(k.split("_")[1])) if "windows" in stage else []
    for w in names:
        v = stage["windows"][w]["analysis/vacf"]
        n = len(v["lag_time"])
        s, o = np.zeros(len(lag)), np.zeros(len(lag))
        o[:n] = v["origins"][()]
        s[:n] = v["z"][()] * o[:n]
        sums.append(s - prev_s)
        origins.append(o - prev_o)
        prev_s, prev_o = s, o
    return lag, np.array(sums), np.array(origins)


def ke_efolding(t, ke):
    """-1 / slope of the least-squares line through ln ke(t): the decay time (negative: growth)."""
    slope = np.polyfit(t - t[0], np.log(ke), 1)[0]
    return -1.0 / slope if slope != 0 else np.inf


def stage_tau(stage, rng):
    lag, sums, origins = window_blocks(stage)
    v = stage["analysis/vacf"]
    tau = tau_of(v["lag_time"][()], v["z"][()])
    samples = []
    if len(sums) >= 2:
        for _ in range(RESAMPLES):
            pick = rng.integers(0, len(sums), len(sums))
            o = origins[pick].sum(axis=0)
            ok = o > 0
            samples.append(tau_of(lag[ok], sums[pick].sum(axis=0)[ok] / o[ok]))
    return tau, np.array(samples)


def fit_power(x, tau):
    """ln tau = c - gamma ln x: returns gamma."""
    slope, _ = np.polyfit(np.log(x), np.log(tau), 1)
    return -slope


VF_P_GRID = np.linspace(0.05, 2.0, 196)


def fit_vf(x, tau):
    """ln tau = ln tau0 + A x^-p, p on a grid, (ln tau0, A) by least squares: returns (A, p, tau0)."""
    best = None
    for p in VF_P_GRID:
        design = np.vstack([np.ones_like(x), x ** -p]).T
        coef, res, *_ = np.linalg.lstsq(design, np.log(tau), rcond=None)
        r = float(res[0]) if len(res) else float(np.sum((design @ coef - np.log(tau)) ** 2))
        if best is None or r < best[0]:
            best = (r, coef[1], p, np.exp(coef[0]))
    return best[1], best[2], best[3]


def outcome_of(stage):
    o = stage.attrs["outcome"]
    return o.decode() if isinstance(o, bytes) else o


def stage_colours(plt, stages):
    """One colour per stage, by angle (viridis: low angles dark)."""
    th = [s.attrs["theta"] for s in stages]
    lo, hi = min(th), max(th)
    return [plt.cm.viridis(0.0 if hi == lo else (t - lo) / (hi - lo)) for t in th]


def overlay(plt, stages, draw, xlabel, ylabel, logx=True, logy=False):
    """One curve per stage that has data; draw(ax, stage, colour, label) returns False when it has none."""
    fig, ax = plt.subplots(figsize=(6, 4))
    drawn = 0
    for st, c in zip(stages, stage_colours(plt, stages)):
        drawn += bool(draw(ax, st, c, f"{st.attrs['theta']:.2f}"))
    ax.set_xscale("log" if logx else "linear")
    ax.set_yscale("log" if logy else "linear")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if drawn:
        ax.legend(fontsize=6, ncol=2, title=r"$\theta$ [deg]", title_fontsize=7)
    return fig, ax


def lag_curve(group, column, normalise=False):
    """A draw function for overlay(): column of the stage's group against its lags, from the
    first lag on (a log axis), or from lag 0 divided by its value there."""
    def draw(ax, st, c, label):
        if group not in st:
            return False
        g = st[group]
        lag, y = g["lag_time"][()], g[column][()]
        if normalise:
            if not y[0] > 0:
                return False
            y = y / y[0]
        else:
            lag, y = lag[1:], y[1:]
        ax.plot(lag, y, color=c, label=label)
        return True
    return draw


def draw_coordination(ax, st, c, label):
    ax.plot(st["thermo/time"][()], st["thermo/z_all"][()], color=c, label=label)
    return True


def pf_figure(plt, stages):
    """P(f) overall, high-z and low-z (the paper's Fig. 6) of the stage whose rarer class has the
    most configurations, i.e. where both are best sampled; None without P(f) data."""
    have = [s for s in stages if "analysis/pf" in s]
    if not have:
        return None
    st = max(have, key=lambda s: min(s["analysis/pf/low_z_configurations"][0], s["analysis/pf/high_z_configurations"][0]))
    from repose_plot import draw_force_distribution
    fig, ax = plt.subplots(figsize=(6, 4))
    draw_force_distribution(ax, st["analysis/pf"])
    ax.set_title(rf"$\theta$ = {st.attrs['theta']:.2f} deg", fontsize=9)
    return fig


def stage_figures(f, out, stem, save, plt, stages):
    fig, ax = overlay(plt, stages, lag_curve("analysis/msd", "z"), r"$t / \tau$", r"$\Delta z^2$ $[d^2]$", logy=True)
    save(fig, out, f"{stem}_sweep_msd")
    fig, ax = overlay(plt, stages, draw_coordination, r"$t / \tau$", "z (with base contacts)", logx=False)
    ax.axhline(4.0, color="gray", ls="--", lw=0.8)
    save(fig, out, f"{stem}_sweep_coordination")
    fig, ax = overlay(plt, stages, lag_curve("analysis/vacf", "z", normalise=True), r"$t / \tau$", r"$C(t) / C(0)$, $v_z$")
    ax.axhline(0, color="gray", lw=0.6)
    save(fig, out, f"{stem}_sweep_vacf")
    fig, ax = overlay(plt, stages, lag_curve("analysis/force_correlation", "total"), r"$t / \tau$", r"$F(t)$, total force")
    save(fig, out, f"{stem}_sweep_force_correlation")
    fig = pf_figure(plt, stages)
    if fig is not None:
        save(fig, out, f"{stem}_sweep_force_distribution")


def fit_tau_c(x, tau, samples):
    """The paper's two fits of tau_c against x = theta - theta_r (Fig. 7), each repeated on every
    bootstrap sample (samples[i][b]: stage i's b-th resample; a stage without samples keeps its
    tau): returns gamma, (A, p, tau0) and the bootstrap array of (gamma, A, p)."""
    gamma = fit_power(x, tau)
    vf = fit_vf(x, tau)
    boot = []
    for b in range(RESAMPLES):
        tb = np.array([s[b] if len(s) > b else t for t, s in zip(tau, samples)])
        if np.all(np.isfinite(tb)) and np.all(tb > 0):
            boot.append((fit_power(x, tb),) + fit_vf(x, tb)[:2])
    return gamma, vf, np.array(boot) if boot else np.full((1, 3), np.nan)


def stop_angle(sw, given=None):
    """(theta_r to fit against, or None; the tau_c file's first line). The sweep writes
    lo = hi = 0 when the flow never stopped: then there is no theta_r, unless one is given."""
    lo, hi = sw.attrs["theta_r_lo"], sw.attrs["theta_r_hi"]
    own = f"[{lo:.4f}, {hi:.4f}]" if hi > lo else None
    if given is not None:
        return given, f"theta_r = {given:.4f} deg as given (--theta-r), not the sweep's own " + (
            f"bracket {own}" if own else "(it has not stopped)")
    if own:
        return 0.5 * (lo + hi), f"theta_r in {own} deg (fits use the midpoint {0.5 * (lo + hi):.4f})"
    return None, "the flow did not stop at any angle of the sweep: no theta_r, so no fits"


def tau_c_rows(stages, theta_r):
    """(theta, tau_c, its bootstrap samples, tau_1e, tau_KE, the mode fit of z(t)) of every
    flowing stage above theta_r."""
    rng = np.random.default_rng(1)
    rows = []
    for st in stages:
        if outcome_of(st) in ("stopped", "started") or "analysis/vacf" not in st:
            continue
        if theta_r is not None and st.attrs["theta"] <= theta_r:
            continue
        tau, samples = stage_tau(st, rng)
        if np.isfinite(tau):
            v = st["analysis/vacf"]
            t = st["thermo/time"][()]
            rows.append((st.attrs["theta"], tau, samples, tau_of(v["lag_time"][()], v["z"][()], normalised),
                         ke_efolding(t, st["thermo/ke_trans"][()]), fit_mode(t, st["thermo/z_all"][()])))
    return rows


def draw_mode(ax, x, modes, used):
    """tau_mode of the stages whose z(t) rings at the elastic mode's period (within 25% of the
    median period of the `used` stages' fits; a flowing stage's fit may catch a slow wander of z
    instead): resolved ones with their errors, the others as lower bounds."""
    periods = [m["period"] for m, u in zip(modes, used) if m and u] or [m["period"] for m in modes if m]
    if not periods:
        return
    ref = np.median(periods)
    modes = [m if m and abs(m["period"] / ref - 1) < 0.25 else None for m in modes]
    ok = [i for i, m in enumerate(modes) if m and m["resolved"]]
    if ok:
        ax.errorbar(x[ok], [modes[i]["tau"] for i in ok], yerr=[modes[i]["tau_err"] for i in ok], fmt="s", color="C3",
                    label=r"$\tau_{mode}$ (z(t) as a damped oscillator)")
    bound = [i for i, m in enumerate(modes) if m and not m["resolved"]]
    if bound:
        ax.plot(x[bound], [modes[i]["tau"] for i in bound], "^", color="C3", mfc="none",
                label=r"$\tau_{mode}$ > (the stage is too short to resolve it)")


def tau_c_figure(stages, theta_r, first, out, stem, save, plt, fit_below=None):
    """Fig. 7: tau_c against theta - theta_r with both fits (over the stages at or below
    fit_below, when given), and STEM_tau_c.txt."""
    rows = tau_c_rows(stages, theta_r)
    lines = [first, "theta  tau_c  error  tau_1e  tau_KE  tau_mode  error  mode_resolved"]
    for th, tau, s, tau_1e, tau_ke, m in rows:
        mode = f"{m['tau']:.4g}  {m['tau_err']:.3g}  {int(m['resolved'])}" if m else "nan  nan  0"
        lines.append(f"{th:.4f}  {tau:.5g}  {np.nanstd(s) if len(s) else float('nan'):.3g}  {tau_1e:.5g}  {tau_ke:.4g}  {mode}")
    fitted = theta_r is not None
    fig, ax = plt.subplots(figsize=(5, 4))
    if rows:
        th = np.array([r[0] for r in rows])
        tau = np.array([r[1] for r in rows])
        err = np.array([np.nanstd(r[2]) if len(r[2]) else np.nan for r in rows])
        x = th - theta_r if fitted else th
        used = th <= fit_below + 1e-9 if fit_below is not None else np.ones(len(th), bool)
        ax.errorbar(x[used], tau[used], yerr=err[used], fmt="o", label=r"$\tau_c$")
        if not used.all():
            ax.errorbar(x[~used], tau[~used], yerr=err[~used], fmt="o", mfc="none", color="0.5",
                        label=rf"$\tau_c$, $\theta$ > {fit_below:g} (not fitted)")
        draw_mode(ax, x, [r[5] for r in rows], used)
        if fitted and used.sum() >= 3:
            xu, tu = x[used], tau[used]
            gamma, (a, p, tau0), boot = fit_tau_c(xu, tu, [r[2] for r, u in zip(rows, used) if u])
            xs = np.linspace(xu.min(), xu.max(), 100)
            ax.plot(xs, np.exp(np.polyfit(np.log(xu), np.log(tu), 1)[1]) * xs ** -gamma, "--",
                    label=rf"$(\theta-\theta_r)^{{-\gamma}}$, $\gamma$ = {gamma:.2f} $\pm$ {np.nanstd(boot[:, 0]):.2f}")
            ax.plot(xs, tau0 * np.exp(a * xs ** -p), ":",
                    label=rf"VF: A = {a:.2f} $\pm$ {np.nanstd(boot[:, 1]):.2f}, p = {p:.2f} $\pm$ {np.nanstd(boot[:, 2]):.2f}")
            if fit_below is not None:
                lines.append(f"fits over the {used.sum()} stages at or below {fit_below:g} deg (--fit-below)")
            lines.append(f"power law: gamma = {gamma:.4f} +- {np.nanstd(boot[:, 0]):.4f}")
            lines.append(f"Vogel-Fulcher: A = {a:.4f} +- {np.nanstd(boot[:, 1]):.4f}, p = {p:.4f} +- {np.nanstd(boot[:, 2]):.4f}, tau0 = {tau0:.4g}")
            if p in (VF_P_GRID[0], VF_P_GRID[-1]):
                lines.append(f"(p at the end of its grid, {VF_P_GRID[0]:g} to {VF_P_GRID[-1]:g}: these stages do not constrain the Vogel-Fulcher form)")
            lines.append(f"(paper: gamma ~ 0.65, A ~ 0.66, p ~ 0.39; {len(boot)} bootstrap fits)")
        elif fitted:
            lines.append(f"no fits: {used.sum()} stages to fit, 3 needed")
        ax.set_xscale("log" if fitted else "linear")
        ax.set_yscale("log")
        ax.legend(fontsize=6, loc="lower left")
    ax.set_xlabel(r"$\theta - \theta_r$ [deg]" if fitted else r"$\theta$ [deg] (no $\theta_r$: the flow did not stop)")
    ax.set_ylabel(r"$\tau_c$, $\tau_{mode}$ $[\sqrt{d/g}]$")
    save(fig, out, f"{stem}_tau_c")
    path = os.path.join(out, f"{stem}_tau_c.txt")
    with open(path, "w") as t:
        t.write("\n".join(lines) + "\n")
    print(f"wrote {path}")
    print("\n".join(lines))


def tilt_figure(sw, tilts, out, stem, save, plt):
    """The ramps' (sweep.lower_rate, sweep.tilt_rate) kinetic energy against the ramp's angle, with
    ke_stop and ke_start and the brackets theta_r and theta_m (the sweep's attributes)."""
    if not tilts:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for st in tilts:
        ax.semilogy(st["thermo/theta"][()], st["thermo/ke_trans"][()],
                    label=f"from {st.attrs['theta']:.2f} deg at {st.attrs['tilt_rate']:+g} deg/tau ({outcome_of(st)})")
    for name, tex, color in (("theta_r", r"\theta_r", "C7"), ("theta_m", r"\theta_m", "0.85")):
        lo, hi = sw.attrs[f"{name}_lo"], sw.attrs[f"{name}_hi"]
        if hi > 0:
            ax.axvspan(lo, hi, color=color, alpha=0.5, label=rf"${tex}$: {lo:.3f} to {hi:.3f} deg")
    for key, ls in (("ke_stop", ":"), ("ke_start", "--")):
        if key in sw.attrs:
            ax.axhline(sw.attrs[key], color="0.5", lw=0.8, ls=ls, label=key)
    ax.set_xlabel(r"$\theta$ [deg] (the ramp's)")
    ax.set_ylabel(r"kinetic energy per flowing particle $[m g d]$")
    ax.legend(fontsize=7)
    save(fig, out, f"{stem}_tilt")


def sweep_figures(f, out, stem, save, plt, theta_r_given=None, fit_below=None):
    """Every figure of a sweep's output. theta_r_given: fit tau_c against this stop angle instead
    of the sweep's own bracket (a sweep that has not stopped yet, or the fits' sensitivity to it);
    fit_below: fit only the stages at or below this angle (the paper fits the intermittent regime)."""
    sw = f["sweep"]
    stages = [sw[k] for k in sorted((k for k in sw if k.startswith("stage_")), key=lambda k: int(k.split("_")[1]))]
    fig, ax = plt.subplots(figsize=(6, 4))
    for st in stages:
        tilt = f" tilted at {st.attrs['tilt_rate']:+g} deg/tau" if "tilt_rate" in st.attrs else ""
        ax.semilogy(st["thermo/time"][()], st["thermo/ke_trans"][()], label=f"{st.attrs['theta']:.2f}{tilt} ({outcome_of(st)})")
    ax.set_xlabel(r"$t / \tau$")
    ax.set_ylabel(r"kinetic energy per flowing particle $[m g d]$")
    ax.legend(fontsize=6, ncol=2)
    save(fig, out, f"{stem}_sweep_kinetic_energy")
    tilt_figure(sw, [st for st in stages if "thermo/theta" in st], out, stem, save, plt)
    stage_figures(f, out, stem, save, plt, stages)
    tau_c_figure(stages, *stop_angle(sw, theta_r_given), out, stem, save, plt, fit_below)
    from repose_stages import table
    path = os.path.join(out, f"{stem}_stages.txt")
    with open(path, "w") as t:
        t.write("\n".join(table(stages)) + "\n")
    print(f"wrote {path} (the paper's observables stage by stage, scripts/repose_stages.py)")
    rheology_figures(sw, out, stem, save, plt)


def rheology_figures(sw, out, stem, save, plt):
    """scripts/repose_rheology.py's table and figure for the stages with depth profiles."""
    from repose_rheology import figure, sweep_rows, table
    found = sweep_rows(sw)
    if not found:
        return
    rows = [found[k] for k in sorted(found)]
    report, fit = table(rows)
    save(figure(rows, fit, plt), out, f"{stem}_rheology")
    path = os.path.join(out, f"{stem}_rheology.txt")
    with open(path, "w") as t:
        t.write(report)
    print(f"wrote {path}")
