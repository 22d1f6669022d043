#!/usr/bin/env python3
"""Unit test of pipelines/stationarity.py against closed forms.

A bed height relaxing as h(t) = h_inf + A exp(-t / tau), sampled every 10 ms, with a steady
pressure drop: over a window [s, s + W] the slope of the least-squares line lies between the
extremes of h'(t) there, A/tau exp(-(s + W)/tau) and A/tau exp(-s/tau), so the first window start
whose drift is below the tolerance d lies in [tau ln(A W / (tau d)) - W, tau ln(A W / (tau d))]
(within one frame). A bed that never settles is reported as such, a linear drift of the pressure
drop is caught by the relative bound, and the criterion ignores a quiet window followed by more
settling.

MSER-b (the default criterion): a transient of k frames followed by a steady value with
alternating noise has batch means that vary by e/b alone after the transient, so MSER(d) ~
(e/b)^2 / (n - d) grows with d from d = k/b on and the transient makes every smaller d larger:
the minimum lies exactly at d = k/b. A ramp that never levels off has its minimum at the n/2
limit and is reported as not resolved. Frames before the first step (steps_per_second = 0) are
left out.
"""
import importlib.util
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("stationarity", os.path.join(here, "..", "..", "pipelines", "stationarity.py"))
st = importlib.util.module_from_spec(spec)
spec.loader.exec_module(st)

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


t = np.arange(0, 3.0 + 1e-9, 0.01)
dp = np.full_like(t, 150.0)
A, tau, W, d = 10e-3, 0.3, 0.5, 0.5e-3
h = 0.03 + A * np.exp(-t / tau)
t_s, *_ = st.find_start(t, dp, h, W, 0.02, d)
hi = tau * np.log(A * W / (tau * d))
lo = hi - W
check(t_s is not None and lo - 0.01 <= t_s <= hi + 0.01, f"exponential relaxation: t_s = {t_s}, expected in [{lo:.3f}, {hi:.3f}]")

# Never settles within the recording: a slower relaxation.
t_never, *_ = st.find_start(t, dp, 0.03 + A * np.exp(-t / 3.0), W, 0.02, d)
check(t_never is None, f"tau = 3 s never settles by 3 s, got t_s = {t_never}")

# A pressure drop drifting linearly by 1 %/0.5 s passes a 2 % bound and fails a 0.5 % one.
dp_drift = 150.0 * (1 + 0.02 * t)
t_pass, *_ = st.find_start(t, dp_drift, np.full_like(t, 0.03), W, 0.02, d)
t_fail, *_ = st.find_start(t, dp_drift, np.full_like(t, 0.03), W, 0.005, d)
check(t_pass == 0.0, f"1 % drift under a 2 % bound: stationary from 0, got {t_pass}")
check(t_fail is None, f"1 % drift under a 0.5 % bound: never stationary, got {t_fail}")

# A quiet first second, then a 5 mm slump over 0.2 s, then quiet: stationary only once the slump has begun.
h_step = np.where(t < 1.0, 0.035, np.where(t < 1.2, 0.035 - 0.025 * (t - 1.0), 0.030))
t_step, *_ = st.find_start(t, dp, h_step, W, 0.02, d)
# Every window holding the whole slump drifts by far more than 0.5 mm, so t_s is past its start.
check(t_step is not None and 1.0 < t_step <= 1.2, f"quiet window before a slump must not count: t_s = {t_step}")

# Drift of a straight line is exact.
check(abs(st.drift(t[:51], 2.0 * t[:51]) - 1.0) < 1e-12, "drift of y = 2 t over 0.5 s must be 1")

# MSER-5: 40 frames of start-up slug (a hump), then 150 Pa with +-5 Pa alternating noise.
t_m = np.arange(300) * 0.01
y = 150.0 + 5.0 * (-1.0) ** np.arange(300)
y[:40] += 60.0 * np.sin(np.pi * np.arange(40) / 40)
t_mser, resolved, curve = st.mser_start(t_m, y, 5)
check(resolved and abs(t_mser - t_m[40]) < 1e-12, f"MSER-5 of a 40-frame transient: t_s = {t_mser} (resolved {resolved}), expected {t_m[40]}")
check(len(curve) == 300 // 5 // 2 + 1, f"MSER curve over d = 0..n/2: {len(curve)} values")
# Steady after d*: MSER(d) of batch means B +- 1 alternating is sum of squares / (n - d)^2, by hand.
means = 150.0 + (-1.0) ** np.arange(60)
hand = [np.sum((means[d:] - means[d:].mean()) ** 2) / (60 - d) ** 2 for d in range(31)]
check(np.allclose(st.mser_curve(np.repeat(means, 5), 5), hand, rtol=1e-12, atol=0), "MSER(d) equals its definition")
# A ramp never levels off: the minimum sits at the n/2 limit, not resolved.
_, resolved_ramp, _ = st.mser_start(t_m, 100.0 + 50.0 * t_m, 5)
check(not resolved_ramp, "a ramp must not be reported stationary by MSER")

# Reading: the frame before the first step (steps_per_second = 0) and a NaN frame are left out.
import tempfile
import h5py
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "rec.h5")
    with h5py.File(path, "w") as f:
        g = f.create_group("diagnostics")
        g["time"] = t_m
        dp_file = y.copy()
        dp_file[5] = np.nan
        g["pressure_drop"] = dp_file
        g["bed_height"] = np.full(300, 0.03)
        g["steps_per_second"] = np.where(np.arange(300) == 0, 0.0, 400.0)
    t_read, dp_read, _, left_out = st.read_diagnostics(path)
    check(left_out == 2 and len(t_read) == 298 and t_read[0] == t_m[1], f"left out {left_out} frames, kept {len(t_read)}")

print("stationarity_test:", "FAIL" if failures else "PASS", f"(exponential: t_s = {t_s}, bracket [{lo:.3f}, {hi:.3f}])")
sys.exit(1 if failures else 0)
