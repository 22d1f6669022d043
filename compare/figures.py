#!/usr/bin/python3
"""Figures for the `compare` stage (called as `compare --figures DIR`).

Draws time-averaged axial velocity maps the way the paper (Boyce et al. 2013, Ind. Eng. Chem. Res.) shows them:

  maps.png        all maps side by side on one symmetric colour scale   (paper Figure 5)
  difference.png  each map minus the reference, comparison region z <= zmax marked   (paper Figure 4c)
  profiles.png    v_z on the axis vs z, and v_z vs x at z = 20 mm and 35 mm   (paper Figure 6)
  table5.png      compare's squared differences (paper Table 5) as bars on a log scale, with
                  --squared-difference-m2-s2 (compare passes its table)

Usage:
  figures.py --out DIR --zmax-m 0.04 --bed-radius-m 0.022 --reference FILE.h5:METHOD
             [--squared-difference-m2-s2 D1,D2,... --pixels N] FILE.h5:METHOD [...]

Reads map files with the project's reader, python/fluidbed_mr (format "fluidbed-mr maps", version 1,
complete = 1). On bad input it exits with status 2 and one line on stderr naming the file/method and
the problem; a figure that cannot be written (a read-only directory) exits 3, and a full disk or
file size limit exits 6, each with one line naming the file. Each PNG is written as NAME.partial
and renamed, so that no figure that looks complete is left half written. Needs only numpy, h5py
and matplotlib (Agg).
"""

import argparse
import errno
import math
import os
import re
import sys
import warnings
from dataclasses import dataclass

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
from matplotlib.ticker import MaxNLocator  # noqa: E402

# The one reader of the stages' files, python/fluidbed_mr (docs/formats.md).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), os.pardir, "python"))
from fluidbed_mr import FormatError, VelocityMap, load_map as read_map  # noqa: E402

FIELD_TOP_M = 0.047          # the paper's field of view along z (Figures 4-5 captions)
PROFILE_HEIGHTS_M = (0.020, 0.035)  # horizontal slices of Figure 6b and 6c
DPI = 150
NAN_GREY = "0.72"
MAP_CMAP = "RdBu_r"
DIFF_CMAP = "PuOr_r"
TABLE_METADATA_KEY = "fluidbed-mr squared_difference_m2_s2"
TITLE_FONT_PT = 10
MIN_TITLE_FONT_PT = 6
MARKERS = ("D", "s", "o", "^", "v", "<", ">", "p", "h", "*", "X", "P")


class FiguresError(Exception):
    """Bad input; the message is the one line printed on stderr, exit_code the exit status."""

    def __init__(self, message, exit_code=2):
        super().__init__(message)
        self.exit_code = exit_code


@dataclass
class ShownMap:
    """A map as a figure shows it: the map (fluidbed_mr.maps.VelocityMap) and its panel label."""

    map: VelocityMap
    label: str = ""

    path = property(lambda self: self.map.path)
    method = property(lambda self: self.map.method)
    grid = property(lambda self: self.map.grid)
    v = property(lambda self: self.map.velocity_z)  # (nz, nx) m/s, NaN where undefined
    spec = property(lambda self: self.map.spec)


# ----------------------------------------------------------------------------------------- input


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, like every other failure
        raise FiguresError(f"arguments: {message}")


def parse_args(argv):
    p = _Parser(description="Velocity-map figures for compare (paper Figures 4c, 5, 6).")
    p.add_argument("--out", required=True, help="directory for the PNG files (created if missing)")
    p.add_argument("--zmax-m", type=float, required=True, help="top of the comparison region, m")
    p.add_argument("--bed-radius-m", type=float, required=True, help="bed radius, m (maps are cropped to it)")
    p.add_argument("--reference", required=True, metavar="FILE.h5:METHOD", help="map the others are compared to")
    p.add_argument("--squared-difference-m2-s2", metavar="D1,D2,...",
                   help="compare's Table 5 values, one per map in their order: draws table5.png")
    p.add_argument("--pixels", type=int, help="the pixel count N of those values (eq 12)")
    p.add_argument("maps", nargs="+", metavar="FILE.h5:METHOD", help="maps to compare with the reference")
    args = p.parse_args(argv)
    args.table = parse_table(args.squared_difference_m2_s2, args.maps)
    for name in ("zmax_m", "bed_radius_m"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0):
            raise FiguresError(f"arguments: --{name.replace('_', '-')} must be positive (got {value})")
    return args


