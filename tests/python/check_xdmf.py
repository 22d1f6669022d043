#!/usr/bin/python3
"""A recording's XDMF sidecar (python3 -m fluidbed_mr.xdmf) references what the recording holds.

Usage: check_xdmf.py RECORDING.h5 SIDECAR.xmf      exit status 0 on pass

Parses the sidecar with xml.etree: XDMF 3, one temporal collection with a Polyvertex grid per
frame of /frames whose Time is that frame's /frames/time; every Format="HDF" DataItem names a
dataset of the recording with exactly the stated Dimensions, NumberType and Precision; every
HyperSlab selects a whole row inside its dataset, of the hyperslab's stated Dimensions, and row k
of grid k; every grid has the attributes id, radius and velocity on its N points.
"""

import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def dims_of(item):
    return tuple(int(v) for v in item.get("Dimensions").split())


def xdmf_type(dtype):
    return ("Float" if dtype.kind == "f" else "Int" if dtype.kind == "i" else "UInt"), str(dtype.itemsize)


def check_hdf_items(root, xmf_dir, recording):
    items = [e for e in root.iter("DataItem") if e.get("Format") == "HDF"]
    bad = []
    for item in items:
        file_part, _, dataset = item.text.strip().partition(":")
        path = os.path.join(xmf_dir, file_part)
        if os.path.realpath(path) != os.path.realpath(recording):
            bad.append(f"{item.text}: not the recording")
            continue
        with h5py.File(path, "r") as f:
            if dataset not in f:
                bad.append(f"{item.text}: no such dataset")
                continue
            d = f[dataset]
            if dims_of(item) != d.shape:
                bad.append(f"{item.text}: Dimensions {dims_of(item)}, dataset {d.shape}")
            if (item.get("NumberType"), item.get("Precision")) != xdmf_type(d.dtype):
                bad.append(f"{item.text}: {item.get('NumberType')}{item.get('Precision')}, dataset {d.dtype}")
    check(items and not bad, f"{len(items)} HDF DataItems name datasets of the recording with their shape and type "
                             f"{bad[:3]}")


def check_hyperslab(slab, row, shape, where):
    selection, data = list(slab.findall("DataItem"))
    values = np.array(selection.text.split(), dtype=int).reshape(3, -1)
    start, stride, count = values
    last = start + (count - 1) * stride
    ok = (dims_of(selection) == (3, len(shape)) and np.all(start >= 0) and np.all(last < np.array(shape))
          and int(start[0]) == row and int(count[0]) == 1 and tuple(count[1:]) == shape[1:]
          and dims_of(slab) == tuple(count[1:]) and dims_of(data) == shape)
    return ok or where


PARTICLE_VECTORS = ("velocity", "angular_velocity", "contact_force", "gas_force")
GAS_ATTRIBUTES = {"voidage": ("gas_voidage", "Scalar"), "pressure": ("gas_pressure", "Scalar"),
                  "velocity": ("gas_velocity", "Vector")}


def mixed_cells(topology, points):
    """The cell count of an XDMF mixed topology, or None if an entry is not a wedge or hexahedron
    followed by that many indices of `points` points."""
    cells, k = 0, 0
    while k < topology.size:
        corners = {8: 6, 9: 8}.get(int(topology[k]))
        if corners is None:
            return None
        indices = topology[k + 1:k + 1 + corners]
        if indices.size != corners or indices.min() < 0 or indices.max() >= points:
            return None
        cells, k = cells + 1, k + 1 + corners
    return cells


