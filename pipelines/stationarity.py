#!/usr/bin/env python3
"""When is a bed stationary? The start-up discard of a study chosen by a measured criterion
(docs/study.md, "Start-up discard").

Reads a recording's /diagnostics (pressure_drop, bed_height per frame; record the start-up, i.e.
run with run.settle_s = 0). A frame taken before any step of its run (the start, or a restart:
steps_per_second = 0 there) holds no measured pressure drop, and frames with non-finite values
are not measurements either: both are left out and counted.

Two criteria:
- `mser` (the default, which decides): the MSER-b rule of simulation output analysis (White 1997;
  Hoad, Robinson and Davies 2010). The series is cut into batches of b frames with means Y_j,
  j = 1..n; for each truncation d in 0..n/2 the squared standard error of the mean of what is
  left, MSER(d) = sum_{j>d} (Y_j - mean_{j>d} Y)^2 / (n - d)^2, and the warm-up ends at the d that
  minimises it. No threshold is chosen by hand. A minimum at the n/2 limit means the recording is
  too short to tell. Each signal (pressure drop, bed height) gets its own t_s; the bed's is the
  later.
- `drift`: the earliest t_s such that over every window of length W starting at or after t_s the
  drift (|slope| x W of the least-squares line) of the pressure drop is below `dp_rel` of its
  window mean and that of the bed height below `height_m`. It is reported beside MSER: in a
  bubbling bed the bubbles themselves drift a 0.5 s window by a few percent and millimetres, so
  fixed thresholds there measure the bubbles rather than the start-up.

Usage: stationarity.py RECORDING.h5 [--criterion mser|drift] [--mser-batch 5]
                       [--window-s 0.5] [--dp-rel 0.02] [--height-m 0.5e-3]
                       [--png PLOT.png] [--json OUT.json]
Prints one line with t_s (or says the recording does not show stationarity and exits 1).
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


def mser_curve(y, batch):
    """MSER(d) for d = 0..n/2 over the batch means of y (batches of `batch` samples; a last,
    incomplete batch is dropped)."""
    n = len(y) // batch
    if n < 4:
        return np.array([])
    means = np.asarray(y[: n * batch], dtype=float).reshape(n, batch).mean(axis=1)
    out = []
    for d in range(n // 2 + 1):
        rest = means[d:]
        out.append(float(np.sum((rest - rest.mean()) ** 2)) / (n - d) ** 2)
    return np.array(out)


def mser_start(t, y, batch):
    """(t_s, resolved, curve): the time of the first frame after the MSER-optimal truncation; not
    resolved when the minimum lies at the n/2 limit (the recording is too short to tell)."""
    curve = mser_curve(y, batch)
    if len(curve) == 0:
        return None, False, curve
    d = int(np.argmin(curve))
    return float(t[d * batch]), d < len(curve) - 1, curve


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
        stepped = d["steps_per_second"][()] > 0 if "steps_per_second" in d else np.ones(len(t), bool)
    if len(t) < 3 or not np.all(np.diff(t) > 0):
        sys.exit(f"stationarity.py: {path}: /diagnostics/time has {len(t)} frames or is not increasing")
    finite = np.isfinite(dp) & np.isfinite(h) & stepped
    if np.count_nonzero(finite) < 3:
        sys.exit(f"stationarity.py: {path}: fewer than 3 frames with a finite pressure drop and bed height")
    return t[finite], dp[finite], h[finite], int(np.count_nonzero(~finite))


def plot(path, t, dp, h, curves, t_s, a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    ax[0].plot(t, dp, lw=0.8, label="bed pressure drop")
    ax[0].set_ylabel("pressure drop (Pa)")
    ax[1].plot(t, h * 1e3, lw=0.8, color="C1", label="bed height")
    ax[1].set_ylabel("bed height (mm)")
    ax[2].set_xlabel("t (s)")
    for name, curve in curves.items():
        if len(curve):
            ax[2].plot(t[np.arange(len(curve)) * a.mser_batch], curve / curve.max(), marker=".", label=f"MSER-{a.mser_batch}: {name}")
    ax[2].set_ylabel("MSER(d) / max")
    for x in ax:
        if t_s is not None:
            x.axvline(t_s, color="k", ls="--", lw=1, label=f"stationary from {t_s:.3f} s ({a.criterion})")
        x.legend(loc="upper right", fontsize=8)
    if a.criterion == "mser":
        ax[0].set_title(f"MSER-{a.mser_batch} truncation of the pressure drop and the bed height")
    else:
        ax[0].set_title(f"windows of {a.window_s} s: dp drift < {100 * a.dp_rel:g} %, height drift < {a.height_m * 1e3:g} mm")
    fig.savefig(path + ".partial.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".partial.png", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("recording")
    ap.add_argument("--criterion", choices=("mser", "drift"), default="mser")
    ap.add_argument("--mser-batch", type=int, default=5)
    ap.add_argument("--window-s", type=float, default=0.5)
    ap.add_argument("--dp-rel", type=float, default=0.02)
    ap.add_argument("--height-m", type=float, default=0.5e-3)
    ap.add_argument("--png")
    ap.add_argument("--json")
    a = ap.parse_args()
    for name in ("mser_batch", "window_s", "dp_rel", "height_m"):
        if not getattr(a, name) > 0:
            sys.exit(f"stationarity.py: --{name.replace('_', '-')} {getattr(a, name)}: must be positive")
    t, dp, h, left_out = read_diagnostics(a.recording)
    drift_t_s, starts, dp_rel, h_abs = find_start(t, dp, h, a.window_s, a.dp_rel, a.height_m)
    mser = {}
    for name, y in (("pressure_drop", dp), ("bed_height", h)):
        t_m, resolved, curve = mser_start(t, y, a.mser_batch)
        mser[name] = {"stationary_from_s": t_m, "resolved": resolved, "curve": curve}
    if a.criterion == "mser":
        resolved = all(m["resolved"] for m in mser.values())
        t_s = max(m["stationary_from_s"] for m in mser.values()) if resolved else None
    else:
        t_s = drift_t_s
    if a.png:
        plot(a.png, t, dp, h, {k: v["curve"] for k, v in mser.items()}, t_s, a)
    result = {"recording": a.recording, "criterion": a.criterion, "stationary_from_s": t_s,
              "recorded_until_s": float(t[-1]), "frames_left_out": left_out,
              "mser_batch_frames": a.mser_batch,
              "mser": {k: {"stationary_from_s": v["stationary_from_s"], "resolved": v["resolved"]} for k, v in mser.items()},
              "window_s": a.window_s, "dp_rel_max": a.dp_rel, "height_max_m": a.height_m,
              "drift_stationary_from_s": drift_t_s,
              "drift_windows": [{"start_s": float(s0), "dp_drift_rel": float(r), "height_drift_m": float(hh)}
                                for s0, r, hh in zip(starts, dp_rel, h_abs)]}
    if a.json:
        with open(a.json + ".partial", "w") as f:
            json.dump(result, f, indent=1)
        os.replace(a.json + ".partial", a.json)
    parts = ", ".join(f"{k} {v['stationary_from_s']:.3f} s" + ("" if v["resolved"] else " (at the n/2 limit: not resolved)")
                      for k, v in mser.items())
    print(f"stationarity.py: MSER-{a.mser_batch}: {parts}; drift windows of {a.window_s} s "
          f"(dp < {a.dp_rel:g}, height < {a.height_m:g} m): "
          + (f"{drift_t_s:.3f} s" if drift_t_s is not None else "never") + f"; {left_out} frames left out (before the first step, or not finite)")
    if t_s is None:
        print(f"stationarity.py: {a.recording}: not shown stationary by {t[-1]:.3f} s ({a.criterion})")
        return 1
    print(f"stationarity.py: {a.recording}: stationary from t = {t_s:.3f} s ({a.criterion}; recorded to {t[-1]:.3f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