def parse_table(text, maps):
    """The --squared-difference-m2-s2 values, one finite value >= 0 per map, or None."""
    if text is None:
        return None
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise FiguresError(f"arguments: --squared-difference-m2-s2 '{text}' is not a list of numbers") from None
    if len(values) != len(maps) or not all(math.isfinite(v) and v >= 0 for v in values):
        raise FiguresError(f"arguments: --squared-difference-m2-s2 needs {len(maps)} finite values >= 0 "
                           f"(one per map), got '{text}'")
    return values


def split_spec(spec):
    """'FILE.h5:METHOD' -> (FILE.h5, METHOD); the last ':' separates them."""
    path, sep, method = spec.rpartition(":")
    if not sep or not path or not method:
        raise FiguresError(f"{spec}: expected FILE.h5:METHOD")
    return path, method


def load_map(spec):
    path, method = split_spec(spec)
    try:
        return ShownMap(read_map(path, method))
    except FormatError as e:
        raise FiguresError(str(e)) from None


def load_maps(reference_spec, specs):
    """The reference first, then the other maps (a repeat of the reference is dropped); all on one grid."""
    reference = load_map(reference_spec)
    ref_key = (os.path.realpath(reference.path), reference.method)
    others = [load_map(s) for s in specs if (os.path.realpath(split_spec(s)[0]), split_spec(s)[1]) != ref_key]
    if not others:
        raise FiguresError(f"{reference.spec}: no maps besides the reference to compare with it")
    for m in others:
        if not m.grid.same_as(reference.grid):
            raise FiguresError(f"{m.spec}: grids differ ({m.grid.describe()}, origin {m.grid.origin_x_m:g} m, "
                               f"{m.grid.origin_z_m:g} m vs reference {reference.spec}: {reference.grid.describe()}, "
                               f"origin {reference.grid.origin_x_m:g} m, {reference.grid.origin_z_m:g} m)")
    assign_labels([reference] + others)
    return reference, others


def plain_text(text):
    """Text shown as it is: a `$` would start matplotlib mathtext, so it is escaped."""
    return text.replace("$", r"\$")


def labels_for(pairs):
    """Method name; the file stem is added where two of the (path, method) pairs share a method name."""
    counts = {}
    for _, method in pairs:
        counts[method] = counts.get(method, 0) + 1
    stem = lambda path: os.path.splitext(os.path.basename(path))[0]  # noqa: E731
    return [plain_text(f"{method} ({stem(path)})" if counts[method] > 1 else method) for path, method in pairs]


def assign_labels(maps):
    for m, label in zip(maps, labels_for([(m.path, m.method) for m in maps])):
        m.label = label


# ------------------------------------------------------------------------------------- geometry


@dataclass(frozen=True)
class View:
    """The part of the grid that is drawn: |x| <= bed radius, z up to the paper's field of view or the grid top."""

    cols: np.ndarray  # column indices
    rows: np.ndarray  # row indices
    extent_mm: tuple  # (left, right, bottom, top) pixel edges, mm

    def crop(self, v):
        return v[np.ix_(self.rows, self.cols)]


def make_view(grid, bed_radius_m):
    x, z = grid.x_centres_m(), grid.z_centres_m()
    cols = np.flatnonzero(np.abs(x) <= bed_radius_m * (1 + 1e-9))
    rows = np.flatnonzero(z <= min(FIELD_TOP_M, grid.origin_z_m + grid.nz * grid.pixel_z_m) * (1 + 1e-9))
    if cols.size == 0:  # bed narrower than one pixel: keep the axis columns
        cols = axis_columns(grid)
    if rows.size == 0:
        rows = np.arange(1)
    half_x, half_z = 0.5 * grid.pixel_x_m, 0.5 * grid.pixel_z_m
    extent = (1e3 * (x[cols[0]] - half_x), 1e3 * (x[cols[-1]] + half_x),
              1e3 * (z[rows[0]] - half_z), 1e3 * (z[rows[-1]] + half_z))
    return View(cols, rows, extent)


def axis_columns(grid):
    """The two columns whose edges meet at x = 0 (the one centred on it if nx is odd)."""
    centre = grid.nx // 2
    return np.array([centre]) if grid.nx % 2 else np.array([centre - 1, centre])


def nanmean_columns(v, cols):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN rows stay NaN
        return np.nanmean(v[:, cols], axis=1)


