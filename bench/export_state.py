#!/usr/bin/python3
"""Export the settled reference bed (LAMMPS write_dump of bench/lammps/in.pack_and_settle) to
the files the three DEM codes read, and report its height and packing fraction.

usage: export_state.py DUMP OUTDIR [--agitate 0.3] [--seed 7] [--skip-fluidbed]

Writes into OUTDIR (scratch, never committed):
  bed.txt             columns x y z radius (SI), one particle a line, ordered by LAMMPS id
  bed.data            LAMMPS data file, atom_style sphere / LIGGGHTS granular, velocities zero
  bed_agitated.data   the same positions, random velocities (each component normal with
                      sigma = agitate/sqrt(3), so the rms speed is `agitate` m/s), no spin
  state.h5            fluidbed-mr state (root attrs format = "fluidbed-mr state",
                      format_version = 1, complete = 1, time_s = 0.0; /state/position,
                      /state/velocity, /state/angular_velocity (N,3); /particles/radius (N,))
  state_agitated.h5   the same with the agitated velocities
  bed_stats.txt       'key value' lines: n, height_max_m, height_p99_m, phi_max, phi_p99, ...
The settled file keeps zero velocities and spins (the residual ones are below 2 mm/s).
"""
import argparse
import math
import os
import subprocess
import sys

import numpy as np

TUBE_RADIUS = 0.022
DENSITY = 900.0
TOP = 0.12


def read_dump(path):
    with open(path) as f:
        lines = f.read().splitlines()
    i = lines.index("ITEM: NUMBER OF ATOMS")
    n = int(lines[i + 1])
    j = next(k for k, s in enumerate(lines) if s.startswith("ITEM: ATOMS"))
    cols = lines[j].split()[2:]
    data = np.loadtxt(lines[j + 1:j + 1 + n], ndmin=2)
    if data.shape[0] != n:
        raise SystemExit("%s: %d atoms announced, %d read" % (path, n, data.shape[0]))
    rec = {c: data[:, k] for k, c in enumerate(cols)}
    order = np.argsort(rec["id"])
    return {c: v[order] for c, v in rec.items()}


def bed_stats(pos, rad):
    top = pos[:, 2] + rad
    vol = float(np.sum(4.0 / 3.0 * math.pi * rad ** 3))
    area = math.pi * TUBE_RADIUS ** 2
    h_max = float(top.max())
    h_p99 = float(np.percentile(top, 99.0))
    r = np.hypot(pos[:, 0], pos[:, 1])
    return {
        "n": len(rad),
        "height_max_m": h_max,
        "height_p99_m": h_p99,
        "phi_max": vol / (area * h_max),
        "phi_p99": vol / (area * h_p99),
        "min_z_minus_r_m": float((pos[:, 2] - rad).min()),
        "max_r_plus_radius_m": float((r + rad).max()),
    }


def write_data(path, pos, rad, vel, title):
    n = len(rad)
    half = TUBE_RADIUS + 0.0005
    with open(path, "w") as f:
        f.write("%s\n\n%d atoms\n1 atom types\n\n" % (title, n))
        f.write("%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\n"
                % (-half, half, -half, half, 0.0, TOP))
        f.write("Atoms\n\n")
        for i in range(n):
            f.write("%d 1 %.17g %.9g %.17g %.17g %.17g\n"
                    % (i + 1, 2 * rad[i], DENSITY, pos[i, 0], pos[i, 1], pos[i, 2]))
        f.write("\nVelocities\n\n")
        for i in range(n):
            f.write("%d %.17g %.17g %.17g 0 0 0\n" % (i + 1, vel[i, 0], vel[i, 1], vel[i, 2]))


