#!/usr/bin/env python3
"""The rheology of a sweep's stages from their depth profiles (/analysis/profiles): the Bagnold
profile, the local mu(I) and the momentum balance of a flow that is not quite steady.

For every stage of the given `repose sweep` outputs (the final file, or the per-stage files a
sweep under way writes, out/NAME.h5.stage_K.h5), with its profiles averaged over the whole stage:
- the layer: phi_bulk, the median phi of the bins above 80% of the largest; the base and the
  free surface where phi crosses phi_bulk / 2 (linear interpolation); h between them. The bulk
  bins are those with phi >= 0.9 phi_bulk, away from both.
- Bagnold (Silbert et al., PRE 64, 051302 (2001)): u(zeta) = u_0 + c (h^{3/2} - (h - zeta)^{3/2}),
  zeta = z - base, fitted to the bulk bins (linear least squares). A constant inertial number
  gives this profile; its I = 3/2 c d / sqrt(phi_bulk g cos theta) follows from
  sigma_zz = phi rho_p g cos theta (h - zeta). u_surf is the fit at zeta = h, u_mean the
  mass-weighted mean of every bin (sum phi u / sum phi): 3/5 of u_surf for the profile with u_0 = 0.
- mu(I): the bulk bins' mean I and mu = |sigma_xz| / sigma_zz (the engine's, docs/analysis.md);
  over the bins between 0.2 h and 0.8 h above the base (clear of the base's layering and of the
  surface, where I grows without bound) of the stages that ended steady, mu = mu_s + b I by least squares,
  theta_s = atan(mu_s) (a stage that ran into its window limit can average a flow far from
  local equilibrium, such as the first stage's start from rest; the bins of one stage are not
  independent, so the quoted errors are the fit's, a lower bound; mu(I) is concave, so a line
  through I ~ 0.1 overestimates mu_s).
- Momentum balance: the material above the centre z_0 of the lowest bulk bin feels gravity and
  the stress at z_0 (contacts and momentum flux), so its mean velocity changes at
  a = g (sin theta - mu(z_0) cos theta), and sigma_zz(z_0) = rho_p g cos theta (mass above z_0 per
  area) holds without vertical acceleration. a_pred uses the stage's mu(z_0); a_meas is the slope
  of the mean velocity above z_0 over the stage's windows (each window's profile from the
  difference of the cumulative ones, mass and momentum per bin exactly), with its standard error;
  a_pred's error is cos theta times the standard error of mu(z_0) over the windows (2 tau each,
  taken as independent). rho_p, from sigma_zz(z_0), is returned in units of the density of a
  sphere of mass m and diameter d, 6 m / (pi d^3): 1 for the paper's spheres.
- Relaxation: u_ss + A exp(-t / tau) fitted to the windows' mean velocities above z_0 (stages of
  8 windows or more), against what the mu(I) line predicts for a Bagnold layer of the stage's h
  and phi (the momentum balance above with mu = mu_s + b I and I = 2.5 u_mean / (h^1.5
  sqrt(phi g cos theta)) d): u_ss = 0.4 I_ss sqrt(phi g cos theta) h^1.5 / d with
  I_ss = (tan theta - mu_s) / b, and tau = h^1.5 sqrt(phi cos theta) / (2.5 b cos theta), which
  hardly depends on theta: a stage needs several tau to become steady.
- The descent: the same relaxation chained through the lowering stages, each for its own
  duration, from the measured first window of the second stage: a prediction of every window's
  mean velocity with no free parameter (mu_s and b come from the profiles' stresses, not from the
  velocities), which tells how far behind its steady states the protocol leaves the flow.
Reduced units throughout: d = m = g = 1, as the configuration's defaults (docs/config.md).

- The forecast (--forecast CONFIG.toml): the descent run on from the last stage given under
  that configuration's sweep protocol, stage lengths from the change test applied to u^2: where
  the sweep will stop and how far behind the steady states it will be, before paying for it.
- A given line (--line MU_S B): the predictions above use it instead of the line fitted to these
  stages, for stages that are not steady themselves (a flow raised from below, whose relaxation
  tests another sweep's mu(I)).

- Segments (--segments TAU): each stage cut into pieces of TAU from its start, with the mean
  velocity above z0 (the windows whose midpoints fall in the piece), the standard deviation of
  z (thermo rows) and the share of rows with z > 3.5: how a long stage's flow and its
  intermittent signatures evolve along it.

Usage: repose_rheology.py SWEEP.h5 [STAGE.h5 ...] [--out DIR] [--stem NAME] [--forecast CONFIG.toml]
       [--line MU_S B] [--segments TAU]
Writes DIR/NAME.txt (the table and the fit) and DIR/NAME.png. `repose plot SWEEP.h5` draws the
same figure and table (NAME_rheology.*)."""
import argparse
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from repose_flow_rule import text  # noqa: E402