def symmetric_limit(arrays):
    """Largest finite |value| over the arrays (1 if there is none), for a colour scale centred on zero."""
    finite = [np.abs(a[np.isfinite(a)]) for a in arrays]
    peak = max((a.max() for a in finite if a.size), default=0.0)
    return float(peak) if peak > 0 else 1.0


def grid_shape(n):
    """(rows, columns) of panels: one row of up to four, else balanced rows (six maps: 2 x 3)."""
    nrows = math.ceil(n / 4)
    return nrows, math.ceil(n / nrows)


def colormap(name):
    cmap = plt.get_cmap(name).copy()
    cmap.set_bad(NAN_GREY)
    return cmap


# -------------------------------------------------------------------------------------- figures


def draw_panels(images, titles, view, cmap, limit, colorbar_label, suptitle):
    """A grid of map panels sharing one symmetric colour scale and one colour bar; returns (fig, axes)."""
    nrows, ncols = grid_shape(len(images))
    panel_w = 2.9 * (view.extent_mm[1] - view.extent_mm[0]) / max(view.extent_mm[3] - view.extent_mm[2], 1e-9)
    fig, axes = plt.subplots(nrows, ncols, squeeze=False, sharex=True, sharey=True, layout="constrained",
                             figsize=(min(max(panel_w, 1.8), 4.0) * ncols + 1.2, 3.3 * nrows + 0.5))
    for ax, image, title in zip(axes.flat, images, titles):
        im = ax.imshow(image, origin="lower", extent=view.extent_mm, cmap=cmap, vmin=-limit, vmax=limit,
                       interpolation="nearest")
        ax.set_title(title, fontsize=TITLE_FONT_PT)
    # Ticks about 0.4 inch apart on an image drawn about 2.6 inches high (shared by all panels).
    axes.flat[0].xaxis.set_major_locator(MaxNLocator(nbins=max(2, min(6, int(panel_w / 2.9 * 2.6 / 0.4)))))
    for ax in axes.flat[len(images):]:
        ax.set_visible(False)
    for ax in axes.flat[max(0, len(images) - ncols):len(images)]:  # the lowest panel of each column
        ax.set_xlabel("x (mm)")
        ax.tick_params(labelbottom=True)
    for ax in axes[:, 0]:
        ax.set_ylabel("z above distributor (mm)")
    bar = fig.colorbar(im, ax=axes, shrink=0.9, aspect=25, pad=0.02)
    bar.set_label(colorbar_label)
    fig.suptitle(suptitle, fontsize=11)
    fit_titles(fig, axes.flat[:len(images)], ncols)
    return fig, axes


def wrap_label(text, width):
    """Each line of text broken into lines of at most `width` characters where it can be: after an
    underscore or at a space (a method name like particle_volume_gaussian breaks at its parts)."""
    lines = []
    for line in text.split("\n"):
        current = ""
        for piece in re.findall(r"[^_\s]+_?|_|\s+", line):
            if current.strip() and len(current) + len(piece.rstrip()) > width:
                lines.append(current.rstrip())
                current = piece.lstrip()
            else:
                current += piece
        lines.append(current.rstrip())
    return "\n".join(lines)


def fit_titles(fig, axes, ncols):
    """Every panel title narrower than its column's share of the figure, so that neighbouring titles
    never meet on a narrow bed: wrapped first, then set smaller (down to MIN_TITLE_FONT_PT)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    column_px = 0.92 * fig.bbox.width / ncols
    for ax in axes:
        title, text = ax.title, ax.title.get_text()
        char_px = 0.6 * TITLE_FONT_PT * fig.dpi / 72
        title.set_text(wrap_label(text, max(8, int(column_px / char_px))))
        size = TITLE_FONT_PT
        while title.get_window_extent(renderer).width > column_px and size > MIN_TITLE_FONT_PT:
            size -= 0.5
            title.set_fontsize(size)


def plot_maps(maps, reference, view, out_dir):
    return save(maps_figure(maps, reference, view), out_dir, "maps.png")


def maps_figure(maps, reference, view):
    """All maps side by side on one shared symmetric colour scale, like the paper's Figure 5."""
    images = [view.crop(m.v) for m in maps]
    titles = [m.label + ("\n(reference)" if m is reference else "") for m in maps]
    fig, _ = draw_panels(images, titles, view, colormap(MAP_CMAP), symmetric_limit(images),
                         "axial velocity $v_z$ (m/s)", "Time-averaged axial particle velocity (grey: undefined)")
    return fig


