#!/usr/bin/env python3
"""Frame 1 against the particle average: what sets their difference (docs/results/frame1-question.md).

Recomputes, from recordings and independently of `average`, the top-hat maps of docs/physics.md 12
(eq 1-4: a particle belongs to the voxel holding its centre, top-hat slab |y - y_c| < h) for a set
of variants of the postprocessing (voxel size, slab half-width, frame interval, start-up discard,
pixel set), and for each the Table 5 style squared differences frame1 - particle and
frame2 - particle (eq 11, mean over one pixel set). For the paper's voxel it also measures the
exact decomposition

    v_particle - v_frame1 = cov(n, m) / mean(n)      (over the frames in which the voxel is occupied)

with n the voxel's particle count and m its mean velocity in a frame, and the largest difference
that the measured spreads of n and m allow, |cov(n, m)| <= sd(n) sd(m) (Cauchy-Schwarz): no
correlation of occupancy and velocity can make frame 1 differ from the particle average by more.

Usage:
  frame1_question.py --run REC [REC ...] [--run REC ...] --out DIR [--discard-s S] [--zmax-m 0.040]
                     [--also-discard-s S] [--average MAP.h5]
Each --run names the recordings of one run (the pieces of a resumed run, e.g. recording.partial.h5
and recording.from-checkpoint-n.h5: frames are taken once each, by time). Frames from t >= discard
(default: the scene's run.settle_s) count. With --average, the base variant's maps are checked
against that `average` map file (computed from the same frames) and the largest difference printed.
Writes DIR/frame1_variants.csv, DIR/frame1_summary.json, DIR/frame1_variants.png,
DIR/frame1_decomposition.png.
"""
import argparse
import csv
import json
import os
import sys
import tomllib

import numpy as np


def scene_of(path):
    import h5py
    with h5py.File(path, "r") as f:
        return tomllib.loads(f["scene"].attrs["toml"].decode() if isinstance(f["scene"].attrs["toml"], bytes)
                             else f["scene"].attrs["toml"])


def frames_of(runs, t_min, log):
    """Yields (run index, time, position, velocity) once per frame time and run, in time order."""
    import h5py
    for r, pieces in enumerate(runs):
        seen = set()
        for path in pieces:
            with h5py.File(path, "r") as f:
                if "frames" not in f:
                    log(f"{path}: no frames")
                    continue
                t = f["frames/time"][:]
                rows = int(f["end"].attrs["frames"]) if "end" in f else len(t)
                rows = min(rows, len(t), f["frames/position"].shape[0], f["frames/velocity"].shape[0])
                state = "complete" if int(f.attrs.get("complete", 0)) == 1 else "partial"
                if "continues_run_from_time_s" in f.attrs:
                    state = f"continuation from t = {float(f.attrs['continues_run_from_time_s']):g} s"
                used = 0
                for k in range(rows):
                    tk = round(float(t[k]), 9)
                    if t[k] < t_min - 1e-12 or tk in seen:
                        continue
                    seen.add(tk)
                    used += 1
                    yield r, float(t[k]), f["frames/position"][k], f["frames/velocity"][k]
                log(f"{path}: {state}, {rows} frames, {used} used (t >= {t_min:g} s, not in an earlier piece)")