def crossings(z, phi, level):
    """The first rise of phi through level and its last fall, linearly interpolated."""
    above = np.nonzero(phi >= level)[0]
    lo, hi = above[0], above[-1]
    base = z[lo] if lo == 0 else z[lo - 1] + (level - phi[lo - 1]) * (z[lo] - z[lo - 1]) / (phi[lo] - phi[lo - 1])
    top = z[hi] if hi == len(z) - 1 else z[hi] + (phi[hi] - level) * (z[hi + 1] - z[hi]) / (phi[hi] - phi[hi + 1])
    return base, top


def layer(z, phi):
    """(phi_bulk, base, top, the bulk bins' mask)."""
    bulk = np.median(phi[phi > 0.8 * phi.max()])
    base, top = crossings(z, phi, 0.5 * bulk)
    return bulk, base, top, (phi >= 0.9 * bulk) & (z > base) & (z < top)


def bagnold_fit(zeta, u, h):
    """(u_0, c) of u = u_0 + c (h^1.5 - (h - zeta)^1.5) by least squares."""
    shape = h ** 1.5 - np.clip(h - zeta, 0.0, None) ** 1.5
    (u0, c), *_ = np.linalg.lstsq(np.column_stack([np.ones_like(zeta), shape]), u, rcond=None)
    return u0, c


def window_means(stage, b0):
    """Per window of the stage, from the cumulative window profiles (mass ~ phi n and momentum
    ~ u phi n per bin; the stress times n, whose one nonlinear part, M u_x u_z / V in the kinetic
    stress, vanishes with u_z): the mean velocity of the bins above b0 (half of bin b0 counted),
    mu at b0 and the window's velocity profile (nan in bins the window left empty)."""
    names = sorted(stage["windows"], key=lambda k: int(k.split("_")[1]))
    means, mus, profiles, prev = [], [], [], (0.0, 0.0, 0.0)
    for w in names:
        p = stage["windows"][w]["analysis/profiles"]
        n = float(p["samples"][()][0])
        m = p["packing_fraction"][()] * n
        cum = (m, p["velocity"][()][:, 0] * m, p["stress"][()][b0] * n)
        dm, dp, ds = (c - q for c, q in zip(cum, prev))
        weight = np.zeros_like(dm)
        weight[b0 + 1:] = 1.0
        weight[b0] = 0.5
        means.append(np.sum(weight * dp) / np.sum(weight * dm))
        mus.append(abs(ds[0, 2]) / ds[2, 2])
        profiles.append(np.divide(dp, dm, out=np.full_like(dp, np.nan), where=dm > 1e-12 * m.max()))
        prev = cum
    return np.array(means), np.array(mus), np.array(profiles)


def slope(t, y):
    """Least-squares slope and its standard error."""
    if len(t) < 3:
        return np.nan, np.nan
    a = np.column_stack([t - t.mean(), np.ones_like(t)])
    coef, res, *_ = np.linalg.lstsq(a, y, rcond=None)
    resid = y - a @ coef
    return coef[0], np.sqrt(resid @ resid / (len(t) - 2) / np.sum((t - t.mean()) ** 2))