def write_h5(path, pos, rad, vel, omega):
    import h5py
    tmp = path + ".partial"
    with h5py.File(tmp, "w") as f:
        f.attrs["format"] = "fluidbed-mr state"
        f.attrs["format_version"] = np.int64(1)
        f.attrs["time_s"] = np.float64(0.0)
        for name, arr, units in (("state/position", pos, "m"), ("state/velocity", vel, "m/s"),
                                 ("state/angular_velocity", omega, "rad/s"),
                                 ("particles/radius", rad, "m")):
            ds = f.create_dataset(name, data=np.ascontiguousarray(arr, dtype=np.float64))
            ds.attrs["units"] = units
        f.attrs["complete"] = np.int64(1)
    os.replace(tmp, path)


# ---------------------------------------------------------------------------------------------
# >>> fluidbed-mr DEM hook (for the lead): time our simulate on OUTDIR/state.h5 and
# >>> OUTDIR/state_agitated.h5 with the paper's contact parameters, dt = 1.25e-6 s, skin 1.2e-4 m,
# >>> 1 and 2 threads, and return rows (code, procs, bed, particle_steps_per_s, breakdown).
# ---------------------------------------------------------------------------------------------
def run_fluidbed(repo, outdir):
    exe = os.path.join(repo, "build", "bin", "simulate")
    try:
        out = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=30)
        text = out.stdout + out.stderr
    except (OSError, subprocess.TimeoutExpired):
        text = ""
    if "pack" not in text:
        print("fluidbed-mr DEM not built yet")
        return []
    print("fluidbed-mr DEM found at %s: pipelines/bench-dem-reference.sh times it with build/bin/dem_bench "
          "on %s and %s" % (exe, os.path.join(outdir, "state.h5"), os.path.join(outdir, "state_agitated.h5")))
    return []


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump")
    ap.add_argument("outdir")
    ap.add_argument("--agitate", type=float, default=0.3, help="rms speed of the agitated bed, m/s")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--skip-fluidbed", action="store_true", help="do not look for our simulate")
    ap.add_argument("--repo", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    a = ap.parse_args()

    rec = read_dump(a.dump)
    pos = np.stack([rec["x"], rec["y"], rec["z"]], axis=1)
    rad = rec["radius"]
    n = len(rad)
    zero = np.zeros((n, 3))
    os.makedirs(a.outdir, exist_ok=True)

    st = bed_stats(pos, rad)
    if "vx" in rec:
        v = np.stack([rec["vx"], rec["vy"], rec["vz"]], axis=1)
        st["residual_rms_speed_m_s"] = float(np.sqrt(np.mean(np.sum(v * v, axis=1))))
    with open(os.path.join(a.outdir, "bed_stats.txt"), "w") as f:
        for k, v in st.items():
            f.write("%s %s\n" % (k, repr(v)))
    for k, v in st.items():
        print("bed %s %s" % (k, v))

    np.savetxt(os.path.join(a.outdir, "bed.txt"), np.column_stack([pos, rad]), fmt="%.17g",
               header="x y z radius (m); settled fluidbed-mr reference bed, %d particles" % n)
    write_data(os.path.join(a.outdir, "bed.data"), pos, rad, zero,
               "fluidbed-mr settled reference bed, %d spheres, velocities zero" % n)
    rng = np.random.default_rng(a.seed)
    vel = rng.normal(0.0, a.agitate / math.sqrt(3.0), size=(n, 3))
    write_data(os.path.join(a.outdir, "bed_agitated.data"), pos, rad, vel,
               "fluidbed-mr agitated reference bed, %d spheres, rms speed %g m/s seed %d" % (n, a.agitate, a.seed))
    write_h5(os.path.join(a.outdir, "state.h5"), pos, rad, zero, zero)
    write_h5(os.path.join(a.outdir, "state_agitated.h5"), pos, rad, vel, zero)
    print("wrote bed.txt bed.data bed_agitated.data state.h5 state_agitated.h5 in %s" % a.outdir)

    if not a.skip_fluidbed:
        run_fluidbed(a.repo, a.outdir)


if __name__ == "__main__":
    sys.exit(main())
