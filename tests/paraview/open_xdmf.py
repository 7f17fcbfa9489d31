"""Opens a Repose run's XDMF file with ParaView's XDMF Reader and checks, at every frame, the
number of points against the HDF5 file read with h5py: the particles, plus two end points per
contact where a contact-network snapshot was taken at that step.
Usage: pvpython open_xdmf.py RUN.xdmf RUN.h5 (pvpython from Debian's python3-paraview)."""
import sys

import h5py
from paraview.simple import XDMFReader

xdmf, h5 = sys.argv[1], sys.argv[2]
with h5py.File(h5, "r") as f:
    n = f["particles/all/id"].shape[0]
    steps = list(f["particles/all/position/step"][()])
    dt = float(f["particles/all/position/time"][-1]) / steps[-1]
    network = {int(k.split("_")[1]): f["analysis/network"][k]["normal_force"].shape[0]
               for k in f.get("analysis/network", {})}
reader = XDMFReader(FileNames=[xdmf])
times = list(reader.TimestepValues)
assert len(times) == len(set(steps) | set(network)), (times, steps, network)
for step in steps:
    reader.UpdatePipeline(step * dt)
    points = reader.GetDataInformation().GetNumberOfPoints()
    expected = n + 2 * network.get(step, 0)
    assert points == expected, (step, points, expected)
    assert "velocity" in reader.PointData.keys(), reader.PointData.keys()
print(f"ParaView read {len(steps)} frames of {n} particles and {len(network)} network snapshots")