def stage_rheology(stage):
    theta = float(stage.attrs["theta"])
    p = stage["analysis/profiles"]
    z, phi = p["z"][()], p["packing_fraction"][()]
    u, s = p["velocity"][()][:, 0], p["stress"][()]
    inertial, mu = p["inertial_number"][()], p["mu"][()]
    bulk, base, top, band = layer(z, phi)
    h = top - base
    u0, c = bagnold_fit(z[band] - base, u[band], h)
    th = np.radians(theta)
    b0 = np.nonzero(band)[0][0]
    core = band & (z - base > 0.2 * h) & (z - base < 0.8 * h)
    dz = z[1] - z[0]
    mass_above = dz * (0.5 * phi[b0] + phi[b0 + 1:].sum())  # per area, in units of rho_p
    r = dict(theta=theta, outcome=text(stage.attrs.get("outcome", "")), windows=len(stage.get("windows", [])),
             phi=bulk, h=h, u0=u0, u_surf=u0 + c * h ** 1.5, u_mean=np.sum(phi * u) / np.sum(phi),
             I_bagnold=1.5 * c / np.sqrt(bulk * np.cos(th)), I=inertial[band].mean(), mu=mu[band].mean(),
             mu_0=mu[b0], a_pred=np.sin(th) - mu[b0] * np.cos(th),
             rho=s[b0, 2, 2] / (mass_above * np.cos(th)) / (6.0 / np.pi),
             rms_fit=np.sqrt(np.mean((u[band] - u0 - c * (h ** 1.5 - (h - z[band] + base) ** 1.5)) ** 2)),
             core_I=inertial[core], core_mu=mu[core], z=z, zeta=z - base, u_profile=u, phi_profile=phi)
    r["a_meas"], r["a_err"], r["a_pred_err"] = np.nan, np.nan, np.nan
    if r["windows"] >= 3:
        start, span = stage_clock(stage["thermo/time"][()])
        mid = start + (np.arange(r["windows"]) + 0.5) * span / r["windows"]
        means, mus, r["u_profiles"] = window_means(stage, b0)
        r["a_meas"], r["a_err"] = slope(mid, means)
        r["a_pred_err"] = np.cos(th) * np.std(mus, ddof=1) / np.sqrt(len(mus))
        r["u_first"], r["u_end"] = means[0], means[-1]
        r["relax"] = relaxation_fit(mid - mid[0], means, span)
        r["t_windows"], r["u_windows"], r["span"] = mid, means, span
    if "thermo/z_all" in stage:
        r["thermo_t"], r["z_all"] = stage["thermo/time"][()], stage["thermo/z_all"][()]
    return r


def stage_clock(t):
    """(start, span) of a stage from its thermo times: the engine writes a row at the end of each
    interval, so the first row comes one interval after the start."""
    span = (t[-1] - t[0]) * len(t) / (len(t) - 1)
    return t[0] - span / len(t), span


def segments(r, length):
    """The stage cut into segments of `length` tau from its start, the last one ending with the
    stage: (start, end, the mean of the windows' mean velocities above z0 whose midpoints lie in
    the segment (one on a boundary counts in the later), the standard deviation of z_all over the
    thermo intervals in it, the share of those with z_all > 3.5, a high-z configuration as
    repose_stages.py counts them). How a long stage's flow and its intermittent signatures
    change along it (docs/results.md's 25 tau tables)."""
    t, z = r["thermo_t"], r["z_all"]
    start, span = stage_clock(t)
    step = span / len(t)
    centre, eps = t - 0.5 * step, 1e-6 * step  # eps: a midpoint on a boundary, up to round-off
    out = []
    for k in range(int(np.ceil(span / length - 1e-9))):
        a, b = start + k * length, start + (k + 1) * length
        u = r["u_windows"][(r["t_windows"] >= a - eps) & (r["t_windows"] < b - eps)]
        zz = z[(centre >= a) & (centre < b)]
        out.append((k * length, min((k + 1) * length, span), u.mean() if len(u) else np.nan, zz.std(), (zz > 3.5).mean()))
    return out


