#!/usr/bin/python3
"""A coupled recording with every output.frames.* field holds what the run computed
(docs/formats.md, "Recordings" and "Gas grid"), and the fluidbed_mr reader returns it.

Usage: PYTHONPATH=python check_frame_fields.py FIELDS.h5 CHECKPOINT.h5     exit status 0 on pass

FIELDS.h5 records every step (one step per frame) of a coupled run, CHECKPOINT.h5 its last
instant. Checks, each against an independent quantity:
- the gas cells' corners: every corner's radius is its annulus radius (to 2 ulp) and its z a layer
  boundary; each cell's volume (divergence theorem over its triangulated faces) is the closed form of
  the polygonal sector, (N_theta / 2) sin(2 pi / N_theta) (r_o^2 - r_i^2) dz / N_theta, to 1e-12; the
  cells sum to the tube's pi R^2 H times that deficit, and so to within 1 - sin(dtheta)/dtheta
  (dtheta the widest sector) of pi R^2 H;
- per frame, sum_i gas_force_z = the diagnostics' gas_force_z (the DEM's chunked tally of the force
  it added) and = drag_force_z + pressure_force_z (the coupling's refresh sums); sum_i
  contact_force_z = cylinder + plate + lid force (the pair forces cancel in the sum), to round-off;
- the last frame's angular velocity, position and gas voidage equal the checkpoint's (rows mapped
  by /state/id; the gas cells' eps in /checkpoint/coupling/gas/voidage) bit for bit; the gas velocity
  is momentum / eps_rho of the checkpoint bit for bit and p eps / alpha is one constant c_T^2 over the cells;
- the reader's Frame and GasFrame arrays equal the datasets.
"""

import sys

import h5py
import numpy as np

from fluidbed_mr import open_recording

FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def polyhedron_volume(points, faces):
    """Volume of a closed polyhedron whose faces list their corners counter-clockwise from outside."""
    volume = 0.0
    for face in faces:
        p = points[face]
        for k in range(1, len(face) - 1):
            volume += np.dot(p[0], np.cross(p[k], p[k + 1])) / 6.0
    return volume


# Outward faces in VTK's corner order (hexahedron: bottom 0-3 counter-clockwise from +z, top 4-7;
# wedge: bottom 0-2 clockwise from +z, top 3-5).
HEX_FACES = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
WEDGE_FACES = [[0, 1, 2], [3, 5, 4], [0, 3, 4, 1], [1, 4, 5, 2], [2, 5, 3, 0]]


def check_geometry(grid):
    dr, dz, annuli, layers = grid.annulus_width_m, grid.layer_height_m, grid.annuli, grid.layers
    types, corners = grid.cells()
    check(len(corners) == 4 * annuli ** 2 * layers, f"{len(corners)} cells = 4 N_r^2 N_z")
    radius = np.hypot(grid.points[:, 0], grid.points[:, 1])
    rings = np.round(radius / dr)
    ring_ok = np.abs(radius - rings * dr) <= 2 * np.spacing(np.maximum(rings * dr, dr))
    z_ok = np.isin(grid.points[:, 2], np.arange(layers + 1) * dz)
    check(bool(ring_ok.all() and z_ok.all()), "every corner lies on an annulus radius k dr (2 ulp) at a layer boundary")
    volumes, expected, bad_order = [], [], 0
    for layer_cell, (kind, c) in enumerate(zip(types, corners)):
        flat = layer_cell % (4 * annuli ** 2)
        annulus = int(np.floor(np.sqrt(flat / 4.0)))
        sectors = 4 * (2 * annulus + 1)
        faces = WEDGE_FACES if kind == 8 else HEX_FACES
        bad_order += (kind == 8) != (annulus == 0)
        volumes.append(polyhedron_volume(grid.points[c], faces))
        expected.append(0.5 * np.sin(2 * np.pi / sectors) * ((annulus + 1) ** 2 - annulus ** 2) * dr ** 2 * dz)
    volumes, expected = np.array(volumes), np.array(expected)
    check(bad_order == 0, "annulus 0 is wedges, every other annulus hexahedra")
    worst = float(np.max(np.abs(volumes / expected - 1)))
    check(worst < 1e-12, f"every cell's volume = (1/2) sin(dtheta) (r_o^2 - r_i^2) dz (worst {worst:.2g})")
    tube = np.pi * (annuli * dr) ** 2 * layers * dz
    deficit = 1 - np.sin(np.pi / 2) / (np.pi / 2)  # the widest sectors, annulus 0's
    ratio = volumes.sum() / tube
    check(1 - deficit <= ratio <= 1, f"sum of the cells = {ratio:.6f} pi R^2 H, within 1 - sin(pi/2)/(pi/2) = "
                                     f"{deficit:.4f} below it")