class Maps:
    """Eq 1-4 accumulators on one voxel grid for one slab: per voxel, over frames."""

    def __init__(self, nx, nz, dx, dz):
        self.nx, self.nz, self.dx, self.dz = nx, nz, dx, dz
        shape = nz * nx
        self.sum_v = np.zeros(shape)      # sum over particle-frames of v_z (eq 4 numerator)
        self.sum_n = np.zeros(shape)      # particle-frames (eq 4 denominator)
        self.sum_m = np.zeros(shape)      # sum over occupied frames of the voxel mean (eq 1-2)
        self.occ = np.zeros(shape)        # occupied frames
        self.sum_nn = np.zeros(shape)     # for the covariance of n and m over occupied frames
        self.sum_mm = np.zeros(shape)
        self.frames = 0

    def add(self, x, z, vz):
        ix = np.floor(x / self.dx + 0.5 * self.nx).astype(np.int64)
        iz = np.floor(z / self.dz).astype(np.int64)
        ok = (ix >= 0) & (ix < self.nx) & (iz >= 0) & (iz < self.nz)
        cell = iz[ok] * self.nx + ix[ok]
        size = self.nz * self.nx
        n = np.bincount(cell, minlength=size).astype(float)
        s = np.bincount(cell, weights=vz[ok], minlength=size)
        o = n > 0
        m = np.zeros(size)
        m[o] = s[o] / n[o]
        self.sum_v += s
        self.sum_n += n
        self.sum_m += m
        self.occ += o
        self.sum_nn += n * n
        self.sum_mm += m * m
        self.frames += 1

    def grid(self, a):
        return a.reshape(self.nz, self.nx)

    def maps(self):
        with np.errstate(invalid="ignore", divide="ignore"):
            particle = np.where(self.sum_n > 0, self.sum_v / self.sum_n, np.nan)
            frame1 = np.where(self.occ > 0, self.sum_m / self.occ, np.nan)
            frame2 = np.where(self.occ > 0, self.sum_m / max(self.frames, 1), np.nan)
        return self.grid(particle), self.grid(frame1), self.grid(frame2)

    def decomposition(self):
        """Per voxel over occupied frames: mean n, sd n, sd m, cov(n, m) / mean n, and the bound."""
        with np.errstate(invalid="ignore", divide="ignore"):
            occ = np.where(self.occ > 0, self.occ, np.nan)
            mean_n = self.sum_n / occ
            mean_m = self.sum_m / occ
            mean_nm = self.sum_v / occ          # sum over frames of n m = sum of v_z
            var_n = np.maximum(self.sum_nn / occ - mean_n ** 2, 0.0)
            var_m = np.maximum(self.sum_mm / occ - mean_m ** 2, 0.0)
            cov = mean_nm - mean_n * mean_m
            return {"mean_n": self.grid(mean_n), "sd_n": self.grid(np.sqrt(var_n)), "sd_m": self.grid(np.sqrt(var_m)),
                    "cov_over_mean_n": self.grid(cov / mean_n),
                    "bound": self.grid(np.sqrt(var_n) * np.sqrt(var_m) / mean_n),
                    "empty_fraction": self.grid(1.0 - self.occ / max(self.frames, 1))}


def pixel_set(acc, bed_radius_m, zmax_m):
    """Pixels inside the bed (|x| < R) with z <= zmax where all three maps of acc are defined."""
    xc = (np.arange(acc.nx) - 0.5 * (acc.nx - 1)) * acc.dx
    zc = (np.arange(acc.nz) + 0.5) * acc.dz
    keep = (np.abs(xc)[None, :] < bed_radius_m) & (zc[:, None] <= zmax_m)
    for a in acc.maps():
        keep &= np.isfinite(a)
    return keep


def bed_dynamics(runs, t_min):
    """From each run's /diagnostics (coupled runs): bed pressure drop and height over t >= t_min, their
    spread, and the dominant frequency of the pressure drop (bubble passage), pieces taken once by time."""
    import h5py
    out = []
    for pieces in runs:
        t_all, dp_all, h_all = {}, {}, {}
        for path in pieces:
            with h5py.File(path, "r") as f:
                if "diagnostics" not in f or "pressure_drop" not in f["diagnostics"]:
                    continue
                d = f["diagnostics"]
                n = min(d["time"].shape[0], d["pressure_drop"].shape[0], d["bed_height"].shape[0])
                for t, dp, h in zip(d["time"][:n], d["pressure_drop"][:n], d["bed_height"][:n]):
                    key = round(float(t), 9)
                    if t >= t_min - 1e-12 and key not in t_all:
                        t_all[key], dp_all[key], h_all[key] = float(t), float(dp), float(h)
        if len(t_all) < 8:
            continue
        keys = sorted(t_all)
        t = np.array([t_all[k] for k in keys])
        dp = np.array([dp_all[k] for k in keys])
        h = np.array([h_all[k] for k in keys])
        spectrum = np.abs(np.fft.rfft(dp - dp.mean())) ** 2
        freq = np.fft.rfftfreq(len(dp), d=float(np.median(np.diff(t))))
        peak = float(freq[1 + int(np.argmax(spectrum[1:]))]) if len(freq) > 2 else float("nan")
        out.append({"frames": len(t), "t_from_s": float(t[0]), "t_to_s": float(t[-1]),
                    "pressure_drop_mean_pa": float(dp.mean()), "pressure_drop_sd_pa": float(dp.std()),
                    "bed_height_mean_m": float(h.mean()), "bed_height_sd_m": float(h.std()),
                    "bed_height_max_m": float(h.max()), "pressure_drop_peak_frequency_hz": peak})
    return out


# The keys' defaults (docs/scenes.md) where a recording's scene has no such table: simulate stores
# the tables it reads, and [slice] is average's and mrsim's.
DEFAULTS = {"map": {"nx": 64, "nz": 64, "pixel_x_m": 0.94e-3, "pixel_z_m": 1.04e-3},
            "slice": {"tophat_halfwidth_m": 2.5e-3, "centre_y_m": 0.0}}


def with_defaults(scene):
    for table, keys in DEFAULTS.items():
        scene[table] = {**keys, **scene.get(table, {})}
    return scene


