"""Recordings (docs/formats.md, "Recordings"): the stream of one `simulate --record` run.

    from fluidbed_mr import open_recording
    with open_recording("run.h5") as rec:
        for frame in rec:                    # Frame: time_s, position (N, 3) m, velocity (N, 3) m/s, radius (N) m
            ...
        rec.diagnostics["pressure_drop"]     # (F) Pa, with rec.diagnostic_units
        rec.particle_fields                  # the extra per-frame fields it holds: "angular_velocity", ...
        grid = rec.gas_grid                  # GasGrid (points, cells) where the run recorded the gas
        rec.gas(k)                           # GasFrame of frame k: voidage, pressure (C), velocity (C, 3)

Like the stages, it refuses a recording that is incomplete (a run cut short) or that continues a
resumed run (it holds only the frames after the restart) unless accept_partial=True, mirroring
their --accept-partial; accepted, it holds the frames written, described by `partial_reason`.
"""

from dataclasses import dataclass

import numpy as np

from fluidbed_mr._h5 import (FormatError, OpenFile, attributes, float_attr, int_attr, is_complete, open_file,
                             text_attr)

SNAPSHOT_FORMAT = "fluidbed-mr snapshots"
SNAPSHOT_FORMAT_VERSION = 1


# The optional per-particle fields of /frames (simulate's output.frames.* keys), all (F, N, 3).
PARTICLE_FIELDS = {"angular_velocity": "rad/s", "contact_force": "N", "gas_force": "N"}
# The per-cell gas fields of /frames (output.frames.gas): name -> (dataset, components).
GAS_FIELDS = {"voidage": ("gas_voidage", 1), "pressure": ("gas_pressure", 1), "velocity": ("gas_velocity", 3)}
XDMF_WEDGE, XDMF_HEXAHEDRON = 8, 9
CORNERS = {XDMF_WEDGE: 6, XDMF_HEXAHEDRON: 8}


@dataclass
class Frame:
    index: int          # row of /frames/*: frame message index (+ continues_run_from_frame)
    time_s: float
    position: np.ndarray  # (N, 3) m, particles in id order
    velocity: np.ndarray  # (N, 3) m/s
    radius: np.ndarray    # (N) m
    id: np.ndarray = None                # (N) the particle ids: row i is particle i in every frame
    angular_velocity: np.ndarray = None  # (N, 3) rad/s, where recorded
    contact_force: np.ndarray = None     # (N, 3) N, pairs and walls, where recorded
    gas_force: np.ndarray = None         # (N, 3) N, drag + pressure gradient, where recorded


@dataclass
class GasFrame:
    time_s: float
    voidage: np.ndarray   # (C) 1
    pressure: np.ndarray  # (C) Pa
    velocity: np.ndarray  # (C, 3) m/s, Cartesian


@dataclass
class GasGrid:
    """/gas_grid: the gas cells as the corners of XDMF wedges (annulus 0) and hexahedra."""
    points: np.ndarray    # (P, 3) m, Cartesian
    topology: np.ndarray  # XDMF mixed: per cell its type (8 wedge, 9 hexahedron), then its corners
    annuli: int
    layers: int
    annulus_width_m: float
    layer_height_m: float

    def cells(self):
        """(types (C), [corner indices of each cell]) from the mixed topology."""
        types, corners, k = [], [], 0
        while k < self.topology.size:
            kind = int(self.topology[k])
            if kind not in CORNERS:
                raise FormatError(f"/gas_grid/topology: cell type {kind} at entry {k} is neither 8 nor 9")
            types.append(kind)
            corners.append(self.topology[k + 1: k + 1 + CORNERS[kind]])
            k += 1 + CORNERS[kind]
        return np.array(types), corners


