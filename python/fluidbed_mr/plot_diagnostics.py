"""A coupled run's gas diagnostics against time, from a recording's /diagnostics
(docs/formats.md, "Recordings"): pressure drop, bed height and the voidage range.

    /usr/bin/python3 -m fluidbed_mr.plot_diagnostics RECORDING.h5 --png OUT.png [--accept-partial]

One panel per quantity the recording holds: pressure_drop (Pa, with the bed's weight per area
W / A as a dashed line where the recording has weight), bed_height (mm), and voidage_min,
voidage_mean and voidage_max (a band and its mean). A recording without any of them (a
kinematic or DEM-only run) is refused with one line.
"""

import argparse
import math
import os
import sys

import numpy as np

from fluidbed_mr._h5 import FormatError
from fluidbed_mr.recording import Recording

VOIDAGE = ("voidage_min", "voidage_mean", "voidage_max")
DPI = 150


def bed_area_m2(scene_toml):
    """The tube's cross-section from the scene's bed.diameter_m, or None."""
    import tomllib

    try:
        diameter = tomllib.loads(scene_toml)["bed"]["diameter_m"]
    except (tomllib.TOMLDecodeError, KeyError, TypeError):
        return None
    return math.pi * diameter**2 / 4


def panels_of(d):
    panels = []
    if "pressure_drop" in d:
        panels.append("pressure_drop")
    if "bed_height" in d:
        panels.append("bed_height")
    if all(k in d for k in VOIDAGE):
        panels.append("voidage")
    return panels


def draw(d, panels, area_m2, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = d["time"]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False, layout="constrained",
                             figsize=(7.5, 2.4 * len(panels) + 0.6))
    axes = axes[:, 0]
    for ax, panel in zip(axes, panels):
        if panel == "pressure_drop":
            ax.plot(t, d["pressure_drop"], color="C0", linewidth=1.2, label="pressure drop")
            if "weight" in d and area_m2:
                ax.axhline(np.nanmean(d["weight"]) / area_m2, color="0.3", linestyle="--", linewidth=1,
                           label="bed weight / area")
            ax.set_ylabel("pressure drop (Pa)")
            ax.legend(fontsize=8, loc="best")
        elif panel == "bed_height":
            ax.plot(t, 1e3 * d["bed_height"], color="C1", linewidth=1.2)
            ax.set_ylabel("bed height (mm)")
        else:
            ax.fill_between(t, d["voidage_min"], d["voidage_max"], color="C2", alpha=0.3, label="min to max over cells")
            ax.plot(t, d["voidage_mean"], color="C2", linewidth=1.2, label="mean over cells")
            ax.set_ylabel("voidage (1)")
            ax.legend(fontsize=8, loc="best")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title, fontsize=10)
    return fig


def plot(recording_path, png_path, accept_partial=False):
    with Recording(recording_path, accept_partial) as rec:
        d, scene = rec.diagnostics, rec.scene_toml
    panels = panels_of(d)
    if not panels or "time" not in d:
        raise FormatError(f"{recording_path}: no gas diagnostics (pressure_drop, bed_height, voidage_*) in "
                          "/diagnostics: a coupled run records them")
    fig = draw(d, panels, bed_area_m2(scene or ""), f"Gas diagnostics of {os.path.basename(recording_path)}")
    partial = png_path + ".partial"
    try:
        fig.savefig(partial, dpi=DPI, format="png")
        os.replace(partial, png_path)
    except OSError as e:
        if os.path.exists(partial):
            os.remove(partial)
        raise FormatError(f"{png_path}: cannot write the plot ({e.strerror})") from None
    return png_path


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m fluidbed_mr.plot_diagnostics", description=__doc__.split("\n\n")[0])
    p.add_argument("recording", help="a recording of a coupled run, simulate --record FILE.h5")
    p.add_argument("--png", required=True, help="the plot to write")
    p.add_argument("--accept-partial", action="store_true", help="also a recording cut short or a continuation")
    args = p.parse_args(argv)
    try:
        print(plot(args.recording, args.png, args.accept_partial))
    except FormatError as e:
        print(f"fluidbed_mr.plot_diagnostics: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
