#!/usr/bin/python3
"""Random sequential insertion of the paper's bed (Table 1): N monodisperse spheres of
diameter d in the 44 mm tube, no overlaps with each other, the wall or the floor.

Writes a LAMMPS data file (atom_style sphere: id type diameter density x y z) that both
LAMMPS and LIGGGHTS (atom_style granular) read. The spheres fill a cylinder of radius
R_w - R - gap from z = R + gap up to the height where the loose solids fraction is `--phi`
(default 0.30, RSA jams near 0.38); in.pack_and_settle then lets them fall and settle.

usage: insert_bed.py OUT.data [--n 30250] [--phi 0.30] [--seed 1]
"""
import argparse
import math
import random


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--n", type=int, default=30250)
    ap.add_argument("--d", type=float, default=1.2e-3)
    ap.add_argument("--rho", type=float, default=900.0)
    ap.add_argument("--tube-radius", type=float, default=0.022)
    ap.add_argument("--top", type=float, default=0.12)
    ap.add_argument("--phi", type=float, default=0.30)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()

    rad = a.d / 2
    gap = 0.02 * a.d
    rmax = a.tube_radius - rad - gap
    z0 = rad + gap
    vol = a.n * math.pi * a.d ** 3 / 6
    height = vol / a.phi / (math.pi * rmax ** 2)
    z1 = z0 + height
    if z1 + rad > a.top:
        raise SystemExit("insertion region %.4f m exceeds the domain top" % z1)
    dmin2 = (a.d * 1.0001) ** 2
    cell = a.d * 1.0001
    grid = {}
    rng = random.Random(a.seed)
    pts = []
    tries = 0
    max_tries = 400 * a.n
    while len(pts) < a.n:
        tries += 1
        if tries > max_tries:
            raise SystemExit("insertion failed: %d of %d placed" % (len(pts), a.n))
        x = rng.uniform(-rmax, rmax)
        y = rng.uniform(-rmax, rmax)
        if x * x + y * y > rmax * rmax:
            continue
        z = rng.uniform(z0, z1)
        ci, cj, ck = int(math.floor(x / cell)), int(math.floor(y / cell)), int(math.floor(z / cell))
        ok = True
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                for dk in (-1, 0, 1):
                    for (px, py, pz) in grid.get((ci + di, cj + dj, ck + dk), ()):
                        if (px - x) ** 2 + (py - y) ** 2 + (pz - z) ** 2 < dmin2:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
        if not ok:
            continue
        grid.setdefault((ci, cj, ck), []).append((x, y, z))
        pts.append((x, y, z))

    half = a.tube_radius + 0.0005
    with open(a.out, "w") as f:
        f.write("fluidbed-mr reference bed: %d spheres d=%g m, RSA phi=%.3f seed=%d\n\n"
                % (a.n, a.d, a.phi, a.seed))
        f.write("%d atoms\n1 atom types\n\n" % a.n)
        f.write("%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\n"
                % (-half, half, -half, half, 0.0, a.top))
        f.write("Atoms\n\n")
        for i, (x, y, z) in enumerate(pts, 1):
            f.write("%d 1 %.9g %.9g %.17g %.17g %.17g\n" % (i, a.d, a.rho, x, y, z))
    print("inserted %d spheres in z = [%.4f, %.4f] m after %d tries" % (a.n, z0, z1, tries))


if __name__ == "__main__":
    main()