def relaxation_fit(t, u, span):
    """(u_ss, tau) of u_ss + A exp(-t / tau) through the windows' mean velocities, with their
    standard errors; nans with fewer than 8 windows or where the fit fails."""
    if len(t) < 8:
        return np.full(4, np.nan)
    from scipy.optimize import curve_fit
    model = lambda t, u_ss, a, tau: u_ss + a * np.exp(-t / tau)
    try:
        p, cov = curve_fit(model, t, u, p0=(u[-1], u[0] - u[-1], 0.5 * span),
                           bounds=([-np.inf, -np.inf, 0.05 * span], [np.inf, np.inf, 100 * span]), maxfev=20000)
    except (RuntimeError, ValueError):
        return np.full(4, np.nan)
    err = np.sqrt(np.diag(cov))
    return np.array([p[0], err[0], p[2], err[2]])


def line_relaxation(r, mu_s, b):
    """The momentum balance du/dt = (u_ss - u) / tau that mu = mu_s + b I gives a Bagnold layer
    of the stage's h and phi: u_ss = 0.4 I_ss sqrt(phi g cos theta) h^1.5 / d with
    I_ss = (tan theta - mu_s) / b, negative below theta_s (an asymptote the flow never reaches:
    it stops at u = 0), and tau = h^1.5 sqrt(phi cos theta) / (2.5 b cos theta) sqrt(d / g)."""
    th = np.radians(r["theta"])
    shape = np.sqrt(r["phi"] * np.cos(th)) * r["h"] ** 1.5
    return 0.4 * (np.tan(th) - mu_s) / b * shape, shape / (2.5 * b * np.cos(th))


def predicted_relaxation(r, mu_s, b):
    """line_relaxation's steady velocity (none if tan theta <= mu_s) and relaxation time."""
    u_ss, tau = line_relaxation(r, mu_s, b)
    return (u_ss if u_ss > 0 else np.nan), tau


def relax(u, dt, u_ss, tau):
    """u after dt of du/dt = (u_ss - u) / tau, held at 0 once it gets there (a stopped layer)."""
    return max(0.0, u_ss + (u - u_ss) * np.exp(-dt / tau)) if u > 0 else 0.0


def relative_rms(predicted, measured):
    return np.sqrt(np.mean((predicted - measured) ** 2) / np.mean(measured ** 2))


def descent(rows, mu_s, b):
    """The mean velocity above z_0 through the sweep's descent, predicted window by window with no
    free parameter: from the measured first window of the second stage (the first stage starts
    from rest, its profile still developing), each stage relaxes by line_relaxation for its own
    theta, h and phi over its own duration, and hands its velocity on to the next. The descent ends
    where theta first goes up (the bisection trials and the raising restart from stored states).
    Returns [(stage, t, measured, predicted)] per window; empty for fewer than two stages."""
    chain = [1] if len(rows) > 1 and "u_windows" in rows[1] else []
    while chain and chain[-1] + 1 < len(rows) and "u_windows" in rows[chain[-1] + 1] \
            and rows[chain[-1] + 1]["theta"] < rows[chain[-1]]["theta"]:
        chain.append(chain[-1] + 1)
    out, u, t = [], None, None
    for k in chain:
        r = rows[k]
        u_ss, tau = line_relaxation(r, mu_s, b)
        start = r["t_windows"][0] - 0.5 * r["span"] / len(r["t_windows"])
        if u is None:
            u, t = r["u_windows"][0], r["t_windows"][0]
        else:
            u, t = relax(u, start - t, u_ss, tau), start
        for tw, meas in zip(r["t_windows"], r["u_windows"]):
            u, t = relax(u, tw - t, u_ss, tau), tw
            out.append((k, tw, meas, u))
        end = start + r["span"]
        u, t = relax(u, end - t, u_ss, tau), end
    return out


def sweep_rows(sw):
    """{stage number: rheology} of an open /sweep group's stages that have depth profiles."""
    return {int(k.split("_")[1]): stage_rheology(sw[k]) for k in sw
            if k.startswith("stage_") and "analysis/profiles/velocity" in sw[k]}


