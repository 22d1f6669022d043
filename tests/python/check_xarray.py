#!/usr/bin/python3
"""xarray opens every group of the stages' outputs with named dimensions and coordinates
(docs/formats.md, "Dimensions"), without phony_dims.

Usage: check_xarray.py RECORDING.h5 MAPS.h5 MRSIM.h5 COUPLED.h5 STATE.h5 CHECKPOINT.h5 FIELDS.h5
       exit status 0 on pass

STATE.h5 is a packed bed (simulate --pack), CHECKPOINT.h5 a coupled run's checkpoint, FIELDS.h5
a coupled recording with every output.frames.* field and the gas cells.

Every group holding datasets is opened with xarray.open_dataset(engine="h5netcdf") and the
default phony_dims (None: an unlabelled axis is an error); every dataset must come back with the
dimension names the document gives, and the coordinates must equal what they stand for: the grid
attributes' pixel centres, the frame times, 0..N-1, "x", "y", "z", the phase-encode steps.
"""

import sys

import h5py
import numpy as np
import xarray as xr

FAILURES = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        FAILURES.append(what)


def groups_with_datasets(path):
    with h5py.File(path, "r") as f:
        found = set()
        f.visititems(lambda name, obj: found.add(obj.parent.name) if isinstance(obj, h5py.Dataset) else None)
    return sorted(found)


def open_group(path, group):
    return xr.open_dataset(path, engine="h5netcdf", group=group.lstrip("/") or None)


def check_every_group(path, expected_dims):
    """Every group opens; every dataset is there with no phony dimension; named ones as expected."""
    for group in groups_with_datasets(path):
        try:
            ds = open_group(path, group)
        except Exception as e:  # noqa: BLE001  (any failure to open is the finding)
            check(False, f"{path}:{group} opens with xarray ({type(e).__name__}: {e})")
            continue
        with h5py.File(path, "r") as f:
            names = [k for k, v in f[group].items() if isinstance(v, h5py.Dataset)]
        variables = set(ds.variables)
        check(set(names) <= variables, f"{path}:{group}: every dataset is a variable ({sorted(set(names) - variables)} missing)")
        phony = [d for d in ds.dims if str(d).startswith("phony")]
        check(not phony, f"{path}:{group}: no phony dimensions ({phony})")
        for name, dims in expected_dims.get(group, {}).items():
            got = ds[name].dims if name in ds.variables else None
            check(got == dims, f"{path}:{group}/{name} has dimensions {dims} (got {got})")
        ds.close()


def units_of(ds, name):
    return ds[name].attrs.get("units")


def check_recording(path):
    vec = ("time", "particle", "component")
    check_every_group(path, {
        "/particles": {"radius": ("particle",)},
        "/frames": {"position": vec, "velocity": vec, "time": ("time",)},
        "/mr_windows": {"position": vec, "velocity": ("window", "particle", "component"),
                        "window_start": ("time",), "window_index": ("time",), "sample_index": ("time",)},
    })
    with h5py.File(path, "r") as f:
        time = f["frames/time"][()]
        n = f["particles/radius"].shape[0]
        windows = f["mr_windows/window_index"][()][f["mr_windows/sample_index"][()] == 0]
    frames = open_group(path, "frames")
    check(np.array_equal(frames.time.values, time), f"frames: time coordinate = /frames/time ({time.size} frames)")
    check(np.array_equal(frames.particle.values, np.arange(n)), f"frames: particle coordinate = 0..{n - 1}")
    check(list(frames.component.values) == ["x", "y", "z"], f"frames: component = x, y, z ({list(frames.component.values)})")
    check((units_of(frames, "time"), units_of(frames, "position"), units_of(frames, "velocity")) == ("s", "m", "m/s"),
          "frames: units s, m, m/s")
    check(np.array_equal(frames.velocity.sel(component="z").values, frames.velocity.values[:, :, 2]),
          "frames: velocity.sel(component='z') is the third component")
    mr = open_group(path, "mr_windows")
    check(np.array_equal(mr.window.values, windows), f"mr_windows: window coordinate = window_index of each first sample ({windows.size})")
    check(mr.sizes["window"] == mr.velocity.shape[0] and mr.sizes["time"] == mr.position.shape[0],
          f"mr_windows: {mr.sizes['time']} samples, {mr.sizes['window']} windows")


def check_grid_coordinates(ds, grid_attrs, where):
    nx, nz = int(grid_attrs["nx"]), int(grid_attrs["nz"])
    x = grid_attrs["origin_x_m"] + (np.arange(nx) + 0.5) * grid_attrs["pixel_x_m"]
    z = grid_attrs["origin_z_m"] + (np.arange(nz) + 0.5) * grid_attrs["pixel_z_m"]
    check(np.allclose(ds.x.values, x, rtol=0, atol=1e-15), f"{where}: x = pixel centres of the grid attributes ({nx})")
    check(np.allclose(ds.z.values, z, rtol=0, atol=1e-15), f"{where}: z = pixel centres of the grid attributes ({nz})")
    check(units_of(ds, "x") == "m" and units_of(ds, "z") == "m", f"{where}: x and z in m")


