"""Recordings (docs/formats.md, "Recordings"): the stream of one `simulate --record` run.

    from fluidbed_mr import open_recording
    with open_recording("run.h5") as rec:
        for frame in rec:                    # Frame: time_s, position (N, 3) m, velocity (N, 3) m/s, radius (N) m
            ...
        rec.diagnostics["pressure_drop"]     # (F) Pa, with rec.diagnostic_units

Like the stages, it refuses a recording that is incomplete (a run cut short) or that continues a
resumed run (it holds only the frames after the restart) unless accept_partial=True, mirroring
their --accept-partial; accepted, it holds the frames written, described by `partial_reason`.
"""

from dataclasses import dataclass

import numpy as np

from fluidbed_mr._h5 import FormatError, OpenFile, attributes, int_attr, is_complete, open_file, text_attr

SNAPSHOT_FORMAT = "fluidbed-mr snapshots"
SNAPSHOT_FORMAT_VERSION = 1


@dataclass
class Frame:
    index: int          # row of /frames/*: frame message index (+ continues_run_from_frame)
    time_s: float
    position: np.ndarray  # (N, 3) m, particles in id order
    velocity: np.ndarray  # (N, 3) m/s
    radius: np.ndarray    # (N) m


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
        self.frames = min(rows) if len(rows) == 3 else 0
        if self.frames and is_complete(f) and "end" in f:
            expected = int_attr(f["end"].attrs, "frames", f"{self.path}: /end")
            if expected != self.frames:
                raise FormatError(f"{self.path}: /frames holds {self.frames} frames, /end says {expected}")
        for name in ("frames/position", "frames/velocity"):
            if self.frames and f[name].shape[1:] != (self.radius.size, 3):
                raise FormatError(f"{self.path}: /{name} has shape {f[name].shape}, expected (F, {self.radius.size}, 3)")
        self.time_s = np.asarray(f["frames/time"][: self.frames], dtype=float) if self.frames else np.zeros(0)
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

    def frame(self, k):
        if not 0 <= k < self.frames:
            raise IndexError(f"{self.path}: frame {k} of {self.frames}")
        f = self._file
        return Frame(self.first_frame + k, float(self.time_s[k]), np.asarray(f["frames/position"][k], dtype=float),
                     np.asarray(f["frames/velocity"][k], dtype=float), self.radius)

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
