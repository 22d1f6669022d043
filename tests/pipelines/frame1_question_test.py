#!/usr/bin/env python3
"""pipelines/frame1_question.py against a hand-computed voxel (docs/physics.md 12, eq 1-4).

One voxel of a 4 x 4 map (1 mm pixels) holds, in four frames inside the slab, 1 particle at
v_z = 1 m/s, 3 particles at rest, nothing, 1 particle at 1 m/s; a particle outside the slab moves
at 100 m/s and must never count. Then
  particle average  (1 + 0 + 1) / (1 + 3 + 1)  = 2/5
  frame 1           (1 + 0 + 1) / 3 frames      = 2/3
  frame 2           (1 + 0 + 1) / 4 frames      = 1/2
  cov(n, m)/mean(n) over the occupied frames     = -4/15 = particle - frame 1.
The same frames split into two overlapping pieces of one resumed run give the same numbers.
Usage: frame1_question_test.py SRC WORKDIR
"""
import csv
import json
import os
import subprocess
import sys

import h5py
import numpy as np

src, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
SCENE = """[bed]
diameter_m = 0.004
[map]
nx = 4
nz = 4
pixel_x_m = 0.001
pixel_z_m = 0.001
[slice]
tophat_halfwidth_m = 0.0025
centre_y_m = 0.0
[run]
settle_s = 0.0
"""
parked = [0.0005, 0.010, 0.0005]      # outside the slab (|y| = 10 mm > h)
inside = [0.0005, 0.0, 0.0005]        # voxel (m = 2, n = 0)
frames = [  # (positions, v_z) of the 4 particles
    ([inside, parked, parked, parked], [1.0, 100.0, 100.0, 100.0]),
    ([inside, inside, inside, parked], [0.0, 0.0, 0.0, 100.0]),
    ([parked, parked, parked, parked], [100.0] * 4),
    ([inside, parked, parked, parked], [1.0, 100.0, 100.0, 100.0]),
]


def write(path, ks, continues_from=None):
    with h5py.File(path, "w") as f:
        f.attrs["complete"] = 1
        if continues_from is not None:
            f.attrs["continues_run_from_time_s"] = 0.01 * continues_from
        f.create_group("scene").attrs["toml"] = SCENE
        f.create_dataset("frames/time", data=[0.01 * k for k in ks])
        f.create_dataset("frames/position", data=np.array([frames[k][0] for k in ks]))
        vel = np.zeros((len(ks), 4, 3))
        for i, k in enumerate(ks):
            vel[i, :, 2] = frames[k][1]
        f.create_dataset("frames/velocity", data=vel)
        f.create_group("end").attrs["frames"] = len(ks)


def run(out, *runs):
    cmd = [sys.executable, os.path.join(src, "pipelines/frame1_question.py"), "--out", out, "--zmax-m", "0.004"]
    for pieces in runs:
        cmd += ["--run", *pieces]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "frame1_summary.json")) as fh:
        summary = json.load(fh)
    with open(os.path.join(out, "frame1_variants.csv"), newline="") as fh:
        base = list(csv.reader(fh))[1]
    return summary, base


write(os.path.join(work, "whole.h5"), [0, 1, 2, 3])
write(os.path.join(work, "first.h5"), [0, 1, 2])
write(os.path.join(work, "rest.h5"), [2, 3], continues_from=2)
for runs in ([[os.path.join(work, "whole.h5")]], [[os.path.join(work, "first.h5"), os.path.join(work, "rest.h5")]]):
    summary, base = run(os.path.join(work, "out"), *runs)
    expected = (2 / 3 - 2 / 5) ** 2
    assert summary["frames_base"] == 4, summary
    assert summary["pixels_base"] == 1, summary
    assert abs(summary["frame1_minus_particle_base"] - expected) < 1e-14, (summary, expected)
    assert summary["identity_max_error_m_s"] < 1e-14, summary
    # frame2 - particle = (1/2 - 2/5)^2; occupancy n = 1, 3, 1 -> 5/3 per occupied voxel-frame; 1 of 4 empty
    assert abs(float(base[-1]) - (0.5 - 0.4) ** 2) < 1e-14, base
    assert abs(float(base[3]) - 5 / 3) < 1e-14 and abs(float(base[4]) - 0.25) < 1e-14, base
    # Cauchy-Schwarz: sd(n) sd(m) / mean(n) bounds |cov(n, m)| / mean(n) = 4/15 (here n and m are
    # perfectly anti-correlated, so the bound is reached).
    assert abs(summary["bound_on_frame1_minus_particle"] - (4 / 15) ** 2) < 1e-14, summary
    assert abs(summary["mean_correlation_n_m"] + 1) < 1e-12, summary
print("PASS frame1_question")
