"""Map files (docs/formats.md, "Map files"): velocity maps on the one map grid, written by
`average --out` and `mrsim --out`; each map as numpy arrays with its x and z pixel centres.

    from fluidbed_mr import open_maps
    with open_maps("maps.h5") as f:
        m = f["particle_tophat"]        # VelocityMap
        m.velocity_z[m.defined]         # (nz, nx) m/s; defined: the pixels where it is finite
"""

import math
from dataclasses import dataclass, field

import numpy as np

from fluidbed_mr._h5 import FormatError, OpenFile, attributes, float_attr, int_attr, open_file, require_complete

MAP_FORMAT = "fluidbed-mr maps"
MAP_FORMAT_VERSION = 1
MAP_IMAGES = ("velocity_z", "weight", "weighted_sum")


@dataclass(frozen=True)
class Grid:
    """The map grid of common/map_grid.h: pixel edges meet the axis (x = 0) and the distributor (z = 0);
    element [n][m] is pixel m along x in row n along z."""

    nx: int
    nz: int
    pixel_x_m: float
    pixel_z_m: float
    origin_x_m: float
    origin_z_m: float

    def x_centres_m(self):
        return (np.arange(self.nx) - 0.5 * (self.nx - 1)) * self.pixel_x_m

    def z_centres_m(self):
        return self.origin_z_m + (np.arange(self.nz) + 0.5) * self.pixel_z_m

    def same_as(self, other):
        ints = (self.nx, self.nz) == (other.nx, other.nz)
        mine = (self.pixel_x_m, self.pixel_z_m, self.origin_x_m, self.origin_z_m)
        theirs = (other.pixel_x_m, other.pixel_z_m, other.origin_x_m, other.origin_z_m)
        return ints and all(math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12) for a, b in zip(mine, theirs))

    def describe(self):
        return f"{self.nx} x {self.nz} pixels of {self.pixel_x_m * 1e3:g} mm x {self.pixel_z_m * 1e3:g} mm"


@dataclass
class VelocityMap:
    """One map: velocity_z, weight and (average's maps) weighted_sum, each (nz, nx); attrs are the
    method's attributes (weight_meaning, weight_units, parameters)."""

    path: str
    method: str
    grid: Grid
    velocity_z: np.ndarray
    weight: np.ndarray
    weighted_sum: np.ndarray = None
    attrs: dict = field(default_factory=dict)

    @property
    def x_m(self):
        return self.grid.x_centres_m()

    @property
    def z_m(self):
        return self.grid.z_centres_m()

    @property
    def defined(self):
        """The pixels where the map is defined (velocity_z finite)."""
        return np.isfinite(self.velocity_z)

    @property
    def spec(self):
        return f"{self.path}:{self.method}"


def read_grid(f, path):
    if "maps" not in f:
        raise FormatError(f"{path}: no /maps group")
    attrs, where = f["maps"].attrs, f"{path}: /maps"
    grid = Grid(int_attr(attrs, "nx", where), int_attr(attrs, "nz", where),
                float_attr(attrs, "pixel_x_m", where), float_attr(attrs, "pixel_z_m", where),
                float_attr(attrs, "origin_x_m", where), float_attr(attrs, "origin_z_m", where))
    if grid.nx <= 0 or grid.nz <= 0 or not (grid.pixel_x_m > 0 and grid.pixel_z_m > 0):
        raise FormatError(f"{where}: invalid grid attributes ({grid.describe()})")
    return grid


def read_map(f, path, method, grid):
    maps = f["maps"]
    if method not in maps:
        raise FormatError(f"{path}: no map '{method}' (maps in file: {', '.join(sorted(maps)) or 'none'})")
    group = maps[method]
    images = {}
    for name in MAP_IMAGES:
        if name not in group:
            if name == "weighted_sum":
                continue
            raise FormatError(f"{path}:{method}: missing dataset /maps/{method}/{name}")
        if group[name].shape != (grid.nz, grid.nx):
            raise FormatError(f"{path}:{method}: /maps/{method}/{name} has shape {group[name].shape}, "
                              f"the grid is (nz, nx) = ({grid.nz}, {grid.nx})")
        images[name] = np.asarray(group[name][()], dtype=float)
    return VelocityMap(path, method, grid, images["velocity_z"], images["weight"], images.get("weighted_sum"),
                       attributes(group.attrs))


class MapFile(OpenFile):
    """An open map file: the grid, the method names, each map by name; file attributes in attrs."""

    def __init__(self, path):
        self.path = path
        self._file = open_file(path, MAP_FORMAT, MAP_FORMAT_VERSION, "map file")
        try:
            require_complete(self._file, path)
            self.grid = read_grid(self._file, path)
        except BaseException:
            self._file.close()
            raise
        self.attrs = attributes(self._file["maps"].attrs)

    @property
    def methods(self):
        return sorted(self._file["maps"])

    def __getitem__(self, method):
        return read_map(self._file, self.path, method, self.grid)

    def __iter__(self):
        return (self[m] for m in self.methods)


def open_maps(path):
    return MapFile(path)


def load_map(path, method):
    """One map of a file, the file closed again."""
    with MapFile(path) as f:
        return f[method]
