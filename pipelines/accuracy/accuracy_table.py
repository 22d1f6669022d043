#!/usr/bin/env python3
"""The accuracy-cost table and plot (docs/accuracy-cost.md): one row per run of
pipelines/accuracy/Snakefile, its cost (wall time per simulated second), its bed (mean and
standard deviation of the pressure drop, mean bed height, from the run's /diagnostics as
run-member.sh joins them into diagnostics.csv)
and its deviation from the reference (squared difference of each map from the reference's same
map, and its own Table 5). `reference/bed1`, the reference on the second packing, is the noise
floor of every deviation. A run that analysed another run's stream (its timing.txt says
shares_simulation_of=RUN) has that run's cost and diagnostics: the simulation a user choosing that
setting pays.

Usage: accuracy_table.py --out accuracy.csv --png accuracy.png --runs NAME/bedK ...
"""
import argparse
import csv
import os
import sys

import numpy as np

MAPS = ["mr_type", "frame1", "frame2", "particle_tophat", "particle_gaussian", "particle_volume_gaussian"]
TABLE5 = MAPS[1:]
NOISE_RUN = "reference/bed1"


def read_csv(path):
    with open(path, newline="") as f:
        return {r["method"]: r for r in csv.DictReader(f)}


def read_timing(path):
    """Wall and simulated time, and the run whose simulation this one shared ("" for its own)."""
    with open(path) as f:
        values = dict(line.strip().split("=", 1) for line in f if "=" in line)
    return float(values["wall_s"]), float(values["simulated_s"]), values.get("shares_simulation_of", "")


def bed_metrics(path):
    """Mean and standard deviation of the pressure drop and mean bed height over the frames of
    diagnostics.csv (NaN where the run has no gas: a DEM-only scene)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "pressure_drop" not in rows[0]:
        return float("nan"), float("nan"), float("nan")
    dp = np.array([float(r["pressure_drop"]) for r in rows])
    h = np.array([float(r["bed_height"]) for r in rows])
    return float(np.mean(dp)), float(np.std(dp)), float(np.mean(h))


def row_of(run):
    wall_s, simulated_s, shares = read_timing(os.path.join(run, "timing.txt"))
    dp_mean, dp_std, height = bed_metrics(os.path.join(run, "diagnostics.csv"))
    dev = read_csv(os.path.join(run, "deviation.csv"))
    t5 = read_csv(os.path.join(run, "table5.csv"))
    name, bed = run.rsplit("/", 1)
    row = {"run": name, "bed": bed, "wall_h_per_simulated_s": wall_s / 3600 / simulated_s,
           "shares_simulation_of": shares, "simulated_s": simulated_s, "pressure_drop_mean_pa": dp_mean, "pressure_drop_std_pa": dp_std,
           "bed_height_mean_m": height}
    for m in MAPS:
        if m not in dev:
            sys.exit(f"accuracy_table.py: {run}/deviation.csv has no row '{m}'")
        row[f"d2_{m}_m2_s2"] = float(dev[m]["squared_difference_m2_s2"])
        row[f"pixels_{m}"] = int(dev[m]["pixels"])
    for m in TABLE5:
        row[f"table5_{m}_m2_s2"] = float(t5[m]["squared_difference_m2_s2"])
    row["table5_pixels"] = int(next(iter(t5.values()))["pixels"])
    return row


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    noise = next((r for r in rows if f"{r['run']}/{r['bed']}" == NOISE_RUN), None)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    for ax, m, title in ((axes[0], "mr_type", "MR-type map"), (axes[1], "particle_tophat", "particle top-hat map")):
        key = f"d2_{m}_m2_s2"
        for r in rows:
            if f"{r['run']}/{r['bed']}" == NOISE_RUN:
                continue
            x = max(r[key], 1e-12)
            ax.scatter(x, r["wall_h_per_simulated_s"], s=30, zorder=3)
            ax.annotate(r["run"], (x, r["wall_h_per_simulated_s"]), fontsize=7, xytext=(3, 3),
                        textcoords="offset points", zorder=4)
        if noise is not None:
            ax.axvspan(1e-12, max(noise[key], 1e-12), color="0.88", zorder=0, label="noise floor (second packing)")
            ax.legend(loc="best", fontsize=8)
        ax.set_xscale("log")
        ax.set_xlabel(f"squared difference from the reference's {title} (m²/s²; 0 drawn at 1e-12)")
        ax.set_ylabel("wall time per simulated second (h)")
        ax.set_title(title)
    fig.savefig(path + ".partial.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".partial.png", path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--png", required=True)
    ap.add_argument("--runs", nargs="+", required=True)
    a = ap.parse_args()
    rows = [row_of(r) for r in a.runs]
    with open(a.out + ".partial", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(a.out + ".partial", a.out)
    plot(rows, a.png)


if __name__ == "__main__":
    main()
