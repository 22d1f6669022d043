#!/usr/bin/python3
"""Test of compare/figures.py (paper Figures 4c, 5 and 6 made from map files).

Usage: figures_test.py BUILD_DIR SOURCE_DIR      exit status 0 on pass

Builds small synthetic map files with h5py (a gulf-stream map V(1 - 2 r^2/R^2) and a plug-flow map,
both with NaN pixels), runs figures.py on them and checks the three PNGs and the Table 5 bar chart
(its drawn bar heights, stored in the PNG, are the values given); then checks that bad input
(missing file, missing map, incomplete file, different grids) fails with one line on stderr; and
that on a narrow bed (4 pixels across, long labels) no two panel titles meet.
Set FIGURES_TEST_KEEP=DIR to keep the files it makes in DIR.
"""

import importlib.util
import itertools
import os
import subprocess
import sys
import tempfile

import numpy as np
import h5py

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402

PYTHON = "/usr/bin/python3"
BED_RADIUS_M = 0.022
ZMAX_M = 0.040
V_UP_M_S = 0.15
FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def centres(nx, nz, px, pz):
    x = (np.arange(nx) - 0.5 * (nx - 1)) * px
    z = (np.arange(nz) + 0.5) * pz
    return np.meshgrid(x, z)  # (nz, nx) each


def gulf_stream(x, z, scale=1.0):
    """Up the middle, down at the wall: V (1 - 2 r^2/R^2); NaN outside the bed and above a domed surface."""
    v = scale * V_UP_M_S * (1 - 2 * x**2 / BED_RADIUS_M**2) * np.clip(1.2 - z / 0.045, 0, 1)
    v[np.abs(x) > BED_RADIUS_M] = np.nan
    v[z > 0.042 + 0.004 * (1 - (x / BED_RADIUS_M) ** 2)] = np.nan
    return v


def plug_flow(x, z):
    v = np.full(x.shape, 0.05)
    v[(np.abs(x) > BED_RADIUS_M) | (z > 0.038)] = np.nan
    return v


def write_map_file(path, maps, nx=64, nz=64, px=0.94e-3, pz=1.04e-3, complete=1):
    """A file in the layout of common/map_file.h (fixed-length strings, like the C++ writer)."""
    with h5py.File(path, "w") as f:
        f.attrs["format"] = np.bytes_(b"fluidbed-mr maps")
        f.attrs["format_version"] = np.int64(1)
        f.attrs["complete"] = np.int64(complete)
        g = f.create_group("maps")
        for name, value in (("nx", np.int64(nx)), ("nz", np.int64(nz)), ("pixel_x_m", px), ("pixel_z_m", pz),
                            ("origin_x_m", -0.5 * nx * px), ("origin_z_m", 0.0)):
            g.attrs[name] = value
        for method, v in maps.items():
            m = g.create_group(method)
            m.create_dataset("velocity_z", data=v)
            m.create_dataset("weight", data=np.where(np.isfinite(v), 1.0, 0.0))
            m.attrs["weight_meaning"] = np.bytes_(b"synthetic")
            m.attrs["weight_units"] = np.bytes_(b"1")


def make_inputs(tmp):
    x, z = centres(64, 64, 0.94e-3, 1.04e-3)
    rng = np.random.default_rng(7)
    gulf = gulf_stream(x, z)
    gulf[rng.random(gulf.shape) < 0.02] = np.nan  # scattered undefined pixels
    tophat = gulf_stream(x, z, 0.93) + rng.normal(0, 0.004, x.shape)
    paths = {name: os.path.join(tmp, name + ".h5") for name in ("gulf", "plug", "incomplete", "coarse")}
    write_map_file(paths["gulf"], {"mr_type": gulf, "particle_tophat": tophat})
    write_map_file(paths["plug"], {"mr_type": plug_flow(x, z)})
    write_map_file(paths["incomplete"], {"mr_type": gulf}, complete=0)
    xc, zc = centres(32, 32, 1.88e-3, 2.08e-3)
    write_map_file(paths["coarse"], {"frame1": gulf_stream(xc, zc)}, nx=32, nz=32, px=1.88e-3, pz=2.08e-3)
    return paths


def run_figures(source_dir, out, reference, *maps, table=()):
    cmd = [PYTHON, os.path.join(source_dir, "compare", "figures.py"), "--out", out,
           "--zmax-m", str(ZMAX_M), "--bed-radius-m", str(BED_RADIUS_M), "--reference", reference, *table, *maps]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


def check_png(path, min_width, min_height):
    name = os.path.basename(path)
    check(os.path.isfile(path), f"{name} written")
    if not os.path.isfile(path):
        return
    check(os.path.getsize(path) > 20_000, f"{name} is not trivial ({os.path.getsize(path)} bytes)")
    image = mpimg.imread(path)
    height, width = image.shape[:2]
    check(width >= min_width and height >= min_height, f"{name} is {width} x {height} px")
    check(float(np.std(image[..., :3])) > 0.05, f"{name} has varied content")


def check_success(paths, source_dir, out):
    r = run_figures(source_dir, out, paths["gulf"] + ":mr_type",
                    paths["gulf"] + ":particle_tophat", paths["plug"] + ":mr_type")
    check(r.returncode == 0, f"figures.py succeeds (rc {r.returncode}, stderr: {r.stderr.strip()[-500:]})")
    expected = [os.path.join(out, n) for n in ("maps.png", "difference.png", "profiles.png")]
    check(r.stdout.split() == expected, f"stdout lists the files written: {r.stdout.split()}")
    check_png(expected[0], 1200, 400)
    check_png(expected[1], 800, 400)
    check_png(expected[2], 900, 1200)


