#!/usr/bin/env python3
"""Joins compare's one-row CSVs (the noise floor: one map of half a against the same map of
half b) into one table: method, squared difference (m^2/s^2), pixels.

Usage: join_csv.py OUT.csv IN.csv ...
"""
import csv
import os
import sys


def main(out, inputs):
    rows = []
    for path in inputs:
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                rows.append({"method": r["method"], "squared_difference_m2_s2": r["squared_difference_m2_s2"],
                             "pixels": r["pixels"]})
    if not rows:
        sys.exit(f"join_csv.py: {', '.join(inputs)}: no rows")
    with open(out + ".partial", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["method", "squared_difference_m2_s2", "pixels"])
        w.writeheader()
        w.writerows(rows)
    os.replace(out + ".partial", out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
