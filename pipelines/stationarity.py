#!/usr/bin/env python3
"""When is a bed stationary? The start-up discard of a study chosen by a measured criterion
(docs/study.md, "Start-up discard").

Reads a recording's /diagnostics (pressure_drop, bed_height per frame; record the start-up, i.e.
run with run.settle_s = 0) and finds the earliest time t_s such that, over every window of
length W starting at or after t_s (and ending before the recording does), the drift of the
least-squares line through the pressure drop is below `dp_rel` of its window mean and the drift
of the bed height below `height_m`. The drift over a window is |slope| x W. Requiring every later
window too keeps a lucky quiet window in a still-settling bed from counting.

Usage: stationarity.py RECORDING.h5 [--window-s 0.5] [--dp-rel 0.02] [--height-m 0.5e-3]
                       [--png PLOT.png] [--json OUT.json]
Prints one line with t_s (or says the recording never becomes stationary and exits 1).
"""
import argparse
import json
import os
import sys

import numpy as np


def drift(t, y):
    """|slope| x window length of the least-squares line through (t, y)."""
    tc = t - t.mean()
    slope = float(np.dot(tc, y - y.mean()) / np.dot(tc, tc))
    return abs(slope) * float(t[-1] - t[0])


def window_drifts(t, dp, h, window_s):
    """Per window start (every frame whose window fits): dp drift / window mean dp, height drift."""
    starts, dp_rel, h_abs = [], [], []
    for i in range(len(t)):
        j = np.searchsorted(t, t[i] + window_s * (1 - 1e-9), side="left")
        if j >= len(t):
            break
        sl = slice(i, j + 1)
        starts.append(t[i])
        dp_rel.append(drift(t[sl], dp[sl]) / max(abs(float(dp[sl].mean())), 1e-300))
        h_abs.append(drift(t[sl], h[sl]))
    return np.array(starts), np.array(dp_rel), np.array(h_abs)


def stationary_from(starts, ok):
    """The earliest start from which every later window is ok, or None."""
    if len(ok) == 0 or not ok[-1]:
        return None
    k = len(ok) - 1
    while k > 0 and ok[k - 1]:
        k -= 1
    return float(starts[k])


def find_start(t, dp, h, window_s, dp_rel_max, height_max_m):
    starts, dp_rel, h_abs = window_drifts(t, dp, h, window_s)
    ok = (dp_rel < dp_rel_max) & (h_abs < height_max_m)
    return stationary_from(starts, ok), starts, dp_rel, h_abs


def read_diagnostics(path):
    import h5py
    with h5py.File(path, "r") as f:
        if "diagnostics" not in f:
            sys.exit(f"stationarity.py: {path}: no /diagnostics (a coupled run's recording has them)")
        d = f["diagnostics"]
        for name in ("time", "pressure_drop", "bed_height"):
            if name not in d:
                sys.exit(f"stationarity.py: {path}: no /diagnostics/{name}")
        t, dp, h = d["time"][()], d["pressure_drop"][()], d["bed_height"][()]
    if len(t) < 3 or not np.all(np.diff(t) > 0):
        sys.exit(f"stationarity.py: {path}: /diagnostics/time has {len(t)} frames or is not increasing")
    if not (np.all(np.isfinite(dp)) and np.all(np.isfinite(h))):
        sys.exit(f"stationarity.py: {path}: non-finite pressure drop or bed height")
    return t, dp, h


def plot(path, t, dp, h, starts, dp_rel, h_abs, t_s, a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
    ax[0].plot(t, dp, lw=0.8, label="bed pressure drop")
    ax[0].set_ylabel("pressure drop (Pa)")
    ax[1].plot(t, h * 1e3, lw=0.8, color="C1", label="bed height")
    ax[1].set_ylabel("bed height (mm)")
    ax[1].set_xlabel("t (s)")
    for x in ax:
        if t_s is not None:
            x.axvline(t_s, color="k", ls="--", lw=1, label=f"stationary from {t_s:.3f} s")
        x.legend(loc="upper right", fontsize=8)
    ax[0].set_title(f"windows of {a.window_s} s: dp drift < {100 * a.dp_rel:g} %, height drift < {a.height_m * 1e3:g} mm")
    fig.savefig(path + ".partial.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".partial.png", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("recording")
    ap.add_argument("--window-s", type=float, default=0.5)
    ap.add_argument("--dp-rel", type=float, default=0.02)
    ap.add_argument("--height-m", type=float, default=0.5e-3)
    ap.add_argument("--png")
    ap.add_argument("--json")
    a = ap.parse_args()
    for name in ("window_s", "dp_rel", "height_m"):
        if not getattr(a, name) > 0:
            sys.exit(f"stationarity.py: --{name.replace('_', '-')} {getattr(a, name)}: must be positive")
    t, dp, h = read_diagnostics(a.recording)
    t_s, starts, dp_rel, h_abs = find_start(t, dp, h, a.window_s, a.dp_rel, a.height_m)
    if a.png:
        plot(a.png, t, dp, h, starts, dp_rel, h_abs, t_s, a)
    result = {"recording": a.recording, "window_s": a.window_s, "dp_rel_max": a.dp_rel, "height_max_m": a.height_m,
              "stationary_from_s": t_s, "recorded_until_s": float(t[-1]),
              "last_window_dp_drift_rel": float(dp_rel[-1]) if len(dp_rel) else None,
              "last_window_height_drift_m": float(h_abs[-1]) if len(h_abs) else None}
    if a.json:
        with open(a.json + ".partial", "w") as f:
            json.dump(result, f, indent=1)
        os.replace(a.json + ".partial", a.json)
    if t_s is None:
        print(f"stationarity.py: {a.recording}: not stationary by {t[-1]:.3f} s (last window: dp drift "
              f"{result['last_window_dp_drift_rel']}, height drift {result['last_window_height_drift_m']} m)")
        return 1
    print(f"stationarity.py: {a.recording}: stationary from t = {t_s:.3f} s (windows of {a.window_s} s, "
          f"dp drift < {a.dp_rel:g} of its mean, height drift < {a.height_m:g} m; recorded to {t[-1]:.3f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
