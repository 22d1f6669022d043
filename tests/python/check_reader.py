#!/usr/bin/python3
"""The fluidbed_mr reader (python/fluidbed_mr) returns what the stages wrote.

Usage: PYTHONPATH=python check_reader.py WORK_DIR      exit status 0 on pass

WORK_DIR holds the files of outputs_lib.sh. Every value the reader gives is compared with what
h5py reads directly; the kinematic scenes are checked against their closed forms (plug: every
velocity is (0, 0, V) and z advances by V dt, periodic on the bed height; rest: nothing moves;
the particle-based maps of the plug are V where defined); partial recordings are refused unless
accepted.
"""

import os
import shutil
import sys

import h5py
import numpy as np

import fluidbed_mr
from fluidbed_mr import FormatError, open_maps, open_mrsim, open_recording

PLUG_V_M_S = 0.1        # tests/mrsim/scenes/kinematic_plug.toml motion.velocity_m_s
PLUG_BED_HEIGHT_M = 0.03  # its motion.bed_height_m
FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def raises(call, needle):
    try:
        call()
    except FormatError as e:
        return needle in str(e)
    return False


def check_recording_values(path):
    with h5py.File(path, "r") as f, open_recording(path) as rec:
        position, velocity = f["frames/position"][()], f["frames/velocity"][()]
        check(len(rec) == f["frames/time"].shape[0] > 2, f"{path}: {len(rec)} frames")
        check(np.array_equal(rec.time_s, f["frames/time"][()]), "time_s = /frames/time")
        check(np.array_equal(rec.radius, f["particles/radius"][()]), "radius = /particles/radius")
        frames = list(rec)
        check(all(np.array_equal(fr.position, position[k]) and np.array_equal(fr.velocity, velocity[k])
                  and fr.time_s == rec.time_s[k] and fr.index == k for k, fr in enumerate(frames)),
              "every frame's position and velocity = the rows of /frames/*")
        check(rec.scene_toml == f["scene"].attrs["toml"].decode(),
              "scene_toml = /scene toml")
        return frames


def check_plug(path):
    frames = check_recording_values(path)
    v = np.stack([fr.velocity for fr in frames])
    check(np.all(v[..., :2] == 0) and np.all(v[..., 2] == PLUG_V_M_S), f"plug: every velocity is (0, 0, {PLUG_V_M_S})")
    p = np.stack([fr.position for fr in frames])
    t = np.array([fr.time_s for fr in frames])
    check(np.all(p[..., :2] == p[:1, :, :2]), "plug: x and y never change")
    dz = np.mod(p[1:, :, 2] - p[:-1, :, 2], PLUG_BED_HEIGHT_M)
    expected = np.mod(PLUG_V_M_S * np.diff(t), PLUG_BED_HEIGHT_M)[:, None]
    err = np.abs(dz - expected).max()
    check(err < 1e-12, f"plug: z advances by V dt, periodic on the bed height (max error {err:.2e} m)")


def check_rest(path):
    frames = check_recording_values(path)
    check(all(np.all(fr.velocity == 0) for fr in frames), "rest: every velocity is 0")
    check(all(np.array_equal(fr.position, frames[0].position) for fr in frames), "rest: no particle moves")
    with open_recording(path) as rec:
        check(rec.diagnostics == {}, "rest (kinematic): no diagnostics")


def check_partial(work, path):
    cut, cont = os.path.join(work, "cut.h5"), os.path.join(work, "continued.h5")
    shutil.copy(path, cut)
    shutil.copy(path, cont)
    with h5py.File(cut, "r+") as f:
        f.attrs["complete"] = np.int64(0)
    with h5py.File(cont, "r+") as f:
        f.attrs["continues_run_from_frame"] = np.int64(7)
        f.attrs["continues_run_from_mr_sample"] = np.int64(0)
        f.attrs["continues_run_from_time_s"] = 0.07
        f.attrs["continues_run_from_checkpoint"] = np.bytes_(b"c.h5")
    check(raises(lambda: open_recording(cut), "incomplete recording"), "an incomplete recording is refused")
    check(raises(lambda: open_recording(cont), "continues a resumed run"), "a continuation is refused")
    with open_recording(cut, accept_partial=True) as rec:
        check(len(rec) > 0 and "incomplete" in rec.partial_reason, f"accepted, it holds {len(rec)} frames")
    with open_recording(cont, accept_partial=True) as rec:
        check(rec.frame(0).index == 7, "a continuation's frame 0 is stream frame continues_run_from_frame")
    check(raises(lambda: open_recording(os.path.join(work, "maps.h5")), "not a fluidbed-mr snapshot recording"),
          "a map file is not a recording")