def stages_of(paths):
    found = {}
    for path in paths:
        with h5py.File(path, "r") as f:
            if "sweep" not in f:
                sys.exit(f"repose_rheology: {path} is not a `repose sweep` output (no /sweep)")
            found.update(sweep_rows(f["sweep"]))
    if not found:
        sys.exit("repose_rheology: no stage with depth profiles in " + " ".join(paths))
    return [found[k] for k in sorted(found)]


def mu_of_i(rows):
    """mu = mu_s + b I over the steady stages' bulk bins: (mu_s, b, their standard errors)."""
    steady = [r for r in rows if r["outcome"] == "steady"] or rows
    i = np.concatenate([r["core_I"] for r in steady])
    m = np.concatenate([r["core_mu"] for r in steady])
    a = np.column_stack([np.ones_like(i), i])
    coef, *_ = np.linalg.lstsq(a, m, rcond=None)
    resid = m - a @ coef
    cov = np.linalg.inv(a.T @ a) * (resid @ resid) / max(len(m) - 2, 1)
    return coef[0], coef[1], np.sqrt(cov[0, 0]), np.sqrt(cov[1, 1])


def table(rows, line=None, segment=None):
    """The report, and the mu(I) line (mu_s, b) it used: `line` where given, else fitted to the
    stages' steady bins (mu_of_i); with `segment` (tau), each stage's segments too."""
    head = ("# stage theta outcome windows phi_bulk h u_surf u_mean/u_surf u_0 rms_fit/u_surf I_bagnold I mu "
            "tan_theta mu(z0) a_pred a_pred_err a_meas a_meas_err rho_p/rho_sphere")
    lines = [head]
    for k, r in enumerate(rows):
        lines.append(f"{k} {r['theta']:.3f} {r['outcome'].replace(' ', '_') or '-'} {r['windows']} {r['phi']:.4f} "
                     f"{r['h']:.2f} {r['u_surf']:.3f} {r['u_mean'] / r['u_surf']:.4f} {r['u0']:.3f} "
                     f"{r['rms_fit'] / r['u_surf']:.4f} {r['I_bagnold']:.4f} {r['I']:.4f} {r['mu']:.4f} "
                     f"{np.tan(np.radians(r['theta'])):.4f} {r['mu_0']:.4f} {r['a_pred']:.3e} {r['a_pred_err']:.1e} {r['a_meas']:.3e} "
                     f"{r['a_err']:.1e} {r['rho']:.4f}")
    if line is None:
        mu_s, b, e_mu, e_b = mu_of_i(rows)
        lines.append(f"# mu(I) = mu_s + b I over the steady stages' bins from 0.2 h to 0.8 h: mu_s = {mu_s:.4f} +- {e_mu:.4f}, "
                     f"b = {b:.3f} +- {e_b:.3f}, theta_s = atan(mu_s) = {np.degrees(np.arctan(mu_s)):.2f} deg")
    else:
        mu_s, b = line
        lines.append(f"# mu(I) = mu_s + b I given (--line), not fitted: mu_s = {mu_s:.4f}, b = {b:.3f}, "
                     f"theta_s = atan(mu_s) = {np.degrees(np.arctan(mu_s)):.2f} deg")
    lines.append("# relaxation of the mean velocity above z0: stage theta u_first u_end u_ss_fit u_ss_err tau_fit tau_err "
                 "u_ss_pred tau_pred")
    for k, r in enumerate(rows):
        if "relax" in r and np.isfinite(r["relax"][0]):
            u_ss, tau = predicted_relaxation(r, mu_s, b)
            f = r["relax"]
            lines.append(f"# {k} {r['theta']:.3f} {r['u_first']:.3f} {r['u_end']:.3f} {f[0]:.3f} {f[1]:.3f} {f[2]:.1f} {f[3]:.1f} "
                         f"{u_ss:.3f} {tau:.1f}")
    chain = descent(rows, mu_s, b)
    if chain:
        meas, pred = np.array([c[2] for c in chain]), np.array([c[3] for c in chain])
        lines.append(f"# descent predicted by the mu(I) line from stage {chain[0][0]}'s first window (no free parameter): "
                     f"rms(predicted - measured) / rms(measured) = {relative_rms(pred, meas):.3f} over {len(chain)} windows; "
                     "per stage: stage theta u_end u_end_pred")
        for k in sorted({c[0] for c in chain}):
            last = [c for c in chain if c[0] == k][-1]
            lines.append(f"# {k} {rows[k]['theta']:.3f} {last[2]:.3f} {last[3]:.3f}")
    if segment:
        lines.append(f"# segments of {segment:g} tau: stage theta t_from t_to u_mean z_std z_above_3.5")
        for k, r in enumerate(rows):
            if "z_all" in r and "u_windows" in r:
                lines += [f"# {k} {r['theta']:.3f} {a:g} {b:g} {u:.3f} {zs:.2f} {hi:.3f}" for a, b, u, zs, hi in segments(r, segment)]
    return "\n".join(lines) + "\n", (mu_s, b)


