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


def main():
    recording, xmf = sys.argv[1:3]
    root = ET.parse(xmf).getroot()
    check(root.tag == "Xdmf" and root.get("Version") == "3.0", "Xdmf Version 3.0")
    collections = root.findall("Domain/Grid")
    check(len(collections) == 1 and collections[0].get("GridType") == "Collection"
          and collections[0].get("CollectionType") == "Temporal", "one temporal collection")
    grids = collections[0].findall("Grid")
    with h5py.File(recording, "r") as f:
        time, n = f["frames/time"][()], f["particles/radius"].shape[0]
        position_shape, velocity_shape = f["frames/position"].shape, f["frames/velocity"].shape
    check(len(grids) == time.size, f"a grid per frame ({len(grids)} of {time.size})")
    check(all(float(g.find("Time").get("Value")) == t for g, t in zip(grids, time)), "grid k's Time = /frames/time[k]")
    problems = []
    for k, g in enumerate(grids):
        topology = g.find("Topology")
        if (topology.get("TopologyType"), topology.get("NumberOfElements")) != ("Polyvertex", str(n)):
            problems.append(f"grid {k}: topology")
        names = {a.get("Name"): a for a in g.findall("Attribute")}
        if set(names) != {"id", "radius", "velocity"} or names["velocity"].get("AttributeType") != "Vector":
            problems.append(f"grid {k}: attributes {sorted(names)}")
            continue
        for slab, shape in ((g.find("Geometry/DataItem"), position_shape), (names["velocity"].find("DataItem"), velocity_shape)):
            result = check_hyperslab(slab, k, shape, f"grid {k}: hyperslab")
            if result is not True:
                problems.append(result)
    check(not problems, f"every grid: Polyvertex of {n} points, id, radius, velocity; row k of position and velocity "
                        f"{problems[:3]}")
    check_hdf_items(root, os.path.dirname(os.path.abspath(xmf)), recording)
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} checks failed")
    print("PASS check_xdmf")


if __name__ == "__main__":
    main()
