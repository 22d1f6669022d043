#!/usr/bin/python3
"""ParaView's XDMF reader (python3-paraview, "XDMF Reader") opens a recording's sidecar and gives, at
every frame time, the particles of that frame: points = /frames/position[k], point arrays velocity =
/frames/velocity[k], radius and id, and the recorded extra fields (angular_velocity, contact_force,
gas_force). (ParaView 5.11's Xdmf3 readers do not read HDF5 hyperslabs: they return no points;
docs/formats.md, "ParaView".) Where the recording holds the gas, the reader's second block is the gas
grid: /gas_grid.cells cells (VTK wedges and hexahedra), cell arrays voidage, pressure and velocity =
row k of /frames/gas_* (NaN where they are: frame 0, before every step), and ParaView's own cell
volumes (CellSize) sum to the closed form of the polygonal sectors, sum over annuli of
N_theta/2 sin(2 pi/N_theta) (r_o^2 - r_i^2) N_z dz, to 1e-12.

Usage: check_paraview.py RECORDING.h5 SIDECAR.xmf      exit status 0 on pass
"""

import sys

import h5py
import numpy as np

try:
    from paraview import servermanager
    from paraview.simple import CellSize, XDMFReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError as e:
    sys.exit(f"FAIL: needs ParaView's Python modules (Debian: apt-get install python3-paraview): {e}")

FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


EXTRA = ("angular_velocity", "contact_force", "gas_force")
GAS = {"voidage": "gas_voidage", "pressure": "gas_pressure", "velocity": "gas_velocity"}
VTK_WEDGE, VTK_HEXAHEDRON = 13, 12


def polygon_volume(g):
    dr, dz = g.attrs["annulus_width_m"], g.attrs["layer_height_m"]
    sectors = [4 * (2 * i + 1) for i in range(int(g.attrs["annuli"]))]
    return sum(n / 2 * np.sin(2 * np.pi / n) * ((i + 1) ** 2 - i ** 2) * dr ** 2 for i, n in enumerate(sectors)) \
        * int(g.attrs["layers"]) * dz


def check_gas(reader, recording, time):
    with h5py.File(recording, "r") as f:
        cells, volume = int(f["gas_grid"].attrs["cells"]), polygon_volume(f["gas_grid"])
        fields = {name: f[f"frames/{d}"][()] for name, d in GAS.items()}
        annulus0 = 4 * int(f["gas_grid"].attrs["layers"])
    bad = []
    for k in range(time.size):
        reader.UpdatePipeline(float(time[k]))
        gas = servermanager.Fetch(reader).GetBlock(1)
        types = np.array([gas.GetCellType(c) for c in range(gas.GetNumberOfCells())])
        arrays = gas.GetCellData()
        if not (gas.GetNumberOfCells() == cells and np.count_nonzero(types == VTK_WEDGE) == annulus0
                and np.all((types == VTK_WEDGE) | (types == VTK_HEXAHEDRON))
                and all(np.array_equal(vtk_to_numpy(arrays.GetArray(n)), fields[n][k], equal_nan=True) for n in GAS)):
            bad.append(k)
    check(not bad, f"every frame: the gas grid's {cells} cells ({annulus0} wedges, the rest hexahedra) and its "
                   f"voidage, pressure, velocity as recorded (bad: {bad[:5]})")
    sizes = CellSize(Input=reader)
    sizes.UpdatePipeline(float(time[0]))
    v = vtk_to_numpy(servermanager.Fetch(sizes).GetBlock(1).GetCellData().GetArray("Volume"))
    check(v.min() > 0 and abs(v.sum() / volume - 1) < 1e-12,
          f"ParaView's cell volumes sum to the polygonal sectors' closed form {volume:.6g} m^3 ({v.sum():.6g}), "
          "all > 0")


def main():
    recording, xmf = sys.argv[1:3]
    with h5py.File(recording, "r") as f:
        time, position, velocity = f["frames/time"][()], f["frames/position"][()], f["frames/velocity"][()]
        radius, ids = f["particles/radius"][()], f["particles/particle"][()]
        extra = {name: f[f"frames/{name}"][()] for name in EXTRA if f"frames/{name}" in f}
        has_gas = "gas_grid" in f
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
        got = {name: vtk_to_numpy(arrays.GetArray(name)) for name in ("velocity", "radius", "id") + tuple(extra)}
        if not (np.array_equal(points, position[k]) and np.array_equal(got["velocity"], velocity[k])
                and np.array_equal(got["radius"], radius) and np.array_equal(got["id"], ids)
                and all(np.array_equal(got[name], extra[name][k], equal_nan=True) for name in extra)
                and data.GetNumberOfCells() == radius.size):
            bad.append(k)
    check(not bad, f"every frame: points, velocity, radius, id, {', '.join(extra) or 'no extra field'} and "
                   f"{radius.size} vertex cells as recorded (bad: {bad[:5]})")
    if has_gas:
        check_gas(reader, recording, time)
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} checks failed")
    print("PASS check_paraview")


if __name__ == "__main__":
    main()