def plot_differences(reference, others, view, zmax_m, out_dir):
    return save(difference_figure(reference, others, view, zmax_m), out_dir, "difference.png")


def difference_figure(reference, others, view, zmax_m):
    """Each map minus the reference on a symmetric diverging scale, like the paper's Figure 4c,
    with a dashed line at z = zmax bounding the comparison region (Table 5)."""
    images = [view.crop(m.v - reference.v) for m in others]
    titles = [f"{m.label}\n− {reference.label}" for m in others]
    fig, axes = draw_panels(images, titles, view, colormap(DIFF_CMAP), symmetric_limit(images),
                            "velocity difference (m/s)",
                            f"Difference from the reference; compared region below the dashed line "
                            f"(z ≤ {zmax_m * 1e3:g} mm)")
    if zmax_m * 1e3 < view.extent_mm[3]:  # above the field shown, the whole panel is compared
        for ax in axes.flat[:len(images)]:
            ax.axhline(zmax_m * 1e3, color="k", linestyle="--", linewidth=1.2)
    return fig


def line_style(index, is_reference):
    """Reference: black filled circles (the paper's experimental MR); others: open markers in colour."""
    if is_reference:
        return dict(color="k", marker="o", markersize=4.5, linewidth=1.4, markerfacecolor="k")
    colour = plt.get_cmap("tab10")(index % 10)
    return dict(color=colour, marker=MARKERS[index % len(MARKERS)], markersize=4.5, linewidth=1.1,
                markerfacecolor="none", markeredgewidth=1.1)


def legend_label(m, reference):
    return f"{m.label}, reference" if m is reference else m.label


def nearest_row(grid, z_m):
    """Row whose centre is nearest z_m, or None if z_m lies outside the grid."""
    top = grid.origin_z_m + grid.nz * grid.pixel_z_m
    if not (grid.origin_z_m <= z_m <= top):
        return None
    return int(np.argmin(np.abs(grid.z_centres_m() - z_m)))


def plot_axis_profile(ax, maps, reference, view, zmax_m):
    """Figure 6a: v_z on the axis against z: the mean of the two columns meeting at x = 0
    (where one of them is NaN, the other one alone)."""
    z_mm = 1e3 * maps[0].grid.z_centres_m()[view.rows]
    cols = axis_columns(maps[0].grid)
    for i, m in enumerate(maps):
        ax.plot(z_mm, nanmean_columns(m.v, cols)[view.rows], label=legend_label(m, reference),
                **line_style(i, m is reference))
    ax.set_xlim(view.extent_mm[2], view.extent_mm[3])
    if zmax_m * 1e3 < view.extent_mm[3]:
        ax.axvline(zmax_m * 1e3, color="0.4", linestyle="--", linewidth=1)
        ax.annotate("$z_{max}$", (zmax_m * 1e3, 1), xycoords=("data", "axes fraction"), xytext=(3, -3),
                    textcoords="offset points", va="top", color="0.3", fontsize=9)
    ax.set_xlabel("z above distributor (mm)")
    ax.set_title("(a) on the axis, x = 0", fontsize=10, loc="left")


def plot_row_profile(ax, maps, reference, view, z_m, letter):
    """Figure 6b/6c: v_z against x along the row whose centre is nearest z_m."""
    grid = maps[0].grid
    n = nearest_row(grid, z_m)
    if n is None:
        ax.text(0.5, 0.5, f"z = {z_m * 1e3:g} mm is outside the grid", ha="center", va="center",
                transform=ax.transAxes)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"({letter}) z = {z_m * 1e3:g} mm", fontsize=10, loc="left")
        return
    x_mm = 1e3 * grid.x_centres_m()[view.cols]
    for i, m in enumerate(maps):
        ax.plot(x_mm, m.v[n, view.cols], label=legend_label(m, reference), **line_style(i, m is reference))
    ax.set_xlabel("x (mm)")
    ax.set_title(f"({letter}) z = {z_m * 1e3:g} mm (row centre {grid.z_centres_m()[n] * 1e3:.2f} mm)",
                 fontsize=10, loc="left")


