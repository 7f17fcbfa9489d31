#!/usr/bin/env python3
"""Makes a checkpoint look as an older Repose wrote it: the rows of DATASET cut back to their first
WIDTH columns (columns added since at the end), then the checkpoint resealed (its content hash and
the seal in its user block, as core/CheckpointFile.cpp computes them), so that it is accepted.
Usage: old_checkpoint.py CHECKPOINT DATASET WIDTH"""
import sys

import h5py
import numpy as np

FNV_OFFSET, FNV_PRIME, MASK = 1469598103934665603, 1099511628211, (1 << 64) - 1
USERBLOCK = 512


def fnv(data, h=FNV_OFFSET):
    for b in data:
        h = ((h ^ b) * FNV_PRIME) & MASK
    return h


def dataset_hash(name, values):  # Hdf5File's dataset_hash: the name without '/', then the bytes
    return fnv(np.ascontiguousarray(values, dtype=np.float64).tobytes(), fnv(name.lstrip("/").encode()))


path, dataset, width = sys.argv[1], sys.argv[2], int(sys.argv[3])
with h5py.File(path, "a") as f:
    assert f.userblock_size == USERBLOCK, f.userblock_size
    old = f[dataset][()]
    new = old[:, :width].copy()
    content = int(f.attrs["content_hash"], 16)
    content = (content - dataset_hash(dataset, old) + dataset_hash(dataset, new)) & MASK
    del f[dataset]
    f[dataset] = new
    f.attrs.modify("content_hash", np.bytes_(f"{content:016x}"))  # its type kept (a C string)
body = open(path, "rb").read()[USERBLOCK:]
seal = f"REPOSE-CHECKPOINT-1\n{len(body)}\n{fnv(body):016x}\n".encode().ljust(USERBLOCK, b"\0")
with open(path, "r+b") as out:
    out.write(seal)
print(f"{path}: {dataset} cut from {old.shape[1]} to {width} columns, resealed")
