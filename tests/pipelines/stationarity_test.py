#!/usr/bin/env python3
"""Unit test of pipelines/stationarity.py against closed forms.

A bed height relaxing as h(t) = h_inf + A exp(-t / tau), sampled every 10 ms, with a steady
pressure drop: over a window [s, s + W] the slope of the least-squares line lies between the
extremes of h'(t) there, A/tau exp(-(s + W)/tau) and A/tau exp(-s/tau), so the first window start
whose drift is below the tolerance d lies in [tau ln(A W / (tau d)) - W, tau ln(A W / (tau d))]
(within one frame). A bed that never settles is reported as such, a linear drift of the pressure
drop is caught by the relative bound, and the criterion ignores a quiet window followed by more
settling.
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

print("stationarity_test:", "FAIL" if failures else "PASS", f"(exponential: t_s = {t_s}, bracket [{lo:.3f}, {hi:.3f}])")
sys.exit(1 if failures else 0)