def plot_profiles(maps, reference, view, zmax_m, out_dir):
    """Three stacked panels like the paper's Figure 6: on the axis vs z, and across the bed at 20 and 35 mm."""
    fig, axes = plt.subplots(4, 1, figsize=(7.5, 10.5), layout="constrained",
                             gridspec_kw=dict(height_ratios=(1, 1, 1, 0.22)))
    legend_ax, axes = axes[3], axes[:3]
    plot_axis_profile(axes[0], maps, reference, view, zmax_m)
    for ax, z_m, letter in zip(axes[1:], PROFILE_HEIGHTS_M, "bc"):
        plot_row_profile(ax, maps, reference, view, z_m, letter)
    for ax in axes:
        ax.axhline(0, color="0.6", linewidth=0.8)
        ax.set_ylabel("$v_z$ (m/s)")
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    legend_ax.axis("off")
    legend_ax.legend(handles, labels, loc="center", ncols=min(len(labels), 3), fontsize=9, frameon=False)
    fig.suptitle("Time-averaged axial particle velocity profiles", fontsize=11)
    return save(fig, out_dir, "profiles.png")


def table_figure(specs, values, reference_label, zmax_m, pixels):
    """compare's Table 5 as a bar chart on a log scale: the squared velocity difference of each map
    from the reference (eq 11-12). A value of 0 (the reference itself) has no bar; it is written."""
    labels = labels_for([split_spec(s) for s in specs])
    values = np.array(values, dtype=float)
    fig, ax = plt.subplots(figsize=(max(6.8, 0.9 * len(values) + 2.5), 4.8), layout="constrained")
    positions = np.arange(len(values))
    bars = ax.bar(positions, np.where(values > 0, values, np.nan), color="0.35", width=0.6)
    ax.set_yscale("log")
    positive = values[values > 0]
    if positive.size:
        ax.set_ylim(positive.min() / 3, positive.max() * 3)
    ax.set_xlim(-0.6, len(values) - 0.4)
    for x, v in zip(positions, values):
        ax.annotate(f"{v:.3g}", (x, v if v > 0 else 0), xycoords=("data", "data" if v > 0 else "axes fraction"),
                    xytext=(0, 3), textcoords="offset points", ha="center", va="bottom", fontsize=9)
    ax.set_xticks(positions, [wrap_label(label, 16) for label in labels], fontsize=9)
    ax.set_ylabel(r"$\overline{\Delta v^2}$ (m$^2$/s$^2$)")
    n_text = f", N = {pixels} pixels" if pixels is not None else ""
    ax.set_title(f"Squared velocity difference from {reference_label}\n(paper Table 5, eq 11-12): "
                 f"pixels with z ≤ {zmax_m * 1e3:g} mm inside the bed{n_text}", fontsize=10)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    drawn = [b.get_height() if np.isfinite(b.get_height()) else 0.0 for b in bars]
    return fig, drawn


def plot_table(args, reference, out_dir):
    fig, drawn = table_figure(args.maps, args.table, reference.label, args.zmax_m, args.pixels)
    # The drawn bar heights (m^2/s^2) in the PNG's text chunk, so that a test can read them back.
    return save(fig, out_dir, "table5.png", {TABLE_METADATA_KEY: ",".join(repr(v) for v in drawn)})


def save(fig, out_dir, name, metadata=None):
    path = os.path.join(out_dir, name)
    partial = path + ".partial"
    try:
        fig.savefig(partial, format="png", dpi=DPI, metadata=metadata)
        os.replace(partial, path)
    except OSError as e:
        try:
            os.remove(partial)
        except OSError:
            pass
        full = e.errno in (errno.ENOSPC, errno.EFBIG)
        raise FiguresError(f"{path}: cannot write the figure ({e.strerror})", 6 if full else 3) from None
    finally:
        plt.close(fig)
    return path


# ----------------------------------------------------------------------------------------- main


def make_figures(args):
    reference, others = load_maps(args.reference, args.maps)
    maps = [reference] + others
    view = make_view(reference.grid, args.bed_radius_m)
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as e:
        raise FiguresError(f"{args.out}: cannot create the output directory ({e.strerror})", 3) from None
    written = [plot_maps(maps, reference, view, args.out),
               plot_differences(reference, others, view, args.zmax_m, args.out),
               plot_profiles(maps, reference, view, args.zmax_m, args.out)]
    if args.table is not None:
        written.append(plot_table(args, reference, args.out))
    return written


def main(argv=None):
    try:
        written = make_figures(parse_args(sys.argv[1:] if argv is None else argv))
    except FiguresError as e:
        print(f"figures.py: error: {e}", file=sys.stderr)
        return e.exit_code
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