def variants(scene, discard_s):
    nx, nz = scene["map"]["nx"], scene["map"]["nz"]
    dx, dz = scene["map"]["pixel_x_m"], scene["map"]["pixel_z_m"]
    h = scene["slice"]["tophat_halfwidth_m"]
    base = dict(nx=nx, nz=nz, dx=dx, dz=dz, h=h, stride=1, discard=discard_s)
    out = [("paper: voxel 0.94 x 1.04 mm, h 2.5 mm, 10 ms", base)]
    for s in (0.5, 2.0, 4.0):
        out.append((f"voxel x {s:g}", dict(base, nx=int(round(nx / s)), nz=int(round(nz / s)), dx=dx * s, dz=dz * s)))
    for hh in (0.6e-3, 1.25e-3, 5e-3, 22e-3):
        out.append((f"slab h {hh * 1e3:g} mm", dict(base, h=hh)))
    for st in (2, 4):
        out.append((f"frames every {st * 10} ms", dict(base, stride=st)))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--run", nargs="+", action="append", required=True, metavar="REC")
    p.add_argument("--out", required=True)
    p.add_argument("--discard-s", type=float)
    p.add_argument("--also-discard-s", type=float, help="also a variant counting frames from this time on (another start-up discard)")
    p.add_argument("--zmax-m", type=float, default=0.040)
    p.add_argument("--average", help="an average map file of the same frames, to check the base variant")
    a = p.parse_args(argv)
    for pieces in a.run:
        for path in pieces:
            if not os.path.isfile(path):
                sys.exit(f"frame1_question.py: {path}: no such file")
    scene = with_defaults(scene_of(a.run[0][0]))
    discard = a.discard_s if a.discard_s is not None else float(scene["run"]["settle_s"])
    radius = 0.5 * float(scene["bed"]["diameter_m"])
    yc = float(scene["slice"]["centre_y_m"])
    vs = variants(scene, discard)
    if a.also_discard_s is not None:
        vs.append((f"discard {a.also_discard_s:g} s", dict(vs[0][1], discard=a.also_discard_s)))
    accs = [Maps(v["nx"], v["nz"], v["dx"], v["dz"]) for _, v in vs]
    t_min = min(v["discard"] for _, v in vs)
    log = lambda line: print("frame1_question.py: " + line, file=sys.stderr)
    index = {}
    for r, t, pos, vel in frames_of(a.run, t_min, log):
        k = index.setdefault(r, 0)
        index[r] = k + 1
        y = pos[:, 1] - yc
        for (_, v), acc in zip(vs, accs):
            if t < v["discard"] - 1e-12 or (k % v["stride"]) != 0:
                continue
            sel = np.abs(y) < v["h"]
            acc.add(pos[sel, 0], pos[sel, 2], vel[sel, 2])

    rows = []
    base_keep = pixel_set(accs[0], radius, a.zmax_m)
    for (name, v), acc in zip(vs, accs):
        keep = pixel_set(acc, radius, a.zmax_m)
        particle, frame1, frame2 = acc.maps()
        d1 = float(np.mean((frame1 - particle)[keep] ** 2))
        d2 = float(np.mean((frame2 - particle)[keep] ** 2))
        mean_n = float(acc.sum_n[keep.ravel()].sum() / max(acc.occ[keep.ravel()].sum(), 1))
        empty = float(1.0 - acc.occ[keep.ravel()].sum() / (keep.sum() * max(acc.frames, 1)))
        rows.append(dict(variant=name, frames=acc.frames, pixels=int(keep.sum()), particles_per_occupied_voxel=mean_n,
                         empty_voxel_frames=empty, frame1_minus_particle=d1, frame2_minus_particle=d2))
    # The splash zone and the dense bed of the paper's variant, separately.
    particle, frame1, frame2 = accs[0].maps()
    zc = (np.arange(accs[0].nz) + 0.5) * accs[0].dz
    for lo, hi in ((0.0, 0.020), (0.020, 0.030), (0.030, 0.040)):
        band = base_keep & (zc[:, None] > lo) & (zc[:, None] <= hi)
        if not band.any():
            continue
        rows.append(dict(variant=f"paper, pixels {lo * 1e3:g}-{hi * 1e3:g} mm only", frames=accs[0].frames,
                         pixels=int(band.sum()),
                         particles_per_occupied_voxel=float(accs[0].sum_n[band.ravel()].sum() /
                                                            max(accs[0].occ[band.ravel()].sum(), 1)),
                         empty_voxel_frames=float(1.0 - accs[0].occ[band.ravel()].sum() /
                                                  (band.sum() * max(accs[0].frames, 1))),
                         frame1_minus_particle=float(np.mean((frame1 - particle)[band] ** 2)),
                         frame2_minus_particle=float(np.mean((frame2 - particle)[band] ** 2))))

    dec = accs[0].decomposition()
    exact = particle - frame1
    identity = float(np.nanmax(np.abs((exact - dec["cov_over_mean_n"])[base_keep])))
    summary = {
        "discard_s": discard, "zmax_m": a.zmax_m, "runs": len(a.run), "frames_base": accs[0].frames,
        "pixels_base": int(base_keep.sum()),
        "frame1_minus_particle_base": rows[0]["frame1_minus_particle"],
        "bound_on_frame1_minus_particle": float(np.mean(dec["bound"][base_keep] ** 2)),
        "identity_max_error_m_s": identity,
        "mean_correlation_n_m": float(np.nanmean((dec["cov_over_mean_n"] * dec["mean_n"] /
                                                  (dec["sd_n"] * dec["sd_m"]))[base_keep & (dec["sd_n"] > 0) & (dec["sd_m"] > 0)])),
        "rms_sd_n_over_mean_n": float(np.sqrt(np.mean((dec["sd_n"] / dec["mean_n"])[base_keep] ** 2))),
        "rms_sd_m_m_s": float(np.sqrt(np.mean(dec["sd_m"][base_keep] ** 2))),
        "paper_frame1_minus_particle_implied": 45.9e-3 - 0.31e-3,
    }
    summary["bed_dynamics"] = bed_dynamics(a.run, discard)
    if a.average:
        import h5py
        with h5py.File(a.average, "r") as f:
            diffs = {}
            for name, mine in (("particle_tophat", particle), ("frame1", frame1), ("frame2", frame2)):
                theirs = f[f"maps/{name}/velocity_z"][:]
                both = np.isfinite(theirs) & np.isfinite(mine)
                same_defined = bool(np.array_equal(np.isfinite(theirs), np.isfinite(mine)))
                diffs[name] = {"max_abs_diff_m_s": float(np.max(np.abs(theirs - mine)[both])),
                               "same_pixels_defined": same_defined}
        summary["check_against_average"] = diffs
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "frame1_variants.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "frame1_summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    plot(a.out, rows, accs[0], dec, base_keep, particle, frame1, frame2, summary)
    for r in rows:
        print(f"{r['variant']:44s} frames {r['frames']:4d} pixels {r['pixels']:5d} n/voxel {r['particles_per_occupied_voxel']:6.2f} "
              f"empty {r['empty_voxel_frames']:5.3f}  frame1-particle {r['frame1_minus_particle']:.3e}  "
              f"frame2-particle {r['frame2_minus_particle']:.3e}")
    print(json.dumps(summary, indent=1))


