#!/usr/bin/python3
"""Test of the compare stage's table (paper eq 11-12, Table 5): one pixel set for every row.

Usage: compare_table_test.py BUILD_DIR SOURCE_DIR      exit status 0 on pass

Writes small synthetic map files (4 x 3 pixels of 1 mm; bed radius 1.6 mm and zmax 2 mm leave the
8 pixels of rows 0 and 1) with different undefined pixels, runs build/bin/compare and checks the
printed N and the CSV against answers computed by hand; frame2's never-occupied voxel enters as
eq 1's zero velocity. Then checks that a table with no common pixel fails naming the empty map.
"""

import csv
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figures_test import write_map_file  # noqa: E402  (the map file layout of common/map_file.h)

NX, NZ, PIXEL_M = 4, 3, 1e-3
FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def uniform(v):
    a = np.full((NZ, NX), v)
    a[2, :] = 9.0  # row 2 (z = 2.5 mm) lies above zmax: never compared
    return a


def write_map(path, maps, weights=None):
    write_map_file(path, maps, nx=NX, nz=NZ, px=PIXEL_M, pz=PIXEL_M)
    with h5py.File(path, "a") as f:
        for method, w in (weights or {}).items():
            f["maps"][method]["weight"][...] = w


def make_inputs(work):
    ref = uniform(0.0)
    ref[0, 0] = np.nan  # [n, m]: the reference undefined at (m, n) = (0, 0)
    tophat = uniform(0.25)
    tophat[1, 3] = np.nan
    frame2 = uniform(0.125)
    frame2[1, 2:] = np.nan  # never occupied: (2, 1) and (3, 1)
    frame2_weight = np.where(np.isfinite(frame2), 4.0, 0.0)
    paths = {"ref": os.path.join(work, "ref.h5"), "avg": os.path.join(work, "avg.h5"),
             "empty": os.path.join(work, "empty.h5")}
    write_map_file(paths["ref"], {"mr_type": ref}, nx=NX, nz=NZ, px=PIXEL_M, pz=PIXEL_M)
    write_map(paths["avg"], {"frame2": frame2, "particle_gaussian": uniform(0.5), "particle_tophat": tophat},
              {"frame2": frame2_weight})
    write_map_file(paths["empty"], {"frame1": np.full((NZ, NX), np.nan)}, nx=NX, nz=NZ, px=PIXEL_M, pz=PIXEL_M)
    return paths


def run_compare(build_dir, work, reference, *maps):
    table = os.path.join(work, "table.csv")
    cmd = [os.path.join(build_dir, "bin", "compare"), "--reference", reference, "--bed-radius-m", "1.6e-3",
           "--zmax-m", "2e-3", "--csv", table, *maps]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    rows = list(csv.DictReader(open(table))) if r.returncode == 0 else []
    return r, {row["method"]: row for row in rows}


def check_table(build_dir, work, paths, what, maps, n_expected, expected):
    r, rows = run_compare(build_dir, work, paths["ref"] + ":mr_type", *maps)
    check(r.returncode == 0, f"{what}: compare succeeds (rc {r.returncode}, stderr {r.stderr.strip()!r})")
    check(f"N = {n_expected} pixels" in r.stdout, f"{what}: the table prints N = {n_expected} once:\n{r.stdout}")
    check(r.stdout.count("N = ") == 1, f"{what}: N printed once")
    for method, value in expected.items():
        row = rows.get(method)
        check(row is not None and int(row["pixels"]) == n_expected, f"{what}: CSV {method} pixels = {n_expected}")
        got = float(row["squared_difference_m2_s2"]) if row else float("nan")
        check(abs(got - value) <= 1e-15 * value, f"{what}: {method} dv^2 = {got!r}, by hand {value!r}")


def main(argv):
    if len(argv) != 3:
        print("usage: compare_table_test.py BUILD_DIR SOURCE_DIR", file=sys.stderr)
        return 2
    build_dir = argv[1]
    with tempfile.TemporaryDirectory(prefix="compare_table_test_") as work:
        paths = make_inputs(work)
        # Every map: 8 pixels less (0,0) (reference) and (3,1) (tophat) = 6; frame2's (2,1) is 0 there.
        check_table(build_dir, work, paths, "whole table", [paths["avg"]], 6,
                    {"particle_gaussian": 0.25, "particle_tophat": 0.0625, "frame2": 5 * 0.125**2 / 6})
        # frame2 alone: 8 less (0,0) = 7, both never-occupied voxels count as 0 against 0.
        check_table(build_dir, work, paths, "frame2 alone", [paths["avg"] + ":frame2"], 7,
                    {"frame2": 5 * 0.125**2 / 7})
        r, _ = run_compare(build_dir, work, paths["ref"] + ":mr_type", paths["avg"], paths["empty"])
        lines = [line for line in r.stderr.splitlines() if line.strip()]
        check(r.returncode == 2, f"no common pixel: exit 2 (rc {r.returncode})")
        check(len(lines) == 1 and paths["empty"] + ":frame1" in r.stderr,
              f"no common pixel: one line naming the empty map ({r.stderr.strip()!r})")
    print(f"{len(FAILURES)} failure(s)" if FAILURES else "all passed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
