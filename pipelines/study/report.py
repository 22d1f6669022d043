#!/usr/bin/env python3
"""Writes a study's report.md (docs/study.md): the paper's Table 5 beside this study's, the
figures, what was run (preset, members, excitations, simulated and wall time) and the noise
floor between the two halves of the study.

Usage: report.py --out report.md --table table5.csv --figures DIR --scene S --preset P
                 --members M --merged-mr mr.h5 [--noise noise_floor.csv] --timing T0 T1 ...
"""
import argparse
import csv
import os
import sys

import h5py

# Boyce et al. (2013), Table 5: squared velocity difference from MR-type postprocessing, m^2/s^2.
PAPER_TABLE5 = {
    "frame1": 45.9e-3,
    "frame2": 5.10e-3,
    "particle_tophat": 0.318e-3,
    "particle_gaussian": 0.316e-3,
    "particle_volume_gaussian": 0.314e-3,
}
LABELS = {
    "frame1": "frame 1",
    "frame2": "frame 2",
    "particle_tophat": "particle-based, top-hat slice",
    "particle_gaussian": "particle-based, Gaussian slice",
    "particle_volume_gaussian": "particle-volume-based, Gaussian slice",
    "mr_type": "MR-type postprocessing",
}


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"report.py: {path}: no rows")
    return rows


def read_timing(path):
    values = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.strip().partition("=")
            if key:
                values[key] = value
    for key in ("member", "wall_s", "simulated_s"):
        if key not in values:
            sys.exit(f"report.py: {path}: no '{key}='")
    return values


def mr_summary(path):
    """Excitations and k-space completeness of the merged acquisition, from its attributes."""
    with h5py.File(path, "r") as f:
        out = {}
        for group in ("mr", "study"):
            if group in f:
                out.update({f"{group}.{k}": v for k, v in f[group].attrs.items()})
        return out


def e3(x):
    return f"{float(x) * 1e3:.3f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--table", required=True)
    ap.add_argument("--figures", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--preset", required=True)
    ap.add_argument("--members", type=int, required=True)
    ap.add_argument("--merged-mr", required=True)
    ap.add_argument("--noise")
    ap.add_argument("--timing", nargs="+", required=True)
    a = ap.parse_args()

    rows = read_rows(a.table)
    timings = [read_timing(t) for t in a.timing]
    noise = {r["method"]: r for r in read_rows(a.noise)} if a.noise else {}
    mr = mr_summary(a.merged_mr)
    pixels = sorted({r["pixels"] for r in rows})

    lines = ["# Study report", ""]
    lines += [f"- scene: `{os.path.basename(a.scene)}`, preset: `{os.path.basename(a.preset)}`",
              f"- members: {a.members} (each its own packed bed, its own block of one phase-encode schedule)"]
    wall = [float(t["wall_s"]) for t in timings]
    sim = [float(t["simulated_s"]) for t in timings]
    runs = [int(t.get("invocations", 1)) for t in timings]
    lines += [f"- simulated time per member: {', '.join(f'{s:.3f} s' for s in sim)} (start-up discard included)",
              f"- wall time per member: {', '.join(f'{w / 60:.1f} min' for w in wall)} "
              f"(invocations per member: {', '.join(str(r) for r in runs)}; a member's wall time adds up all "
              f"of them, its resumed runs included); total {sum(wall) / 60:.1f} min ({sum(wall) / 3600:.2f} h)"]
    for key in sorted(mr):
        if key.endswith(("excitations", "averages", "unvisited_lines", "members", "all_members_held")):
            lines.append(f"- {key}: {mr[key]}")
    lines += ["", "## Table 5: squared difference from the MR-type map", "",
              f"Over one pixel set of N = {', '.join(pixels)} pixels (every compared map defined, z <= zmax).", "",
              "| averaging procedure | this study (1e-3 m²/s²) | paper (1e-3 m²/s²) | noise floor (1e-3 m²/s²) |",
              "|---|---|---|---|"]
    for r in rows:
        m = r["method"]
        paper = e3(PAPER_TABLE5[m]) if m in PAPER_TABLE5 else "0"
        floor = ""
        if m in noise and "mr_type" in noise:
            floor = e3((float(noise[m]["squared_difference_m2_s2"]) + float(noise["mr_type"]["squared_difference_m2_s2"])) / 4)
        lines.append(f"| {LABELS.get(m, m)} | {e3(r['squared_difference_m2_s2'])} | {paper} | {floor} |")
    if noise:
        lines += ["", "## Noise floor", "",
                  "The same maps from the two halves of the study (even and odd members), each against the other:",
                  "", "| map | half a against half b (1e-3 m²/s²) | pixels |", "|---|---|---|"]
        for m, r in noise.items():
            lines.append(f"| {LABELS.get(m, m)} | {e3(r['squared_difference_m2_s2'])} | {r['pixels']} |")
        lines += ["", "Each half holds half the samples, so its sampling variance is twice the whole study's, and the",
                  "difference of two halves four times. The noise floor of a Table 5 row is therefore about",
                  "(d²(X_a, X_b) + d²(MR_a, MR_b)) / 4: a row below it does not differ from MR-type beyond sampling noise."]
    figs = sorted(f for f in os.listdir(a.figures) if f.endswith(".png"))
    rel = os.path.relpath(a.figures, os.path.dirname(os.path.abspath(a.out)))
    lines += ["", "## Figures", ""] + [f"![{f}]({rel}/{f})" for f in figs]
    with open(a.out + ".partial", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(a.out + ".partial", a.out)


if __name__ == "__main__":
    main()
