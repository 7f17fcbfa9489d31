#!/usr/bin/env python3
"""Asserts that two Repose outputs end with the same particles, bit for bit: /particles/final's
positions, velocities and angular velocities in global-id order (rank counts may differ).
Usage: same_final.py A.h5 B.h5 [WHAT]   (WHAT names the comparison in the message)"""
import sys

import h5py
import numpy as np


def final(path):
    with h5py.File(path, "r") as f:
        g = f["particles/final"]
        order = np.argsort(g["id"][...])
        return np.concatenate([g[k][...][order] for k in ("position", "velocity", "angular_velocity")])


a, b = final(sys.argv[1]), final(sys.argv[2])
what = sys.argv[3] if len(sys.argv) > 3 else "the same final particles"
assert a.shape == b.shape, (a.shape, b.shape)
assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), f"not {what}: max |difference| {np.abs(a - b).max()}"
print(f"{a.shape[0] // 3} particles: {what}, bit for bit")