def check_gas(collection, f, time):
    grids = collection.findall("Grid")
    cells = int(f["gas_grid"].attrs["cells"])
    counted = mixed_cells(f["gas_grid/topology"][()], f["gas_grid/points"].shape[0])
    check(counted == cells, f"/gas_grid/topology: {counted} wedges and hexahedra on /gas_grid/points, cells = {cells}")
    check(len(grids) == time.size and all(float(g.find("Time").get("Value")) == t for g, t in zip(grids, time)),
          f"gas: a grid per frame at /frames/time ({len(grids)})")
    problems = []
    for k, g in enumerate(grids):
        topology = g.find("Topology")
        if (topology.get("TopologyType"), topology.get("NumberOfElements")) != ("Mixed", str(cells)):
            problems.append(f"gas grid {k}: topology")
        if topology.find("DataItem").text.strip().split(":")[-1] != "/gas_grid/topology" or \
                g.find("Geometry/DataItem").text.strip().split(":")[-1] != "/gas_grid/points":
            problems.append(f"gas grid {k}: topology or geometry dataset")
        names = {a.get("Name"): a for a in g.findall("Attribute")}
        if set(names) != set(GAS_ATTRIBUTES):
            problems.append(f"gas grid {k}: attributes {sorted(names)}")
            continue
        for name, (dataset, kind) in GAS_ATTRIBUTES.items():
            a = names[name]
            result = check_hyperslab(a.find("DataItem"), k, f[f"frames/{dataset}"].shape, f"gas grid {k}: {name}")
            if a.get("Center") != "Cell" or a.get("AttributeType") != kind or result is not True:
                problems.append(f"gas grid {k}: {name}")
    check(not problems, f"every gas grid: Mixed of {cells} cells, cell attributes voidage, pressure, velocity from row "
                        f"k {problems[:3]}")


def main():
    recording, xmf = sys.argv[1:3]
    root = ET.parse(xmf).getroot()
    check(root.tag == "Xdmf" and root.get("Version") == "3.0", "Xdmf Version 3.0")
    collections = root.findall("Domain/Grid")
    with h5py.File(recording, "r") as f:
        time, n = f["frames/time"][()], f["particles/radius"].shape[0]
        shapes = {name: f[f"frames/{name}"].shape for name in PARTICLE_VECTORS if f"frames/{name}" in f}
        position_shape = f["frames/position"].shape
        has_gas = "gas_grid" in f
        check(len(collections) == 1 + has_gas and all(c.get("GridType") == "Collection"
                                                      and c.get("CollectionType") == "Temporal" for c in collections)
              and [c.get("Name") for c in collections] == ["particles", "gas"][:1 + has_gas],
              f"{1 + has_gas} temporal collection(s): particles{', gas' if has_gas else ''}")
        if has_gas and len(collections) == 2:
            check_gas(collections[1], f, time)
    grids = collections[0].findall("Grid")
    check(len(grids) == time.size, f"a grid per frame ({len(grids)} of {time.size})")
    check(all(float(g.find("Time").get("Value")) == t for g, t in zip(grids, time)), "grid k's Time = /frames/time[k]")
    problems = []
    for k, g in enumerate(grids):
        topology = g.find("Topology")
        if (topology.get("TopologyType"), topology.get("NumberOfElements")) != ("Polyvertex", str(n)):
            problems.append(f"grid {k}: topology")
        names = {a.get("Name"): a for a in g.findall("Attribute")}
        vectors_ok = all(names[v].get("AttributeType") == "Vector" for v in shapes if v in names)
        if set(names) != {"id", "radius"} | set(shapes) or not vectors_ok:
            problems.append(f"grid {k}: attributes {sorted(names)}")
            continue
        slabs = [(g.find("Geometry/DataItem"), position_shape)]
        slabs += [(names[v].find("DataItem"), shapes[v]) for v in shapes]
        for slab, shape in slabs:
            result = check_hyperslab(slab, k, shape, f"grid {k}: hyperslab")
            if result is not True:
                problems.append(result)
    check(not problems, f"every grid: Polyvertex of {n} points, id, radius, {', '.join(shapes)}; row k of position "
                        f"and of each {problems[:3]}")
    check_hdf_items(root, os.path.dirname(os.path.abspath(xmf)), recording)
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} checks failed")
    print("PASS check_xdmf")


if __name__ == "__main__":
    main()