def check_maps(path, methods_expected):
    with h5py.File(path, "r") as f:
        methods = sorted(f["maps"])
        grid = {k: f["maps"].attrs[k] for k in ("nx", "nz", "pixel_x_m", "pixel_z_m", "origin_x_m", "origin_z_m")}
    check(methods == sorted(methods_expected), f"{path}: maps {methods}")
    image = ("z", "x")
    check_every_group(path, {f"/maps/{m}": {"velocity_z": image, "weight": image} for m in methods})
    for m in methods:
        ds = open_group(path, f"maps/{m}")
        check_grid_coordinates(ds, grid, f"{path}:maps/{m}")
        check(units_of(ds, "velocity_z") == "m/s", f"{path}:maps/{m}: velocity_z in m/s")
        if "weighted_sum" in ds:
            check(ds.weighted_sum.dims == image, f"{path}:maps/{m}: weighted_sum (z, x)")
    study = open_group(path, "study")
    check(study.members_held.dims == ("members_held",), f"{path}: study/members_held is its own coordinate")


def check_mrsim(path):
    check_maps(path, ["mr_type"])
    cube = ("flow_gradient_t_m", "phase_encode_step", "readout_sample")
    check_every_group(path, {"/mr": {"kspace_re": cube, "kspace_im": cube, "line_visits": ("phase_encode_step",),
                                     "magnitude": ("z", "x"), "aliased_weight": ("z", "x")}})
    with h5py.File(path, "r") as f:
        grid = {k: f["maps"].attrs[k] for k in ("nx", "nz", "pixel_x_m", "pixel_z_m", "origin_x_m", "origin_z_m")}
        gradients = f["mr/flow_gradient_t_m"][()]
    mr = open_group(path, "mr")
    nz, nx = int(grid["nz"]), int(grid["nx"])
    check(np.array_equal(mr.phase_encode_step.values, np.arange(nz) - nz // 2), f"mr: phase_encode_step = l - nz/2 ({nz})")
    check(np.array_equal(mr.readout_sample.values, np.arange(nx)), f"mr: readout_sample = 0..{nx - 1}")
    check(np.array_equal(mr.flow_gradient_t_m.values, gradients) and units_of(mr, "flow_gradient_t_m") == "T/m",
          "mr: flow_gradient_t_m is the flow axis' coordinate, T/m")
    check_grid_coordinates(mr, grid, f"{path}:mr")


def check_coupled(path):
    with h5py.File(path, "r") as f:
        columns = sorted(f["diagnostics"])
    check("pressure_drop" in columns and "time" in columns, f"{path}: diagnostics hold time and pressure_drop")
    check_every_group(path, {"/diagnostics": {c: ("time",) for c in columns}})
    d = open_group(path, "diagnostics")
    check(units_of(d, "time") == "s" and units_of(d, "pressure_drop") == "Pa", "diagnostics: time in s, pressure_drop in Pa")


def check_state(path, checkpoint):
    rows, vec = ("row",), ("row", "component")
    state = {"/particles": {"radius": rows}, "/state": {"position": vec, "velocity": vec, "angular_velocity": vec,
                                                         "id": rows}}
    check_every_group(path, state)
    history = {name: vec for name in ("accel1", "accel2", "vel1", "vel2", "alpha1", "alpha2", "wall_spring_cylinder",
                                      "wall_spring_plate", "wall_spring_lid")}
    history.update(pair_i=("pair",), pair_j=("pair",), pair_spring=("pair", "component"))
    cells, cell_vec = ("cell",), ("cell", "component")
    coupled = {
        "/checkpoint/coupling": dict(drag_force=vec, pressure_gradient_force=vec, response_return_force=vec,
                                     refresh_position=vec, voidage_previous=cells, voidage_next=cells),
        "/checkpoint/coupling/gas": dict(eps_rho=cells, voidage=cells, eps_rho_rate1=cells, eps_rho_rate2=cells,
                                         momentum=cell_vec, momentum_rate1=cell_vec, momentum_rate2=cell_vec),
        "/checkpoint/coupling/gas/outlet": dict(density=("top_face",), density_rate1=("top_face",),
                                                velocity=("top_face", "component"),
                                                velocity_rate1=("top_face", "component")),
    }
    check_every_group(checkpoint, dict(state, **{"/checkpoint": history}, **coupled))
    with h5py.File(path, "r") as f:
        n = f["particles/radius"].shape[0]
    ds = open_group(path, "state")
    check(np.array_equal(ds.row.values, np.arange(n)) and list(ds.component.values) == ["x", "y", "z"],
          f"{path}: state row = 0..{n - 1}, component = x, y, z")
    check(units_of(ds, "position") == "m" and units_of(ds, "angular_velocity") == "rad/s", f"{path}: state units")


def check_fields(path):
    vec, cells = ("time", "particle", "component"), ("time", "cell")
    check_every_group(path, {
        "/frames": {"angular_velocity": vec, "contact_force": vec, "gas_force": vec, "gas_voidage": cells,
                    "gas_pressure": cells, "gas_velocity": cells + ("component",)},
        "/gas_grid": {"points": ("point", "component"), "topology": ("entry",)},
    })
    with h5py.File(path, "r") as f:
        cell_count = int(f["gas_grid"].attrs["cells"])
    frames = open_group(path, "frames")
    check(np.array_equal(frames.cell.values, np.arange(cell_count)), f"{path}: frames cell = 0..{cell_count - 1}")
    check((units_of(frames, "gas_pressure"), units_of(frames, "gas_force"), units_of(frames, "angular_velocity"))
          == ("Pa", "N", "rad/s"), f"{path}: units Pa, N, rad/s")


def main():
    recording, maps, mrsim, coupled, state, checkpoint, fields = sys.argv[1:8]
    check_recording(recording)
    check_maps(maps, ["frame1", "frame2", "particle_tophat", "particle_gaussian", "particle_volume_gaussian"])
    check_mrsim(mrsim)
    check_coupled(coupled)
    check_state(state, checkpoint)
    check_fields(fields)
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} checks failed")
    print("PASS check_xarray")


if __name__ == "__main__":
    main()
