"""Hostile input files for tests/pipelines/hostile_input_test.sh.

  hostile_files.py state PATH N VALUE     a state file (docs/formats.md) of N particles of radius
                                          0.6 mm on a 1.5 mm lattice in a 10 mm tube, particle
                                          N // 2 at z = VALUE ("none": left on the lattice)
  hostile_files.py poke PATH DATASET ROW PARTICLE COMPONENT VALUE
                                          sets one value of a recording's (F, N, 3) dataset, or of
                                          /particles/radius (ROW and COMPONENT ignored)
"""
import sys

import h5py
import numpy as np


def state(path, n, value):
    k = np.arange(n)
    pos = np.stack([((k % 4) - 1.5) * 1.5e-3, (((k // 4) % 4) - 1.5) * 1.5e-3, 1e-3 + (k // 16) * 1.5e-3], axis=1)
    if value != "none":
        pos[n // 2, 2] = float(value)
    with h5py.File(path, "w") as f:
        f.attrs["format"] = np.bytes_("fluidbed-mr state")
        f.attrs["format_version"] = np.int64(1)
        f.attrs["complete"] = np.int64(1)
        f.attrs["time_s"] = 0.0
        f["particles/radius"] = np.full(n, 6e-4)
        f["state/position"] = pos
        f["state/velocity"] = np.zeros((n, 3))
        f["state/angular_velocity"] = np.zeros((n, 3))


def poke(path, dataset, row, particle, component, value):
    with h5py.File(path, "r+") as f:
        d = f[dataset]
        if d.ndim == 1:
            d[particle] = value
        else:
            block = d[row]
            block[particle, component] = value
            d[row] = block


if __name__ == "__main__":
    if sys.argv[1] == "state":
        state(sys.argv[2], int(sys.argv[3]), sys.argv[4])
    elif sys.argv[1] == "poke":
        poke(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6]), float(sys.argv[7]))
    else:
        sys.exit(f"hostile_files.py: unknown command {sys.argv[1]}")