def figure(rows, fit, plt):
    """Velocity profiles, mu(I) and the momentum balance of the flowing stages (stopped piles left out)."""
    rows = [r for r in rows if r["outcome"] not in ("stopped", "started")] or rows
    fig, ax = plt.subplots(1, 4, figsize=(18, 4.2))
    colours = plt.cm.viridis(np.linspace(0, 1, len(rows)))
    for r, col in zip(rows, colours):
        keep = r["phi_profile"] > 0.25 * r["phi"]
        ax[0].plot(r["u_profile"][keep] / r["u_surf"], r["zeta"][keep] / r["h"], "o", ms=3, color=col,
                   label=f"{r['theta']:.1f}")
        ax[1].plot(r["core_I"], r["core_mu"], ".", color=col)
        ax[2].errorbar(r["a_pred"], r["a_meas"], xerr=r["a_pred_err"], yerr=r["a_err"], fmt="o", color=col)
    zeta = np.linspace(0, 1, 100)
    ax[0].plot(1 - (1 - zeta) ** 1.5, zeta, "k-", label="Bagnold")
    ax[0].set(xlabel="u / u_surf", ylabel="(z - base) / h", title="velocity profiles")
    ax[0].legend(fontsize=7, title="theta (deg)", title_fontsize=7)
    i = np.linspace(0, max(r["core_I"].max() for r in rows) * 1.1, 50)
    ax[1].plot(i, fit[0] + fit[1] * i, "k-", label=f"mu_s = {fit[0]:.4f}")
    ax[1].set(xlabel="I", ylabel="mu = |sigma_xz| / sigma_zz", title="local rheology (0.2 h to 0.8 h)")
    ax[1].legend(fontsize=8)
    lim = max(max(abs(r["a_pred"]) for r in rows), 1e-3) * 1.2
    ax[2].plot([-lim, lim], [-lim, lim], "k-", lw=0.8)
    ax[2].set(xlabel="g (sin theta - mu(z0) cos theta)  [g]", ylabel="d<u>/dt measured  [g]",
              title="momentum balance", xlim=(-lim, lim), ylim=(-lim, lim))
    chain = np.array([c[1:] for c in descent(rows, *fit)]).reshape(-1, 3)
    ax[3].plot(chain[:, 0], chain[:, 1], "o", ms=3, label="measured")
    ax[3].plot(chain[:, 0], chain[:, 2], "k-", label="mu(I) line, from the first point")
    ax[3].set(xlabel="t  [sqrt(d / g)]", ylabel="mean velocity above z0  [sqrt(g d)]", title="the descent")
    ax[3].legend(fontsize=8)
    fig.tight_layout()
    return fig


SWEEP_DEFAULTS = dict(step=0.5, fine_step=0.1, fine_below=-90.0, theta_end=18.0, window=20000, min_windows=3,
                      max_windows=25, steady_tolerance=0.05)  # docs/config.md, [sweep]


