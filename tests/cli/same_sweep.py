#!/usr/bin/env python3
"""Asserts that two `repose sweep` outputs took the same decisions (stages, angles, outcomes,
brackets: exactly) and hold the same per-stage results to reduction rounding (every dataset
within a relative 1e-9), and that their checkpoints end with the same particles, bit for bit.
Usage: same_sweep.py A.h5 B.h5 WHAT   (WHAT names the comparison in the messages)"""
import sys

import h5py
import numpy as np

a_path, b_path, what = sys.argv[1], sys.argv[2], sys.argv[3]
with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
    for k in ("theta", "outcome"):
        assert np.array_equal(a["sweep"][k][...], b["sweep"][k][...]), (what, k, a["sweep"][k][...], b["sweep"][k][...])
    for k in ("theta_r_lo", "theta_r_hi", "theta_m_lo", "theta_m_hi"):
        assert a["sweep"].attrs[k] == b["sweep"].attrs[k], (what, k)
    names = []
    a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) and n.startswith("sweep/") else None)
    for n in names:
        assert n in b, (what, n, "missing")
        x, y = a[n][()], b[n][()]
        assert x.shape == y.shape, (what, n, x.shape, y.shape)
        scale = max(1.0, float(np.abs(x).max(initial=0.0)))
        assert np.allclose(x, y, rtol=1e-9, atol=1e-12 * scale), (what, n, np.abs(x - y).max())
    stages = len(a["sweep"]["theta"])
print(f"{what}: {stages} stages with the same outcomes and brackets, {len(names)} datasets within 1e-9")


def final(path):
    with h5py.File(path, "r") as f:
        g = f["engine"]
        order = np.argsort(g["gid"][...])
        return np.concatenate([g[k][...][order].ravel() for k in ("x", "v", "omega")])


fa, fb = final(a_path + ".checkpoint"), final(b_path + ".checkpoint")
assert fa.shape == fb.shape and np.array_equal(fa.view(np.uint64), fb.view(np.uint64)), f"{what}: the final states differ"
print(f"{what}: the checkpoints' final particles bit for bit")
