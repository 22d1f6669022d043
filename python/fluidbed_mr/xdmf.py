"""ParaView sidecar of a recording: RECORDING.xmf (XDMF 3) next to RECORDING.h5.

    /usr/bin/python3 -m fluidbed_mr.xdmf RECORDING.h5 [--out FILE.xmf] [--accept-partial]

A temporal collection of Polyvertex grids, one per frame of /frames (Time = /frames/time), each
point a particle with its id (/particles/particle: frames list the particles in id order),
radius (/particles/radius, m), velocity (/frames/velocity, m/s) and, where the run recorded them,
angular_velocity (rad/s), contact_force and gas_force (N). Where it recorded the gas
(output.frames.gas), a second temporal collection "gas": per frame the gas cells (/gas_grid: the
annular sectors as hexahedra of their 8 corners, the axis sectors as wedges) with the cell
attributes voidage, pressure (Pa) and velocity (m/s). The heavy data stays in the
recording: every frame references rows of its datasets by hyperslab, so the sidecar is small and
ParaView (File > Open, "XDMF Reader"; ParaView 5.11's Xdmf3 readers do not read the hyperslabs)
reads the particles straight from the HDF5 file. Glyph
filter with scale array "radius" (scale factor 2) draws the spheres.

The sidecar is written as FILE.xmf.partial and renamed when complete; a recording cut short or
continuing a resumed run is refused unless --accept-partial (as the stages do).
"""

import argparse
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

from fluidbed_mr._h5 import FormatError
from fluidbed_mr.recording import GAS_FIELDS, PARTICLE_FIELDS, Recording

XDMF_VERSION = "3.0"


def number_type(dtype):
    """XDMF NumberType and Precision of a numpy dtype."""
    dtype = np.dtype(dtype)
    if dtype.kind == "f":
        return "Float", str(dtype.itemsize)
    if dtype.kind in "iu":
        return ("Int" if dtype.kind == "i" else "UInt"), str(dtype.itemsize)
    raise FormatError(f"no XDMF number type for {dtype}")


def dims_text(shape):
    return " ".join(str(int(n)) for n in shape)


def hdf_item(parent, h5_ref, dataset):
    """A DataItem naming a whole HDF5 dataset, with its shape and type."""
    kind, precision = number_type(dataset.dtype)
    item = ET.SubElement(parent, "DataItem", Dimensions=dims_text(dataset.shape), NumberType=kind,
                         Precision=precision, Format="HDF")
    item.text = f"{h5_ref}:{dataset.name}"
    return item


def row_item(parent, h5_ref, dataset, row):
    """Row `row` of an (F, ...) dataset, as a hyperslab of shape (...): start, stride, count."""
    rest = dataset.shape[1:]
    kind, precision = number_type(dataset.dtype)
    slab = ET.SubElement(parent, "DataItem", ItemType="HyperSlab", Dimensions=dims_text(rest),
                         NumberType=kind, Precision=precision, Type="HyperSlab")
    selection = ET.SubElement(slab, "DataItem", Dimensions=f"3 {1 + len(rest)}", NumberType="Int", Format="XML")
    selection.text = "  ".join(" ".join(str(v) for v in values)
                               for values in ((row,) + (0,) * len(rest), (1,) * (1 + len(rest)), (1,) + rest))
    hdf_item(slab, h5_ref, dataset)
    return slab


def frame_grid(collection, h5_ref, f, k, time_s):
    n = f["particles/radius"].shape[0]
    grid = ET.SubElement(collection, "Grid", Name=f"frame {k}", GridType="Uniform")
    ET.SubElement(grid, "Time", Value=repr(float(time_s)))
    topology = ET.SubElement(grid, "Topology", TopologyType="Polyvertex", NumberOfElements=str(n),
                             NodesPerElement="1")
    hdf_item(topology, h5_ref, f["particles/particle"])
    geometry = ET.SubElement(grid, "Geometry", GeometryType="XYZ")
    row_item(geometry, h5_ref, f["frames/position"], k)
    for name, path in (("id", "particles/particle"), ("radius", "particles/radius")):
        hdf_item(ET.SubElement(grid, "Attribute", Name=name, AttributeType="Scalar", Center="Node"), h5_ref, f[path])
    for name in ("velocity",) + tuple(n for n in PARTICLE_FIELDS if f"frames/{n}" in f):
        vector = ET.SubElement(grid, "Attribute", Name=name, AttributeType="Vector", Center="Node")
        row_item(vector, h5_ref, f[f"frames/{name}"], k)