def forecast(rows, mu_s, b, sweep, dt):
    """The rest of the descent run forward from the last stage's end with the same relaxation, under
    the protocol of `sweep` (the [sweep] table of a configuration; SWEEP_DEFAULTS for keys it
    lacks) and the time step dt: each stage ends when the velocity reaches 0 (stopped), when the
    change test (as `repose sweep`'s, applied to u^2: the kinetic energy without its
    fluctuations) passes after min_windows, or at max_windows; the angles follow the sweep's
    step and fine_step down to theta_end. Returns [(theta, windows, outcome, u at the end,
    the line's u_ss)] up to the first stop."""
    p = {**SWEEP_DEFAULTS, **sweep}
    last, window = rows[-1], p["window"] * dt
    if "u_windows" not in last:
        sys.exit(f"repose_rheology: the last stage ({last['theta']:.3f} deg) has fewer than 3 windows to forecast from")
    u_ss, tau = line_relaxation(last, mu_s, b)
    u, theta, out = relax(last["u_windows"][-1], 0.5 * window, u_ss, tau), last["theta"], []
    while theta > p["theta_end"] + 1e-9:
        coarse = theta - p["step"]
        theta = max(theta - p["fine_step"] if coarse < p["fine_below"] else coarse, p["theta_end"])
        u_ss, tau = line_relaxation({**last, "theta": theta}, mu_s, b)
        energies, outcome = [], "window limit"
        while len(energies) < p["max_windows"]:
            u = relax(u, window, u_ss, tau)
            energies.append(u * u)
            if u == 0:
                outcome = "stopped"
                break
            if len(energies) >= p["min_windows"] and steady_by_change(energies, p["min_windows"], p["steady_tolerance"]):
                outcome = "steady"
                break
        out.append((theta, len(energies), outcome, u, u_ss))
        if outcome == "stopped":
            break
    return out


def steady_by_change(m, span, tolerance):
    """`repose sweep`'s change test (analysis/AngleSweep.hpp, kinetic_energy_steady)."""
    span = max(3, span)
    rel = lambda a, b: abs(a - b) / abs(b)
    return len(m) >= span and all(rel(m[-1 - k], m[-2 - k]) < tolerance for k in (0, 1)) and \
        rel(m[-1], m[-span]) < tolerance


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("--out", default=".")
    ap.add_argument("--stem", default="rheology")
    ap.add_argument("--forecast", metavar="CONFIG.toml",
                    help="also run the rest of the descent forward under this configuration's [sweep] protocol")
    ap.add_argument("--line", nargs=2, type=float, metavar=("MU_S", "B"),
                    help="use this mu(I) line (from another sweep's steady stages) instead of fitting one to these stages")
    ap.add_argument("--segments", type=float, metavar="TAU",
                    help="also tabulate each stage in segments of TAU: mean velocity, std of z, share of z > 3.5")
    a = ap.parse_args()
    if a.segments is not None and not a.segments > 0:
        sys.exit(f"repose_rheology: --segments {a.segments:g}: the segment length must be a positive time in tau")
    rows = stages_of(a.files)
    report, fit = table(rows, a.line, a.segments)
    if a.forecast:
        import tomllib
        with open(a.forecast, "rb") as f:
            config = tomllib.load(f)
        lines = [f"# forecast under {a.forecast}'s [sweep], from the end of the {rows[-1]['theta']:.3f} deg stage: "
                 "theta windows outcome u_end u_ss_line"]
        for theta, n, outcome, u, u_ss in forecast(rows, *fit, config.get("sweep", {}), config.get("run", {}).get("dt", 1e-4)):
            lines.append(f"# {theta:.3f} {n} {outcome.replace(' ', '_')} {u:.3f} {u_ss:.3f}")
        report += "\n".join(lines) + "\n"
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, a.stem + ".txt"), "w") as f:
        f.write(report)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure(rows, fit, plt).savefig(os.path.join(a.out, a.stem + ".png"), dpi=120)
    sys.stdout.write(report)


if __name__ == "__main__":
    main()
