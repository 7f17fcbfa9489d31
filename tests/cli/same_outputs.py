#!/usr/bin/env python3
"""Asserts that two Repose outputs hold the same datasets with the same values: bit for bit,
except the depth profiles (summed with atomics, wherever they are), to 1e-12. Used by the restart tests.
Usage: same_outputs.py A.h5 B.h5 [WHAT]   (WHAT names the comparison in the message)"""
import sys

import h5py
import numpy as np

a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
what = sys.argv[3] if len(sys.argv) > 3 else "identical to the uninterrupted run"
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
for n in names:
    x, y = a[n][()], b[n][()]
    assert x.shape == y.shape, (n, x.shape, y.shape)
    if "analysis/profiles" in n:  # (also a sweep stage's)
        assert np.allclose(x, y, rtol=1e-12, atol=1e-14), n
    else:
        assert np.array_equal(x, y), (n, np.abs(x - y).max())
print(f"{len(names)} datasets {what}")