def check_forces(f):
    d = {name: f["diagnostics"][name][()] for name in f["diagnostics"]}
    gas, contact = f["frames/gas_force"][()], f["frames/contact_force"][()]
    rows = np.arange(1, gas.shape[0])  # frame 0 precedes every step
    weight = d["weight"][0]
    gas_sum = gas[rows, :, 2].sum(axis=1)
    walls = d["cylinder_force_z"][rows] + d["plate_force_z"][rows] + d["lid_force_z"][rows]
    check(np.allclose(gas_sum, d["gas_force_z"][rows], rtol=0, atol=1e-12 * weight),
          f"sum_i gas_force_z = diagnostics gas_force_z in {rows.size} frames (max diff "
          f"{np.max(np.abs(gas_sum - d['gas_force_z'][rows])):.2g} N, W = {weight:.3g} N)")
    refresh = d["drag_force_z"][rows] + d["pressure_force_z"][rows]
    check(np.allclose(gas_sum, refresh, rtol=0, atol=1e-12 * weight),
          "sum_i gas_force_z = drag_force_z + pressure_force_z")
    contact_sum = contact[rows, :, 2].sum(axis=1)
    check(np.allclose(contact_sum, walls, rtol=0, atol=1e-9 * weight),
          f"sum_i contact_force_z = cylinder + plate + lid (max diff {np.max(np.abs(contact_sum - walls)):.2g} N)")
    check(np.abs(contact[rows]).max() > 1e-3 * weight / contact.shape[1], "the bed's contacts carry force")
    check(np.all(np.isnan(gas[0])) and np.all(np.isnan(contact[0])) and np.all(np.isnan(f["frames/gas_voidage"][0])),
          "frame 0, before every step: gas and contact forces and the gas voidage are NaN")


def check_last_instant(f, checkpoint):
    with h5py.File(checkpoint, "r") as c:
        ids = c["state/id"][()]
        omega, position = c["state/angular_velocity"][()], c["state/position"][()]
        gas = c["checkpoint/coupling/gas"]
        alpha, m, eps = gas["eps_rho"][()], gas["momentum"][()], gas["voidage"][()]
    cells = f["gas_grid"].attrs["cells"]
    check(alpha.shape == (cells,) and m.shape == (cells, 3), f"the checkpoint's gas has the grid's {cells} cells")
    check(np.array_equal(f["frames/angular_velocity"][-1][ids], omega), "last frame's angular velocity = checkpoint's")
    check(np.array_equal(f["frames/position"][-1][ids], position), "last frame's positions = checkpoint's")
    check(np.array_equal(f["frames/gas_voidage"][-1], eps), "last frame's gas voidage = checkpoint's eps")
    check(np.array_equal(f["frames/gas_velocity"][-1], m * (1.0 / alpha)[:, None]), "gas velocity = m / alpha")
    c2 = f["frames/gas_pressure"][-1] * eps / alpha
    check(np.ptp(c2) <= 1e-12 * c2.mean(), f"p eps / alpha = c_T^2 = {c2.mean():.6g} m^2/s^2 in every cell")
    check(np.abs(omega).max() > 0, "the particles rotate")


def check_reader(path, f):
    with open_recording(path) as rec:
        check(rec.particle_fields == ["angular_velocity", "contact_force", "gas_force"],
              f"reader: {rec.particle_fields}")
        # equal_nan: frame 0 precedes every step, its forces and voidage are NaN (docs/formats.md)
        same = all(np.array_equal(getattr(rec.frame(k), name), f[f"frames/{name}"][k], equal_nan=True)
                   for k in range(rec.frames) for name in rec.particle_fields)
        check(same and np.array_equal(rec.frame(0).id, f["frames/particle"][()]), "reader: Frame fields = datasets")
        gas_same = all(np.array_equal(rec.gas(k).voidage, f["frames/gas_voidage"][k], equal_nan=True)
                       and np.array_equal(rec.gas(k).pressure, f["frames/gas_pressure"][k])
                       and np.array_equal(rec.gas(k).velocity, f["frames/gas_velocity"][k]) for k in range(rec.frames))
        check(gas_same, "reader: GasFrame fields = datasets")
        grid = rec.gas_grid
        check(np.array_equal(grid.points, f["gas_grid/points"][()]), "reader: GasGrid points")
        check_geometry(grid)


def main():
    path, checkpoint = sys.argv[1:3]
    with h5py.File(path, "r") as f:
        check_forces(f)
        check_last_instant(f, checkpoint)
        check_reader(path, f)
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} checks failed")
    print("PASS check_frame_fields")


if __name__ == "__main__":
    main()
