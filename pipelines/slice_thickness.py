#!/usr/bin/python3
"""The slice-thickness study of the paper's section 5.2 (docs/results/slice-thickness.md): helpers of
pipelines/slice-thickness.sh.

  slice_thickness.py scene RECORDING.h5 OUT.toml
      the scene stored in a recording (/scene), for `average --scene`
  slice_thickness.py overlap EARLIER.h5 CONTINUATION.h5
      checks that a continuation (simulate --restart, docs/formats.md "Recordings") holds every frame
      of the stopped run's recording EARLIER: it continues from frame 0, and the frames both hold are
      bit-identical (a restart reproduces the run), so the continuation alone is the member's record
  slice_thickness.py slab THICKNESS_MM
      for a slice thickness: the top-hat halfwidth (m), the Gaussian sigma (m), every digit, and
      the name of its map file, on one line
  slice_thickness.py report --out DIR --thicknesses-mm "2 3 5 7.5 10" --reference-mm 5 --members N
      reads DIR/slice_<T>mm.h5 (all members merged) and DIR/member<k>/slice_<T>mm.h5, writes
      DIR/slice_thickness.png (the profiles of the paper's Figure 6 for each thickness and both slice
      shapes) and DIR/slice_thickness.csv (the largest and the rms profile difference from the
      reference thickness, against the same between member 0 and member 1 at the reference thickness:
      the noise floor), and prints the table.

A slice's thickness T is the paper's: the top-hat keeps |y| < T/2 (eq 3); the Gaussian (eq 5) has
its full width at one tenth of its peak equal to T, sigma = T / (2 sqrt(2 ln 10)) (T = 5 mm gives the
paper's sigma = 1.165 mm, whose weight at 2.5 mm is 1/10 of the centre's).

Bad input: one line on stderr naming the file and the problem, exit status 2.
"""

import argparse
import csv
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, os.pardir, "python"))
sys.path.insert(0, os.path.join(HERE, os.pardir, "compare"))
from fluidbed_mr import FormatError, load_map, open_recording  # noqa: E402

# compare/figures.py (the Figure 6 profile geometry) loads matplotlib: imported by the commands
# that draw or cut profiles only, so that `slab` answers at once.
figures = None


def load_figures():
    global figures
    import figures as module

    figures = module

METHODS = ("particle_tophat", "particle_gaussian")
SHAPE = {"particle_tophat": "top-hat", "particle_gaussian": "Gaussian"}
TENTH_WIDTH_PER_SIGMA = 2.0 * math.sqrt(2.0 * math.log(10.0))


class Failure(Exception):
    """Bad input; the message is the one line printed on stderr."""


def gaussian_sigma_m(thickness_m):
    return thickness_m / TENTH_WIDTH_PER_SIGMA


def write_scene(recording, out_path):
    with open_recording(recording, accept_partial=True) as r:
        toml = r.scene_toml
    with open(out_path, "w") as f:
        f.write(toml)


def check_overlap(earlier_path, continuation_path):
    with open_recording(continuation_path, accept_partial=True) as cont, \
            open_recording(earlier_path, accept_partial=True) as earlier:
        if len(cont) == 0:
            raise Failure(f"{continuation_path}: no frames")
        if cont.first_frame != 0:
            raise Failure(f"{continuation_path}: continues from frame {cont.first_frame}, so frames 0.."
                          f"{cont.first_frame - 1} exist only in {earlier_path}; this pipeline averages one "
                          "recording per member")
        held = {f.index: f for f in earlier}
        same = 0
        for f in cont:
            e = held.get(f.index)
            if e is None:
                continue
            if not (np.array_equal(e.position, f.position) and np.array_equal(e.velocity, f.velocity)):
                raise Failure(f"{continuation_path}: frame {f.index} differs from {earlier_path}'s: not the same run")
            same += 1
        print(f"slice_thickness: {continuation_path} holds all {len(cont)} frames; the {same} frames of "
              f"{earlier_path} are bit-identical to its first {same}")


def map_path(out_dir, thickness_mm, member=None):
    name = f"slice_{thickness_mm:g}mm.h5"
    return os.path.join(out_dir, name) if member is None else os.path.join(out_dir, f"member{member}", name)


def read_velocity(path, method):
    try:
        return load_map(path, method)
    except FormatError as e:
        raise Failure(str(e)) from None


