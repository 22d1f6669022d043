#!/usr/bin/python3
"""ParaView's XDMF reader (python3-paraview, "XDMF Reader") opens a recording's sidecar and gives, at
every frame time, the particles of that frame: points = /frames/position[k], point arrays velocity =
/frames/velocity[k], radius and id. (ParaView 5.11's Xdmf3 readers do not read HDF5 hyperslabs:
they return no points; docs/formats.md, "ParaView".)

Usage: check_paraview.py RECORDING.h5 SIDECAR.xmf      exit status 0 on pass
"""

import sys

import h5py
import numpy as np

try:
    from paraview import servermanager
    from paraview.simple import XDMFReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError as e:
    sys.exit(f"FAIL: needs ParaView's Python modules (Debian: apt-get install python3-paraview): {e}")

FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def main():
    recording, xmf = sys.argv[1:3]
    with h5py.File(recording, "r") as f:
        time, position, velocity = f["frames/time"][()], f["frames/position"][()], f["frames/velocity"][()]
        radius, ids = f["particles/radius"][()], f["particles/particle"][()]
    reader = XDMFReader(FileNames=[xmf])
    reader.UpdatePipelineInformation()
    times = np.array(reader.TimestepValues)
    check(np.array_equal(times, time), f"ParaView's time steps = /frames/time ({times.size})")
    bad = []
    for k in range(time.size):
        reader.UpdatePipeline(float(time[k]))
        data = servermanager.Fetch(reader)
        if data.IsA("vtkMultiBlockDataSet"):
            data = data.GetBlock(0)
        points = vtk_to_numpy(data.GetPoints().GetData())
        arrays = data.GetPointData()
        got = {name: vtk_to_numpy(arrays.GetArray(name)) for name in ("velocity", "radius", "id")}
        if not (np.array_equal(points, position[k]) and np.array_equal(got["velocity"], velocity[k])
                and np.array_equal(got["radius"], radius) and np.array_equal(got["id"], ids)
                and data.GetNumberOfCells() == radius.size):
            bad.append(k)
    check(not bad, f"every frame: points, velocity, radius, id and {radius.size} vertex cells as recorded (bad: {bad[:5]})")
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} checks failed")
    print("PASS check_paraview")


if __name__ == "__main__":
    main()
