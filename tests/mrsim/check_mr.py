#!/usr/bin/python3
"""Assertions on mrsim output for the mrsim pipeline tests (prints expected, actual, tolerance).

  check_mr.py near FILE[:METHOD] V TOL [MIN_PIXELS]  every defined bed-interior pixel within TOL of V (m/s)
  check_mr.py rms FILE[:METHOD]                      prints the RMS velocity over the bed interior
  check_mr.py attr FILE NAME                         prints attribute NAME of /mr
  check_mr.py same_kspace A B                        /mr k-space and visits equal bit for bit
The bed interior: 3 mm < z < 27 mm, |x| < 18 mm (the kinematic bed fills z < 30 mm, r < 22 mm).
"""
import sys

import h5py
import numpy as np


def die(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def interior(spec):
    path, _, method = spec.partition(":")
    method = method or "mr_type"
    with h5py.File(path, "r") as f:
        if f.attrs.get("complete") != 1:
            die(f"{path}: not complete")
        g = f["maps"]
        v = g[method]["velocity_z"][()]
        nx, nz, dx, dz = (g.attrs[k] for k in ("nx", "nz", "pixel_x_m", "pixel_z_m"))
    x = (np.arange(nx) - (nx - 1) / 2) * dx
    z = (np.arange(nz) + 0.5) * dz
    Z, X = np.meshgrid(z, x, indexing="ij")
    m = (Z > 3e-3) & (Z < 27e-3) & (np.abs(X) < 18e-3) & np.isfinite(v)
    return v[m]


def main(argv):
    cmd = argv[1]
    if cmd == "near":
        v = interior(argv[2])
        want, tol = float(argv[3]), float(argv[4])
        need = int(argv[5]) if len(argv) > 5 else 100
        if v.size < need:
            die(f"{argv[2]}: {v.size} defined interior pixels, expected at least {need}")
        worst = np.abs(v - want).max()
        print(f"{argv[2]}: {v.size} interior pixels, expected {want} m/s, mean {v.mean():.6g}, "
              f"largest |v - expected| {worst:.3g} m/s, tolerance {tol:g}")
        if worst > tol:
            die(f"{argv[2]}: largest |v - {want}| = {worst:.4g} m/s exceeds {tol:g}")
    elif cmd == "rms":
        v = interior(argv[2])
        print(f"{np.sqrt(np.mean(v ** 2)):.6g}")
    elif cmd == "attr":
        with h5py.File(argv[2], "r") as f:
            print(f["mr"].attrs[argv[3]])
    elif cmd == "same_kspace":
        with h5py.File(argv[2], "r") as a, h5py.File(argv[3], "r") as b:
            for d in ("kspace_re", "kspace_im", "line_visits"):
                if not np.array_equal(a["mr"][d][()], b["mr"][d][()]):
                    die(f"/mr/{d} differs between {argv[2]} and {argv[3]}")
    else:
        die("unknown command " + cmd)


if __name__ == "__main__":
    main(sys.argv)