class Profiles:
    """The three profiles of the paper's Figure 6 from one map (NaN where undefined): on the axis
    against z (z <= zmax), and across the bed (|x| <= bed radius) at figures.PROFILE_HEIGHTS_M."""

    def __init__(self, velocity_map, view, zmax_m):
        grid = velocity_map.grid
        v = velocity_map.velocity_z
        z = grid.z_centres_m()
        axis_rows = view.rows[z[view.rows] <= zmax_m * (1 + 1e-9)]
        self.z_mm = 1e3 * z[axis_rows]
        self.axis = figures.nanmean_columns(v, figures.axis_columns(grid))[axis_rows]
        self.x_mm = 1e3 * grid.x_centres_m()[view.cols]
        self.rows = []
        for height_m in figures.PROFILE_HEIGHTS_M:
            n = figures.nearest_row(grid, height_m)
            self.rows.append(None if n is None else v[n, view.cols])

    def values(self):
        return np.concatenate([self.axis] + [r for r in self.rows if r is not None])


def largest_difference(a, b, defined):
    return float(np.max(np.abs(a[defined] - b[defined]))) if defined.any() else math.nan


def rms_difference(a, b, defined):
    return float(np.sqrt(np.mean((a[defined] - b[defined]) ** 2))) if defined.any() else math.nan


def load_profiles(args, view_of):
    """{method: {thickness: Profiles}} for the merged maps and for each member."""
    merged = {m: {} for m in METHODS}
    members = [{m: {} for m in METHODS} for _ in range(args.members)]
    for t in args.thicknesses_mm:
        for m in METHODS:
            vm = read_velocity(map_path(args.out, t), m)
            merged[m][t] = Profiles(vm, view_of(vm), args.zmax_m)
            for k in range(args.members):
                vk = read_velocity(map_path(args.out, t, k), m)
                members[k][m][t] = Profiles(vk, view_of(vk), args.zmax_m)
    return merged, members


def table_rows(args, merged, members):
    """Per method and thickness: the largest profile difference from the reference thickness over the
    profile pixels defined in every map of that method, and the noise floor there: the largest
    difference between member 0's and member 1's profiles at the reference thickness."""
    rows = []
    for m in METHODS:
        stacks = [p.values() for p in merged[m].values()]
        stacks += [mem[m][t].values() for mem in members for t in args.thicknesses_mm]
        defined = np.all(np.isfinite(np.vstack(stacks)), axis=0)
        ref = merged[m][args.reference_mm].values()
        pair = ((members[0][m][args.reference_mm].values(), members[1][m][args.reference_mm].values())
                if args.members >= 2 else None)
        for t in args.thicknesses_mm:
            v = merged[m][t].values()
            rows.append(dict(method=m, thickness_mm=t, gaussian_sigma_mm=1e3 * gaussian_sigma_m(1e-3 * t),
                             tophat_halfwidth_mm=t / 2,
                             max_profile_diff_from_reference_m_s=largest_difference(v, ref, defined),
                             noise_floor_member0_vs_member1_m_s=largest_difference(*pair, defined) if pair else math.nan,
                             rms_profile_diff_from_reference_m_s=rms_difference(v, ref, defined),
                             rms_noise_floor_member0_vs_member1_m_s=rms_difference(*pair, defined) if pair else math.nan,
                             pixels=int(defined.sum())))
    return rows


