#!/usr/bin/python3
"""Assertions on a finished 2-member study folder (pipelines/paper-study.sh, docs/study.md):
every output written, Table 5 and the noise floor with one row per averaging procedure over one
pixel set, a merged acquisition holding both members, two different packed beds, a report.

  check_study.py DIR
"""
import csv
import os
import sys

import h5py

d = sys.argv[1]
for f in ("report.md", "table5.csv", "noise_floor.csv", "mr.h5", "average.h5", "member0/bed.h5", "member1/bed.h5"):
    path = os.path.join(d, f)
    assert os.path.exists(path) and os.path.getsize(path) > 0, f"the study did not write {f}"
rows = list(csv.DictReader(open(f"{d}/table5.csv")))
methods = [r["method"] for r in rows]
want = ["frame1", "frame2", "particle_gaussian", "particle_tophat", "particle_volume_gaussian"]
assert sorted(methods) == want, f"table5.csv rows {methods}, expected {want}"
assert len({r["pixels"] for r in rows}) == 1, f"rows use different pixel sets: {[r['pixels'] for r in rows]}"
noise = [r["method"] for r in csv.DictReader(open(f"{d}/noise_floor.csv"))]
assert sorted(noise) == sorted(want + ["mr_type"]), f"noise_floor.csv rows {noise}"
# The merged acquisition holds both members: every line visited mr.averages times.
with h5py.File(f"{d}/mr.h5", "r") as f:
    s = f["study"].attrs
    assert s["members"] == 2 and s["all_members_held"] == 1, dict(s)
# The two members packed different beds (particles.seed differs).
with h5py.File(f"{d}/member0/bed.h5", "r") as a, h5py.File(f"{d}/member1/bed.h5", "r") as b:
    assert not (a["state/position"][()] == b["state/position"][()]).all(), "both members packed the same bed"
report = open(f"{d}/report.md").read()
for part in ("Table 5", "frame 1", "paper", "noise floor", "members: 2", "wall time", "figures/"):
    assert part in report, f"report.md lacks '{part}'"
print("study outputs ok:", ", ".join(f"{r['method']} {float(r['squared_difference_m2_s2']):.3g}" for r in rows))