def gas_grid(collection, h5_ref, f, k, time_s):
    """Frame k's gas cells: the mixed wedge/hexahedron topology of /gas_grid, its cell fields."""
    grid = ET.SubElement(collection, "Grid", Name=f"gas {k}", GridType="Uniform")
    ET.SubElement(grid, "Time", Value=repr(float(time_s)))
    cells = int(f["gas_grid"].attrs["cells"])
    topology = ET.SubElement(grid, "Topology", TopologyType="Mixed", NumberOfElements=str(cells))
    hdf_item(topology, h5_ref, f["gas_grid/topology"])
    geometry = ET.SubElement(grid, "Geometry", GeometryType="XYZ")
    hdf_item(geometry, h5_ref, f["gas_grid/points"])
    for name, (dataset, components) in GAS_FIELDS.items():
        attribute = ET.SubElement(grid, "Attribute", Name=name, AttributeType="Vector" if components == 3 else "Scalar",
                                  Center="Cell")
        row_item(attribute, h5_ref, f[f"frames/{dataset}"], k)


def sidecar(recording, xmf_path):
    """The XDMF tree of an open Recording, its HDF5 paths relative to the sidecar's directory."""
    f = recording.h5
    if "particles/particle" not in f:
        raise FormatError(f"{recording.path}: no /particles/particle (written by simulate since the recordings "
                          "have dimension scales, docs/formats.md \"Dimensions\"): record the run again")
    if recording.frames == 0:
        raise FormatError(f"{recording.path}: holds no frames")
    h5_ref = os.path.relpath(os.path.abspath(recording.path), os.path.dirname(os.path.abspath(xmf_path)))
    root = ET.Element("Xdmf", Version=XDMF_VERSION)
    domain = ET.SubElement(root, "Domain")
    collection = ET.SubElement(domain, "Grid", Name="particles", GridType="Collection", CollectionType="Temporal")
    for k in range(recording.frames):
        frame_grid(collection, h5_ref, f, k, recording.time_s[k])
    if recording.has_gas:
        gas = ET.SubElement(domain, "Grid", Name="gas", GridType="Collection", CollectionType="Temporal")
        for k in range(recording.frames):
            gas_grid(gas, h5_ref, f, k, recording.time_s[k])
    ET.indent(root, space=" ")
    return ET.ElementTree(root)


def default_path(recording_path):
    stem, ext = os.path.splitext(recording_path)
    return (stem if ext == ".h5" else recording_path) + ".xmf"


def write_sidecar(recording_path, xmf_path=None, accept_partial=False):
    """Writes the sidecar (atomically: FILE.partial, renamed) and returns its path."""
    xmf_path = xmf_path or default_path(recording_path)
    with Recording(recording_path, accept_partial) as recording:
        tree = sidecar(recording, xmf_path)
    partial = xmf_path + ".partial"
    try:
        with open(partial, "wb") as out:
            out.write(b'<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n')
            tree.write(out, encoding="utf-8", xml_declaration=False)
            out.write(b"\n")
        os.replace(partial, xmf_path)
    except OSError as e:
        if os.path.exists(partial):
            os.remove(partial)
        raise FormatError(f"{xmf_path}: cannot write the sidecar ({e.strerror})") from None
    return xmf_path


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m fluidbed_mr.xdmf", description=__doc__.split("\n\n")[0])
    p.add_argument("recording", help="a recording, simulate --record FILE.h5")
    p.add_argument("--out", help="the sidecar (default: the recording's name with .xmf)")
    p.add_argument("--accept-partial", action="store_true", help="also a recording cut short or a continuation")
    args = p.parse_args(argv)
    try:
        print(write_sidecar(args.recording, args.out, args.accept_partial))
    except FormatError as e:
        print(f"fluidbed_mr.xdmf: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
