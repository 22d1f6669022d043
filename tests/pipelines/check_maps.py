#!/usr/bin/python3
"""Assertions on fluidbed-mr map files for the pipeline tests (prints expected/actual/tolerance).

  check_maps.py equal A.h5 B.h5              every map in A equals B's bit for bit (NaN == NaN)
  check_maps.py plug A.h5 V [MIN_PIXELS]     particle-based and frame1 maps == V (rel 1e-12)
                                             where defined, frame2 within [0, V]
  check_maps.py absent PATH                  no file at PATH (a failed run left nothing complete)
"""
import os
import sys

import h5py
import numpy as np


def die(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def maps(path):
    with h5py.File(path, "r") as f:
        if f.attrs.get("complete") != 1:
            die(f"{path}: not complete")
        return {m: (f["maps"][m]["velocity_z"][()], f["maps"][m]["weight"][()]) for m in f["maps"]}


def equal(a, b):
    ma, mb = maps(a), maps(b)
    if sorted(ma) != sorted(mb):
        die(f"maps differ: {sorted(ma)} vs {sorted(mb)}")
    for m in ma:
        for k, (x, y) in enumerate(zip(ma[m], mb[m])):
            if not np.array_equal(x, y, equal_nan=True):
                bad = np.sum(~((x == y) | (np.isnan(x) & np.isnan(y))))
                die(f"{m} {'velocity' if k == 0 else 'weight'}: {bad} pixels differ between {a} and {b}")
    print(f"ok: {len(ma)} maps identical")


def plug(path, v, min_pixels=100):
    for m, (vel, w) in maps(path).items():
        defined = np.isfinite(vel)
        n = int(defined.sum())
        if n < min_pixels:
            die(f"{m}: {n} defined pixels, expected at least {min_pixels}")
        if m == "frame2":
            lo, hi = min(0.0, v), max(0.0, v)
            bad = np.sum((vel[defined] < lo - 1e-12) | (vel[defined] > hi + 1e-12))
            if bad:
                die(f"frame2: {bad} pixels outside [{lo}, {hi}]")
        elif m.startswith("particle") or m in ("frame1", "mr_type"):
            tol = 1e-12 if m != "mr_type" else 0.01
            err = np.max(np.abs(vel[defined] - v)) / abs(v)
            if err > tol:
                die(f"{m}: max relative deviation from V = {v} is {err:.3g}, tolerance {tol}")
        print(f"ok: {m}: {n} pixels")


def main():
    cmd = sys.argv[1]
    if cmd == "equal":
        equal(sys.argv[2], sys.argv[3])
    elif cmd == "plug":
        plug(sys.argv[2], float(sys.argv[3]), int(sys.argv[4]) if len(sys.argv) > 4 else 100)
    elif cmd == "absent":
        if os.path.exists(sys.argv[2]):
            die(f"{sys.argv[2]} exists, but the run that writes it failed")
        print(f"ok: {sys.argv[2]} absent")
    else:
        die(f"unknown command {cmd}")


if __name__ == "__main__":
    main()