def png_text(path):
    from PIL import Image

    with Image.open(path) as image:
        return dict(image.text)


def check_table(paths, source_dir, out):
    values = [3.25e-4, 1.5e-2, 0.0]
    specs = [paths["gulf"] + ":particle_tophat", paths["plug"] + ":mr_type", paths["gulf"] + ":mr_type"]
    r = run_figures(source_dir, out, paths["gulf"] + ":mr_type", *specs,
                    table=("--squared-difference-m2-s2", ",".join(repr(v) for v in values), "--pixels", "1234"))
    check(r.returncode == 0, f"figures.py with a table succeeds (rc {r.returncode}, {r.stderr.strip()[-300:]})")
    path = os.path.join(out, "table5.png")
    check(path in r.stdout.split(), "table5.png is listed")
    check_png(path, 700, 600)
    drawn = png_text(path).get("fluidbed-mr squared_difference_m2_s2", "")
    check([float(v) for v in drawn.split(",") if v] == values, f"the bars drawn are the values given ({drawn})")
    bad = run_figures(source_dir, out, paths["gulf"] + ":mr_type", *specs[:2], table=("--squared-difference-m2-s2", "1e-3"))
    check(bad.returncode == 2 and "one per map" in bad.stderr, "a table of the wrong length: exit 2, one line")


def check_narrow_layout(source_dir):
    """Four difference panels of a bed 4 pixels across, labels with file stems: the titles never overlap."""
    sys.path.insert(0, os.path.join(source_dir, "python"))
    spec = importlib.util.spec_from_file_location("figures", os.path.join(source_dir, "compare", "figures.py"))
    figures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(figures)
    from fluidbed_mr import Grid, VelocityMap

    grid = Grid(4, 64, 0.94e-3, 1.04e-3, -2 * 0.94e-3, 0.0)
    rng = np.random.default_rng(3)

    def shown(path, method):
        v = rng.normal(0, 0.05, (grid.nz, grid.nx))
        return figures.ShownMap(VelocityMap(path, method, grid, v, np.ones_like(v)))

    reference = shown("/d/mr.h5", "mr_type")
    others = [shown(f"/d/member_{k}.h5", m) for m in ("particle_volume_gaussian", "particle_tophat")
              for k in ("one", "two")]
    figures.assign_labels([reference] + others)
    view = figures.make_view(grid, 2 * 0.94e-3)
    for name, fig in (("difference", figures.difference_figure(reference, others, view, ZMAX_M)),
                      ("maps", figures.maps_figure([reference] + others, reference, view))):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        boxes = [ax.title.get_window_extent(renderer) for ax in fig.axes if ax.get_title()]
        meeting = [(a, b) for a, b in itertools.combinations(range(len(boxes)), 2) if boxes[a].overlaps(boxes[b])]
        inside = all(b.x0 >= 0 and b.x1 <= fig.bbox.width for b in boxes)
        check(len(boxes) >= 4 and not meeting and inside,
              f"narrow bed, {name}: {len(boxes)} panel titles, none meet ({meeting}), all inside the figure")


def check_failure(source_dir, out, what, needles, reference, *maps):
    r = run_figures(source_dir, out, reference, *maps)
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    check(r.returncode != 0, f"{what}: non-zero exit (rc {r.returncode})")
    check(len(lines) == 1, f"{what}: one line on stderr ({len(lines)}: {r.stderr.strip()!r})")
    check(all(n in r.stderr for n in needles), f"{what}: stderr names {needles}")


def check_failures(paths, source_dir, out):
    gulf, missing = paths["gulf"], os.path.join(os.path.dirname(paths["gulf"]), "absent.h5")
    check_failure(source_dir, out, "missing method", [gulf, "frame2", "mr_type"], gulf + ":mr_type", gulf + ":frame2")
    check_failure(source_dir, out, "complete = 0", [paths["incomplete"], "incomplete"],
                  gulf + ":mr_type", paths["incomplete"] + ":mr_type")
    check_failure(source_dir, out, "missing file", [missing], missing + ":mr_type", gulf + ":mr_type")
    check_failure(source_dir, out, "grids differ", [paths["coarse"], "frame1", "grids differ"],
                  gulf + ":mr_type", paths["coarse"] + ":frame1")


def main(argv):
    if len(argv) != 3:
        print("usage: figures_test.py BUILD_DIR SOURCE_DIR", file=sys.stderr)
        return 2
    source_dir = argv[2]
    keep = os.environ.get("FIGURES_TEST_KEEP")
    with tempfile.TemporaryDirectory(prefix="figures_test_") as tmp:
        work = keep or tmp
        os.makedirs(work, exist_ok=True)
        paths = make_inputs(work)
        check_success(paths, source_dir, os.path.join(work, "figures"))
        check_failures(paths, source_dir, os.path.join(work, "figures_bad"))
        check_table(paths, source_dir, os.path.join(work, "figures_table"))
        check_narrow_layout(source_dir)
    print(f"{len(FAILURES)} failure(s)" if FAILURES else "all passed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