class Recording(OpenFile):
    def __init__(self, path, accept_partial=False):
        self.path = path
        self._file = open_file(path, SNAPSHOT_FORMAT, SNAPSHOT_FORMAT_VERSION, "snapshot recording")
        try:
            self.partial_reason = self._partial_reason()
            if self.partial_reason and not accept_partial:
                raise FormatError(f"{path}: {self.partial_reason}; read it with accept_partial=True (--accept-partial)")
            self._read_index()
        except BaseException:
            self._file.close()
            raise

    def _partial_reason(self):
        """Why the recording is not a whole run, or None."""
        f, reasons = self._file, []
        if not is_complete(f):
            why = text_attr(f["end"].attrs, "reason") if "end" in f else "its writer was killed"
            reasons.append(f"incomplete recording ({why or 'aborted'})")
        if "continues_run_from_frame" in f.attrs:
            reasons.append(f"continues a resumed run from t = {float(f.attrs['continues_run_from_time_s']):g} s "
                           f"({text_attr(f.attrs, 'continues_run_from_checkpoint')}): it holds only the frames "
                           "after the restart")
        return "; ".join(reasons) or None

    def _read_index(self):
        f = self._file
        self.radius = np.asarray(f["particles/radius"][()], dtype=float) if "particles/radius" in f else np.zeros(0)
        rows = [f[name].shape[0] for name in ("frames/time", "frames/position", "frames/velocity") if name in f]
        self.particle_fields = [name for name in PARTICLE_FIELDS if f"frames/{name}" in f]
        self.has_gas = "gas_grid" in f
        # A killed writer's last frame may lack its extra fields (they follow the frame): the whole frames.
        extra = [f"frames/{name}" for name in self.particle_fields]
        if self.has_gas:
            extra += [f"frames/{dataset}" for dataset, _ in GAS_FIELDS.values() if f"frames/{dataset}" in f]
        self.frames = min(rows + [f[name].shape[0] for name in extra]) if len(rows) == 3 else 0
        if self.frames and is_complete(f) and "end" in f:
            expected = int_attr(f["end"].attrs, "frames", f"{self.path}: /end")
            if expected != self.frames:
                raise FormatError(f"{self.path}: /frames holds {self.frames} frames, /end says {expected}")
        for name in ("frames/position", "frames/velocity"):
            if self.frames and f[name].shape[1:] != (self.radius.size, 3):
                raise FormatError(f"{self.path}: /{name} has shape {f[name].shape}, expected (F, {self.radius.size}, 3)")
        self.time_s = np.asarray(f["frames/time"][: self.frames], dtype=float) if self.frames else np.zeros(0)
        for name in self.particle_fields:
            if f[f"frames/{name}"].shape[1:] != (self.radius.size, 3):
                raise FormatError(f"{self.path}: /frames/{name} has shape {f['frames/' + name].shape}, expected "
                                  f"(F, {self.radius.size}, 3)")
        if self.has_gas:
            cells = int_attr(f["gas_grid"].attrs, "cells", f"{self.path}: /gas_grid")
            for dataset, components in GAS_FIELDS.values():
                shape = (cells,) + ((3,) if components == 3 else ())
                if f"frames/{dataset}" not in f or f[f"frames/{dataset}"].shape[1:] != shape:
                    raise FormatError(f"{self.path}: /frames/{dataset} missing or not "
                                      f"(F, {', '.join(map(str, shape))})")
        self.first_frame = int(f.attrs.get("continues_run_from_frame", 0))

    @property
    def particles(self):
        return self.radius.size

    @property
    def attrs(self):
        """Root attributes (format, complete, continues_run_from_*)."""
        return attributes(self._file.attrs)

    @property
    def scene_toml(self):
        return text_attr(self._file["scene"].attrs, "toml")

    @property
    def particle_id(self):
        """(N) the particle ids, 0..N-1: every frame lists the particles in id order."""
        return np.arange(self.radius.size)

    def frame(self, k):
        if not 0 <= k < self.frames:
            raise IndexError(f"{self.path}: frame {k} of {self.frames}")
        f = self._file
        extra = {name: np.asarray(f[f"frames/{name}"][k], dtype=float) for name in self.particle_fields}
        return Frame(self.first_frame + k, float(self.time_s[k]), np.asarray(f["frames/position"][k], dtype=float),
                     np.asarray(f["frames/velocity"][k], dtype=float), self.radius, self.particle_id, **extra)

    @property
    def gas_grid(self):
        """The GasGrid, or None where the run recorded no gas (output.frames.gas off)."""
        if not self.has_gas:
            return None
        g = self._file["gas_grid"]
        where = f"{self.path}: /gas_grid"
        return GasGrid(np.asarray(g["points"][()], dtype=float), np.asarray(g["topology"][()], dtype=np.int64),
                       int_attr(g.attrs, "annuli", where), int_attr(g.attrs, "layers", where),
                       float_attr(g.attrs, "annulus_width_m", where), float_attr(g.attrs, "layer_height_m", where))

    def gas(self, k):
        """The GasFrame of frame k (FormatError where the run recorded no gas)."""
        if not self.has_gas:
            raise FormatError(f"{self.path}: holds no gas fields (record with output.frames.gas = true)")
        if not 0 <= k < self.frames:
            raise IndexError(f"{self.path}: frame {k} of {self.frames}")
        f = self._file
        fields = {name: np.asarray(f[f"frames/{dataset}"][k], dtype=float) for name, (dataset, _) in GAS_FIELDS.items()}
        return GasFrame(float(self.time_s[k]), **fields)

    def __iter__(self):
        return (self.frame(k) for k in range(self.frames))

    def __len__(self):
        return self.frames

    @property
    def diagnostics(self):
        """/diagnostics as {name: (D) array}; empty where the run wrote none (kinematic runs)."""
        if "diagnostics" not in self._file:
            return {}
        return {name: np.asarray(d[()], dtype=float) for name, d in self._file["diagnostics"].items()}

    @property
    def diagnostic_units(self):
        if "diagnostics" not in self._file:
            return {}
        return {name: text_attr(d.attrs, "units") for name, d in self._file["diagnostics"].items()}

    @property
    def has_mr_windows(self):
        return "mr_windows" in self._file


def open_recording(path, accept_partial=False):
    return Recording(path, accept_partial)