def plot(args, merged, members, png_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(9, 9), layout="constrained", sharey="row")
    colours = plt.get_cmap("viridis")(np.linspace(0, 0.9, len(args.thicknesses_mm)))
    for col, m in enumerate(METHODS):
        for t, colour in zip(args.thicknesses_mm, colours):
            p = merged[m][t]
            width = 2.0 if t == args.reference_mm else 1.1
            axes[0, col].plot(p.z_mm, p.axis, color=colour, linewidth=width, marker="o", markersize=2.5,
                              label=f"{t:g} mm")
            for row, r in enumerate(p.rows, start=1):
                if r is not None:
                    axes[row, col].plot(p.x_mm, r, color=colour, linewidth=width, marker="o", markersize=2.5)
        if args.members >= 2:  # the two packings at the reference thickness: the noise band
            a, b = members[0][m][args.reference_mm], members[1][m][args.reference_mm]
            axes[0, col].fill_between(a.z_mm, a.axis, b.axis, color="0.6", alpha=0.35, linewidth=0,
                                      label=f"member 0 vs 1, {args.reference_mm:g} mm")
            for row, (ra, rb) in enumerate(zip(a.rows, b.rows), start=1):
                if ra is not None:
                    axes[row, col].fill_between(a.x_mm, ra, rb, color="0.6", alpha=0.35, linewidth=0)
        axes[0, col].set_title(f"{SHAPE[m]} slice: on the axis", fontsize=10)
        axes[0, col].set_xlabel("z above distributor (mm)")
        for row, height_m in enumerate(figures.PROFILE_HEIGHTS_M, start=1):
            axes[row, col].set_title(f"{SHAPE[m]} slice: across the bed at z = {1e3 * height_m:g} mm", fontsize=10)
            axes[row, col].set_xlabel("x (mm)")
    for ax in axes.flat:
        ax.axhline(0, color="0.6", linewidth=0.8)
        ax.grid(True, alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("$v_z$ (m/s)")
    axes[0, 0].legend(fontsize=8, title="slice thickness", title_fontsize=8)
    fig.suptitle("Time-averaged axial particle velocity against slice thickness (paper section 5.2)", fontsize=11)
    fig.savefig(png_path, dpi=85)
    plt.close(fig)


def report(args):
    load_figures()
    if args.reference_mm not in args.thicknesses_mm:
        raise Failure(f"--reference-mm {args.reference_mm:g} is not one of --thicknesses-mm")
    view_of = lambda vm: figures.make_view(vm.grid, args.bed_radius_m)  # noqa: E731
    merged, members = load_profiles(args, view_of)
    rows = table_rows(args, merged, members)
    csv_path = os.path.join(args.out, "slice_thickness.csv")
    with open(csv_path + ".partial", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(csv_path + ".partial", csv_path)
    png_path = os.path.join(args.out, "slice_thickness.png")
    plot(args, merged, members, png_path + ".partial.png")
    os.replace(png_path + ".partial.png", png_path)
    print(f"{'method':18s} {'T_mm':>5s} {'sigma_mm':>8s} {'max|dv|_m_s':>12s} {'max_floor':>10s} "
          f"{'rms_dv_m_s':>10s} {'rms_floor':>10s} {'pixels':>6s}")
    for r in rows:
        print(f"{r['method']:18s} {r['thickness_mm']:5g} {r['gaussian_sigma_mm']:8.4f} "
              f"{r['max_profile_diff_from_reference_m_s']:12.4g} {r['noise_floor_member0_vs_member1_m_s']:10.4g} "
              f"{r['rms_profile_diff_from_reference_m_s']:10.4g} {r['rms_noise_floor_member0_vs_member1_m_s']:10.4g} "
              f"{r['pixels']:6d}")
    print(f"slice_thickness: wrote {csv_path} and {png_path}")


def numbers(text):
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a list of numbers") from None
    if not values or any(not (v > 0) for v in values):
        raise argparse.ArgumentTypeError(f"'{text}': thicknesses must be positive")
    return values


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("scene")
    s.add_argument("recording")
    s.add_argument("out")
    o = sub.add_parser("overlap")
    o.add_argument("earlier")
    o.add_argument("continuation")
    g = sub.add_parser("slab")
    g.add_argument("thickness_mm", type=float)
    r = sub.add_parser("report")
    r.add_argument("--out", required=True)
    r.add_argument("--thicknesses-mm", type=numbers, required=True)
    r.add_argument("--reference-mm", type=float, required=True)
    r.add_argument("--members", type=int, required=True)
    r.add_argument("--zmax-m", type=float, default=0.04)
    r.add_argument("--bed-radius-m", type=float, default=0.022)
    args = parser.parse_args(argv)
    try:
        if args.command == "scene":
            write_scene(args.recording, args.out)
        elif args.command == "overlap":
            check_overlap(args.earlier, args.continuation)
        elif args.command == "slab":
            t_m = 1e-3 * args.thickness_mm
            print(repr(t_m / 2), repr(gaussian_sigma_m(t_m)), os.path.basename(map_path("", args.thickness_mm)))
        else:
            report(args)
    except (Failure, FormatError, OSError) as e:
        print(f"slice_thickness: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
