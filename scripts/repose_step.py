"""A pile's response to a step in theta: the mean downslope displacement of its flowing spheres
against time, from a run's particle frames (`output.snapshot_every`) and the state it started
from, and how far its first swing overshoots where it settles.

A pile at rest loaded by a sudden step of the tilt does not move straight to its new elastic
equilibrium: its shear mode rings, and the first swing carries the contacts beyond the load they
will settle at. For a linear oscillator the first peak is 1 + exp(-pi zeta / sqrt(1 - zeta^2)) times
the final displacement (2 undamped); a step of the angle then loads the pile for a moment as a
larger step would. The measures:
- dx(t): the mean over the flowing spheres of x(t) - x(0) (unwrapped with the image counts), and
  the same for the top tenth of the pile (by height at t = 0);
- the period T: the mean spacing of dx's maxima;
- the settled displacement: dx's mean from its first trough on, over whole periods;
- the overshoot: the first peak over the settled displacement;
- the drift of the top tenth: its mean over the last period minus that over the first whole period
  after the trough (a creep, where the top keeps moving).
A run that flows (dx growing without bound) has no settled displacement; it is refused."""
import argparse
import sys

import h5py
import numpy as np


def displacements(run, state, group):
    """(t, dx of all flowing spheres, dx of the top tenth)."""
    with h5py.File(run, "r") as f:
        if "particles/all/image/value" not in f:
            sys.exit(f"repose_step: {run} has no particle frames with images (set output.snapshot_every)")
        g = f["particles/all"]
        x, image, t = g["position/value"][:], g["image/value"][:], g["position/time"][:]
        lx, ids = g["box/edges"][0], g["id"][:]
        flowing = f["particles/final/frozen"][:] == 0
    with h5py.File(state, "r") as f:
        if group not in f:
            sys.exit(f"repose_step: {state} has no state group {group}")
        s = f[group]
        gid, x0, image0 = s["gid"][:], s["x"][:], s["image"][:]
    order = np.argsort(gid)
    row = order[np.searchsorted(gid[order], ids)]
    start = x0[row, 0] + image0[row, 0] * lx
    now = x[:, :, 0] + image[:, :, 0] * lx
    dx = (now - start)[:, flowing]
    z0 = x0[row, 2][flowing]
    top = z0 >= np.quantile(z0, 0.9)
    return np.concatenate([[0.0], t]), np.concatenate([[0.0], dx.mean(axis=1)]), np.concatenate([[0.0], dx[:, top].mean(axis=1)])


def extrema(d):
    """Indices of the interior local maxima and minima of d."""
    up = np.nonzero((d[1:-1] > d[:-2]) & (d[1:-1] >= d[2:]))[0] + 1
    down = np.nonzero((d[1:-1] < d[:-2]) & (d[1:-1] <= d[2:]))[0] + 1
    return up, down


def step_response(t, dx, top):
    up, down = extrema(dx)
    if len(up) < 2 or not len(down) or down[-1] < up[0]:
        sys.exit("repose_step: the displacement does not ring (fewer than two maxima): a flow, or a run too short")
    period = float(np.mean(np.diff(t[up])))
    trough = down[down > up[0]][0]
    cycles = int((t[-1] - t[trough]) // period)
    if cycles < 1:
        sys.exit("repose_step: less than one period after the first trough: run longer")
    late = (t >= t[trough]) & (t < t[trough] + cycles * period)
    settled = float(dx[late].mean())
    first = (t >= t[trough]) & (t < t[trough] + period)
    last = t >= t[-1] - period
    return dict(period=period, t_peak=float(t[up[0]]), peak=float(dx[up[0]]), settled=settled,
                overshoot=float(dx[up[0]]) / settled, cycles=cycles, top_drift=float(top[last].mean() - top[first].mean()),
                top_settled=float(top[late].mean()))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="the run's output (HDF5 with particle frames)")
    ap.add_argument("--state", required=True, help="the state file the run started from")
    ap.add_argument("--group", default="/engine", help="its group (a sweep checkpoint: /sweep_progress/rest)")
    a = ap.parse_args()
    r = step_response(*displacements(a.run, a.state, a.group))
    print("# run  period [tau]  first peak at [tau]  first peak dx [d]  settled dx [d]  overshoot  whole periods  "
          "top tenth settled dx [d]  top tenth drift [d]")
    print(f"{a.run}  {r['period']:.3f}  {r['t_peak']:.3f}  {r['peak']:.4e}  {r['settled']:.4e}  {r['overshoot']:.3f}  "
          f"{r['cycles']}  {r['top_settled']:.4e}  {r['top_drift']:+.3e}")


if __name__ == "__main__":
    main()
