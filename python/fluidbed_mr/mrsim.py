"""mrsim outputs (docs/formats.md, "mrsim output"): the mr_type map and /mr, the raw k-space and
the reconstruction's images.

    from fluidbed_mr import open_mrsim
    with open_mrsim("mr.h5") as mr:
        mr.map.velocity_z          # the mr_type map (a maps.VelocityMap)
        mr.kspace                  # (3, nz, nx) complex, m^3: flow index 0, 1, 2 = -G, 0, +G
        mr.attrs["echo_time_s"]    # the sequence and the counts
"""

import numpy as np

from fluidbed_mr._h5 import FormatError, attributes
from fluidbed_mr.maps import MapFile

MR_METHOD = "mr_type"
MR_IMAGES = ("magnitude", "phase_plus", "phase_minus", "aliased_fraction", "signal_weight", "aliased_weight")


class MrsimOutput(MapFile):
    def __init__(self, path):
        super().__init__(path)
        try:
            if "mr" not in self._file or MR_METHOD not in self._file["maps"]:
                raise FormatError(f"{path}: not an mrsim output (no /mr group or no mr_type map)")
            g, grid = self._file["mr"], self.grid
            for name in ("kspace_re", "kspace_im"):
                if g[name].ndim != 3 or g[name].shape[0] != 3:
                    raise FormatError(f"{path}: /mr/{name} has shape {g[name].shape}, expected (3, nz, nx)")
            for name in MR_IMAGES:
                if g[name].shape != (grid.nz, grid.nx):
                    raise FormatError(f"{path}: /mr/{name} has shape {g[name].shape}, the grid is ({grid.nz}, {grid.nx})")
        except BaseException:
            self._file.close()
            raise
        self.attrs = attributes(self._file["mr"].attrs)

    @property
    def map(self):
        return self[MR_METHOD]

    @property
    def kspace(self):
        g = self._file["mr"]
        return np.asarray(g["kspace_re"][()], dtype=float) + 1j * np.asarray(g["kspace_im"][()], dtype=float)

    @property
    def line_visits(self):
        return np.asarray(self._file["mr/line_visits"][()])

    @property
    def flow_gradient_t_m(self):
        return np.asarray(self._file["mr/flow_gradient_t_m"][()], dtype=float)

    def image(self, name):
        """One of the reconstruction's (nz, nx) images: magnitude, phase_plus, ..., aliased_weight."""
        if name not in MR_IMAGES:
            raise KeyError(f"{self.path}: no image '{name}' (images: {', '.join(MR_IMAGES)})")
        return np.asarray(self._file["mr"][name][()], dtype=float)


def open_mrsim(path):
    return MrsimOutput(path)