def plot(out, rows, acc, dec, keep, particle, frame1, frame2, summary):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    names = [r["variant"].replace("$", r"\$") for r in rows]
    y = np.arange(len(rows))
    ax.barh(y - 0.2, [max(r["frame1_minus_particle"], 1e-9) for r in rows], 0.4, label="frame 1 - particle")
    ax.barh(y + 0.2, [max(r["frame2_minus_particle"], 1e-9) for r in rows], 0.4, label="frame 2 - particle")
    ax.axvline(summary["paper_frame1_minus_particle_implied"], color="k", ls="--", label="paper, frame 1 (implied)")
    ax.axvline(5.10e-3 - 0.31e-3, color="grey", ls=":", label="paper, frame 2 (implied)")
    ax.set_xscale("log")
    ax.set_yticks(y, names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("mean squared difference over the pixel set [m²/s²]")
    ax.legend(fontsize=7)
    fig.savefig(os.path.join(out, "frame1_variants.png"), dpi=110)
    plt.close(fig)

    fig, axs = plt.subplots(1, 4, figsize=(12, 3.6), constrained_layout=True)
    ext = [-0.5 * acc.nx * acc.dx * 1e3, 0.5 * acc.nx * acc.dx * 1e3, 0, acc.nz * acc.dz * 1e3]
    panels = [("particle (top-hat) [m/s]", particle, "RdBu_r", (-0.2, 0.2)),
              ("frame 1 - particle [m/s]", frame1 - particle, "RdBu_r", (-0.05, 0.05)),
              ("particles per occupied voxel", dec["mean_n"], "viridis", (0, 5)),
              ("bound sd(n) sd(m) / mean(n) [m/s]", dec["bound"], "magma", (0, 0.2))]
    for axp, (title, data, cmap, lim) in zip(axs, panels):
        shown = np.where(keep | ~np.isfinite(data), data, np.nan)
        im = axp.imshow(shown, origin="lower", extent=ext, cmap=cmap, vmin=lim[0], vmax=lim[1], aspect="equal")
        axp.set_title(title, fontsize=8)
        axp.set_xlabel("x [mm]")
        axp.set_ylim(0, 45)
        fig.colorbar(im, ax=axp, shrink=0.7)
    axs[0].set_ylabel("z [mm]")
    fig.savefig(os.path.join(out, "frame1_decomposition.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
