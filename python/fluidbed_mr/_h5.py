"""What every fluidbed-mr file has (docs/formats.md, "Common to every file"): the root attributes
format, format_version and complete, and fixed-length string attributes that h5py gives as bytes."""

import os

import numpy as np


class FormatError(Exception):
    """A file that is missing, not of the expected kind, or incomplete; the message names the file
    and what is wrong, in one line."""


def text_attr(attrs, name, default=None):
    value = attrs.get(name, default)
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.reshape(()).item()
    return value.decode("utf-8", "replace") if isinstance(value, (bytes, np.bytes_)) else value


def int_attr(attrs, name, where):
    if name not in attrs:
        raise FormatError(f"{where}: missing attribute '{name}'")
    return int(np.asarray(attrs[name]).reshape(()))


def float_attr(attrs, name, where):
    if name not in attrs:
        raise FormatError(f"{where}: missing attribute '{name}'")
    return float(np.asarray(attrs[name]).reshape(()))


def attributes(attrs):
    """All attributes of an HDF5 object as plain Python values (strings decoded, scalars unwrapped)."""
    out = {}
    for name in attrs:
        value = text_attr(attrs, name)
        if isinstance(value, np.generic):
            value = value.item()
        out[name] = value
    return out


def open_file(path, format_name, version, what):
    """Opens path read-only and checks its format and version, naming the file and what is wrong.
    Completeness is left to the caller (a recording may be accepted partial)."""
    import h5py

    if not os.path.isfile(path):
        raise FormatError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise FormatError(f"{path}: cannot read as HDF5 ({e})") from None
    try:
        if text_attr(f.attrs, "format") != format_name:
            raise FormatError(f"{path}: not a fluidbed-mr {what} (format attribute is not '{format_name}')")
        found = int_attr(f.attrs, "format_version", path)
        if found != version:
            raise FormatError(f"{path}: {what} format version {found} is not supported (this reads {version})")
        if "complete" not in f.attrs:
            raise FormatError(f"{path}: not a fluidbed-mr file (no 'complete' attribute)")
    except BaseException:
        f.close()
        raise
    return f


def is_complete(f):
    return int(np.asarray(f.attrs["complete"]).reshape(())) == 1


def require_complete(f, path):
    if not is_complete(f):
        raise FormatError(f"{path}: incomplete file (complete != 1: the run that wrote it did not finish)")


class OpenFile:
    """The open h5py.File behind a reader (self._file), closed with the reader or its `with` block."""

    @property
    def h5(self):
        """The open h5py.File, for what the reader does not wrap."""
        return self._file

    def close(self):
        self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