def check_maps(path):
    with h5py.File(path, "r") as f, open_maps(path) as maps:
        check(maps.methods == sorted(f["maps"]), f"{path}: methods {maps.methods}")
        for m in maps:
            g = f["maps"][m.method]
            same = all(np.array_equal(getattr(m, k), g[k][()], equal_nan=True) for k in ("velocity_z", "weight"))
            if "weighted_sum" in g:
                same = same and np.array_equal(m.weighted_sum, g["weighted_sum"][()], equal_nan=True)
            check(same, f"{m.method}: velocity_z, weight (weighted_sum) = the datasets")
            check(np.array_equal(m.x_m, g["x"][()]) and np.array_equal(m.z_m, g["z"][()]),
                  f"{m.method}: x_m, z_m = the dimension scales /maps/{m.method}/x, z")
            check(np.array_equal(m.defined, np.isfinite(g["velocity_z"][()])) and m.defined.any(),
                  f"{m.method}: defined = finite velocity ({int(m.defined.sum())} pixels)")
            check(m.attrs.get("weight_units") == g.attrs["weight_units"].decode(), f"{m.method}: attrs decoded")
            if m.method.startswith("particle_"):
                err = np.abs(m.velocity_z[m.defined] - PLUG_V_M_S).max()
                check(err < 1e-12, f"{m.method}: plug map = {PLUG_V_M_S} m/s where defined (max error {err:.1e})")
    check(raises(lambda: open_maps(path + ".absent"), "no such file"), "a missing map file: FormatError")


def check_mrsim(path):
    with h5py.File(path, "r") as f, open_mrsim(path) as mr:
        k = f["mr/kspace_re"][()] + 1j * f["mr/kspace_im"][()]
        check(np.array_equal(mr.kspace, k), f"{path}: kspace = kspace_re + i kspace_im {k.shape}")
        check(np.array_equal(mr.map.velocity_z, f["maps/mr_type/velocity_z"][()], equal_nan=True), "mr_type map")
        check(np.array_equal(mr.image("magnitude"), f["mr/magnitude"][()]), "magnitude image")
        check(np.array_equal(mr.line_visits, f["mr/line_visits"][()]), "line_visits")
        check(mr.attrs["echo_time_s"] == f["mr"].attrs["echo_time_s"] and isinstance(mr.attrs["phase_order"], str),
              "attrs: the sequence, strings decoded")


def check_diagnostics(path):
    with h5py.File(path, "r") as f, open_recording(path) as rec:
        d = rec.diagnostics
        check(sorted(d) == sorted(f["diagnostics"]) and all(np.array_equal(d[k], f["diagnostics"][k][()],
                                                                          equal_nan=True) for k in d),
              f"{path}: diagnostics = /diagnostics ({len(d)} columns)")
        check(rec.diagnostic_units["pressure_drop"] == "Pa", "diagnostic_units: pressure_drop in Pa")


def main():
    work = sys.argv[1]
    check(fluidbed_mr.open_recording is open_recording, "import fluidbed_mr")
    check_plug(os.path.join(work, "recording.h5"))
    check_rest(os.path.join(work, "rest.h5"))
    check_partial(work, os.path.join(work, "recording.h5"))
    check_maps(os.path.join(work, "maps.h5"))
    check_mrsim(os.path.join(work, "mrsim.h5"))
    check_diagnostics(os.path.join(work, "coupled.h5"))
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} checks failed")
    print("PASS check_reader")


if __name__ == "__main__":
    main()
