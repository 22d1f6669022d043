#!/usr/bin/env python3
"""The analysis of pipelines/umf-sweep.sh: a free bed's pressure-drop curve against the closed forms
of docs/physics.md 4.3, its plateau against the bed's weight with the walls' share, and U_mf.

Reads DIR/bed.h5 (the packed bed the runs start from) and DIR/u_<U>.h5 (one recording per
superficial velocity U, with /diagnostics). For each U, over the last `--average-fraction` of the run:
  the bed pressure drop (mean, sd); the change of the particles' centre-of-mass velocity over the
  window and the mean inertia it implies, M dv/T, as a fraction of the weight W (a fixed bed whose
  inertia is not small is not steady; a bubbling bed's enters the plateau's balance); the walls' share of W (cylinder + plate + lid axial forces, mean); the bed
  height.
The bed's own height H (its top surface: the mean, over 2 x 2 mm columns, of the highest z + r) and
mean voidage eps = 1 - N V_p / (A H) set the fixed-bed closed form Delta P = H beta(eps, U) U / eps^2
(Beetstra, implemented here independently of the code); the table of docs/physics.md 4.3 (eps 0.40,
H 30 mm) is drawn beside it. The fixed bed: the points below 0.85 W/A; the plateau: U >= 1.2 U_mf.
U_mf: the fit Delta P = a U + b U^2 through the fixed points meets the plateau, with its standard
error from the fit's covariance. The voidage profile against the distance from the wall (Monte
Carlo points in the bed's middle layers, inside or outside a sphere) shows the looser wall layer.

Usage: umf_sweep.py DIR U [U ...] [--average-fraction 0.5] [--png DIR/umf_sweep.png]
Writes DIR/umf_sweep.csv and DIR/umf_sweep.json; prints a table.
"""
import argparse
import json
import math
import os
import sys
import tomllib

import numpy as np

R_GAS = 8.314462618


def beetstra_f(eps, re):
    """Beetstra, van der Hoef & Kuipers (2007), docs/physics.md 4.1 (dimensionless drag F)."""
    phi = 1.0 - eps
    f0 = 10.0 * phi / eps ** 2 + eps ** 2 * (1.0 + 1.5 * math.sqrt(phi))
    if re < 1e-10:
        return f0
    return f0 + (0.413 * re / (24.0 * eps ** 2)) * (1.0 / eps + 3.0 * phi * eps + 8.4 * re ** -0.343) / (
        1.0 + 10.0 ** (3.0 * phi) * re ** (-(1.0 + 4.0 * phi) / 2.0))


def fixed_bed_dp(u, eps, height_m, gas):
    """Delta P = H beta U / eps^2, beta = 18 mu eps (1 - eps) F / d^2, Re = rho_g d U / mu (docs/physics.md 4.3)."""
    re = gas["rho"] * gas["d"] * u / gas["mu"]
    beta = 18.0 * gas["mu"] * eps * (1.0 - eps) * beetstra_f(eps, re) / gas["d"] ** 2
    return height_m * beta * u / eps ** 2


def inside_spheres(tree, rad, pts, k=8):
    """Whether each point lies inside some sphere: among the k centres nearest to it within the
    largest radius (a point inside a sphere is that close to its centre; in a packed bed fewer
    than k centres are), one whose own radius is larger than the distance."""
    dist, idx = tree.query(pts, k=k, distance_upper_bound=float(rad.max()))
    found = np.isfinite(dist)
    radius_of = np.where(found, rad[np.minimum(idx, len(rad) - 1)], 0.0)
    return np.any(found & (dist < radius_of), axis=1)


def bed_geometry(bed_path, radius_m):
    """Top surface height (mean over 2 x 2 mm columns of max z + r), mean voidage below it, and
    the voidage against the distance from the wall in the bed's middle layers."""
    import h5py
    from scipy.spatial import cKDTree
    with h5py.File(bed_path, "r") as f:
        pos = f["state/position"][:]
        rad = f["particles/radius"][:]
    col = 2e-3
    ix = np.floor(pos[:, 0] / col).astype(int)
    iy = np.floor(pos[:, 1] / col).astype(int)
    tops = {}
    for key, top in zip(zip(ix, iy), pos[:, 2] + rad):
        tops[key] = max(tops.get(key, -1.0), top)
    # Columns wholly inside the tube only (their corners within R - col).
    inner = [v for (i, j), v in tops.items()
             if max(math.hypot((i + a) * col, (j + b) * col) for a in (0, 1) for b in (0, 1)) < radius_m - col]
    height = float(np.mean(inner))
    vp = float(np.sum(4.0 / 3.0 * np.pi * rad ** 3))
    eps = 1.0 - vp / (np.pi * radius_m ** 2 * height)
    # Voidage profile: points uniform in the cylinder between 4 d and H - 4 d.
    d = 2.0 * float(np.mean(rad))
    rng = np.random.default_rng(1)
    n = 400_000
    r = radius_m * np.sqrt(rng.random(n))
    th = 2 * np.pi * rng.random(n)
    z = 4 * d + (height - 8 * d) * rng.random(n)
    pts = np.stack([r * np.cos(th), r * np.sin(th), z], axis=1)
    tree = cKDTree(pos)
    solid = inside_spheres(tree, rad, pts)
    wall_dist = radius_m - r
    # The axial profile: the voidage of each fluid layer (whole cross-section), by the same points
    # and as many again spread over the whole height up to the top surface and a little above.
    zl = (height + 2 * d) * rng.random(n)
    ptsl = np.stack([r * np.cos(th), r * np.sin(th), zl], axis=1)
    layer_samples = (zl, inside_spheres(tree, rad, ptsl))
    edges = np.arange(0.0, 4.0 * d + 1e-12, 0.25 * d)
    profile = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (wall_dist >= lo) & (wall_dist < hi)
        profile.append({"from_wall_d": lo / d, "to_wall_d": hi / d, "voidage": float(1.0 - solid[m].mean())})
    core = wall_dist >= 4.0 * d
    return height, eps, profile, float(1.0 - solid[core].mean()), layer_samples


def layer_voidages(samples, layer_m):
    """Voidage of each fluid layer [k layer_m, (k + 1) layer_m) that the samples reach."""
    z, solid = samples
    k = np.floor(z / layer_m).astype(int)
    return np.array([1.0 - solid[k == j].mean() for j in range(k.max() + 1) if (k == j).any()])


def series_dp(u, eps_layers, layer_m, gas):
    """The fixed-bed closed form of the bed's own axial voidage profile: layers in series, each
    Delta z beta(eps_l) U / eps_l^2 (docs/physics.md 4.3 per layer); the last, partly filled layer
    as far as the samples reached."""
    return float(sum(fixed_bed_dp(u, e, layer_m, gas) for e in eps_layers if e < 0.999))


def point(path, fraction):
    import h5py
    with h5py.File(path, "r") as f:
        d = f["diagnostics"]
        t = d["time"][:]
        keep = t >= t[-1] - fraction * (t[-1] - t[0])
        get = lambda name: d[name][:][keep]
        dp = get("pressure_drop")
        weight = float(np.mean(get("weight")))
        mass = weight / 9.81 if "weight" in d else float("nan")
        walls = np.nansum([np.nanmean(get(n)) for n in ("cylinder_force_z", "plate_force_z", "lid_force_z")])
        # The window's mean of d(P_z)/dt is exactly (P_z(end) - P_z(start)) / T: the inertia term of
        # the time-averaged balance gas + walls - W = dP_z/dt, however the bed moves inside it.
        pz = get("momentum_z")
        tw = t[keep]
        window = float(tw[-1] - tw[0])
        dvcom = float(pz[-1] - pz[0]) / mass
        return {"pressure_drop_pa": float(dp.mean()), "pressure_drop_sd_pa": float(dp.std()),
                "bed_height_m": float(np.median(get("bed_height"))), "weight_n": weight,
                "wall_force_z_n": float(walls), "com_velocity_drift_m_s": dvcom,
                "inertia_over_weight": dvcom * mass / window / weight, "window_s": window}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("dir")
    p.add_argument("velocities", nargs="+")
    p.add_argument("--average-fraction", type=float, default=0.5)
    p.add_argument("--png")
    a = p.parse_args(argv)
    import h5py
    first = os.path.join(a.dir, f"u_{a.velocities[0]}.h5")
    with h5py.File(first, "r") as f:
        toml = f["scene"].attrs["toml"]
        sc = tomllib.loads(toml.decode() if isinstance(toml, bytes) else toml)
    fl, pa = sc["fluid"], sc["particles"]
    gas = {"mu": fl["viscosity_pa_s"], "d": pa["diameter_m"],
           "rho": fl["initial_pressure_pa"] * fl["molar_mass_kg_mol"] / (R_GAS * fl["temperature_k"])}
    radius = 0.5 * sc["bed"]["diameter_m"]
    area = math.pi * radius ** 2
    g = sc["gravity"]["acceleration_m_s2"]
    n = pa["count"]
    w_over_a = n * math.pi / 6 * pa["diameter_m"] ** 3 * (pa["density_kg_m3"] - gas["rho"]) * g / area
    height, eps, profile, eps_core, samples = bed_geometry(os.path.join(a.dir, "bed.h5"), radius)
    layer_m = sc["fluid"]["layer_height_m"]
    eps_layers = layer_voidages(samples, layer_m)

    rows = []
    for name in a.velocities:
        u = float(name)
        r = point(os.path.join(a.dir, f"u_{name}.h5"), a.average_fraction)
        r["superficial_velocity_m_s"] = u
        r["closed_form_own_bed_pa"] = fixed_bed_dp(u, eps, height, gas)
        r["closed_form_eps040_h30mm_pa"] = fixed_bed_dp(u, 0.40, 0.030, gas)
        r["closed_form_own_layers_pa"] = series_dp(u, eps_layers, layer_m, gas)
        rows.append(r)
    u = np.array([r["superficial_velocity_m_s"] for r in rows])
    dp = np.array([r["pressure_drop_pa"] for r in rows])
    fixed = dp < 0.85 * w_over_a
    result = {"w_over_a_pa": w_over_a, "bed_height_m": height, "bed_voidage": eps, "core_voidage": eps_core,
              "voidage_profile": profile, "layer_voidages": [float(e) for e in eps_layers], "layer_height_m": layer_m}
    umf = umf_sd = float("nan")
    if fixed.sum() >= 2:
        A = np.stack([u[fixed], u[fixed] ** 2], axis=1)
        coef = np.linalg.lstsq(A, dp[fixed], rcond=None)[0]
        dof = max(int(fixed.sum()) - 2, 1)
        resid = dp[fixed] - A @ coef
        cov = np.linalg.inv(A.T @ A) * float(resid @ resid) / dof
    plateau_guess = float(dp[~fixed].mean()) if (~fixed).any() else w_over_a

    def cross(c, level):
        roots = [x.real for x in np.roots([c[1], c[0], -level]) if abs(x.imag) < 1e-12 and x.real > 0]
        return min(roots) if roots else float("nan")

    if fixed.sum() >= 2:
        umf = cross(coef, plateau_guess)
        plateau_pts = u >= 1.2 * umf
        plateau = float(dp[plateau_pts].mean()) if plateau_pts.any() else float("nan")
        if math.isfinite(plateau):
            umf = cross(coef, plateau)
        rng = np.random.default_rng(2)
        draws = rng.multivariate_normal(coef, cov, size=4000) if fixed.sum() > 2 else np.array([coef])
        umfs = np.array([cross(c, plateau if math.isfinite(plateau) else plateau_guess) for c in draws])
        umf_sd = float(np.nanstd(umfs)) if fixed.sum() > 2 else float("nan")
        result.update({"fit_a_pa_s_m": float(coef[0]), "fit_b_pa_s2_m2": float(coef[1]), "umf_m_s": umf,
                       "umf_sd_m_s": umf_sd, "plateau_pa": plateau,
                       "plateau_points": [float(x) for x in u[plateau_pts]]})
        if plateau_pts.any():
            walls = np.mean([r["wall_force_z_n"] for r, k in zip(rows, plateau_pts) if k])
            inertia = np.mean([r["inertia_over_weight"] for r, k in zip(rows, plateau_pts) if k])
            weight = rows[0]["weight_n"]
            # gas = W - walls + dP_z/dt (time averages over each window).
            result["plateau_expected_pa"] = float((weight - walls + inertia * weight) / area)
            result["wall_share_of_weight"] = float(walls / weight)
    for r in rows:
        r["fixed_bed"] = bool(r["pressure_drop_pa"] < 0.85 * w_over_a)
    cols = ["superficial_velocity_m_s", "pressure_drop_pa", "pressure_drop_sd_pa", "bed_height_m",
            "closed_form_own_bed_pa", "closed_form_own_layers_pa", "closed_form_eps040_h30mm_pa", "com_velocity_drift_m_s",
            "inertia_over_weight", "wall_force_z_n", "weight_n", "window_s", "fixed_bed"]
    with open(os.path.join(a.dir, "umf_sweep.csv"), "w") as fh:
        fh.write(",".join(cols) + "\n")
        for r in rows:
            fh.write(",".join(f"{r[c]:.6g}" if not isinstance(r[c], bool) else str(int(r[c])) for c in cols) + "\n")
    result["points"] = rows
    with open(os.path.join(a.dir, "umf_sweep.json"), "w") as fh:
        json.dump(result, fh, indent=1)
    print(f"bed: H = {height * 1e3:.2f} mm (top surface), mean voidage {eps:.4f}, core voidage {eps_core:.4f}, "
          f"wall layer (0-0.5 d) {np.mean([q['voidage'] for q in profile[:2]]):.3f}")
    print("layer voidages: " + " ".join(f"{e:.3f}" for e in eps_layers))
    print(f"{'U [m/s]':>8} {'dP [Pa]':>9} {'sd':>6} {'own-bed CF':>10} {'ratio':>6} {'layers CF':>9} {'ratio':>6} {'dv_com':>8} {'inertia/W':>9} {'walls/W':>7}")
    for r in rows:
        print(f"{r['superficial_velocity_m_s']:8.3f} {r['pressure_drop_pa']:9.2f} {r['pressure_drop_sd_pa']:6.2f} "
              f"{r['closed_form_own_bed_pa']:10.2f} {r['pressure_drop_pa'] / r['closed_form_own_bed_pa']:6.3f} "
              f"{r['closed_form_own_layers_pa']:9.2f} {r['pressure_drop_pa'] / r['closed_form_own_layers_pa']:6.3f} "
              f"{r['com_velocity_drift_m_s']:8.4f} {r['inertia_over_weight']:9.4f} {r['wall_force_z_n'] / r['weight_n']:7.4f}")
    print(f"bed weight per area (buoyancy-corrected) W/A = {w_over_a:.2f} Pa; plateau (U >= 1.2 U_mf) "
          f"{result.get('plateau_pa', float('nan')):.2f} Pa; expected from W - walls + inertia "
          f"{result.get('plateau_expected_pa', float('nan')):.2f} Pa")
    print(f"minimum fluidisation velocity U_mf = {umf:.3f} +- {umf_sd:.3f} m/s (fit a U + b U^2 meets the plateau); "
          f"Beetstra closed form at eps = 0.40: 0.308 m/s")
    print(f"table: {os.path.join(a.dir, 'umf_sweep.csv')}")
    if a.png:
        plot(a.png, rows, result, eps, height, gas, w_over_a)


def plot(png, rows, result, eps, height, gas, w_over_a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    u = np.array([r["superficial_velocity_m_s"] for r in rows])
    dp = np.array([r["pressure_drop_pa"] for r in rows])
    sd = np.array([r["pressure_drop_sd_pa"] for r in rows])
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    ax.errorbar(u, dp, yerr=sd, fmt="o", color="k", label="simulated (mean, sd)")
    uu = np.linspace(0.01, u.max() * 1.05, 200)
    ax.plot(uu, [fixed_bed_dp(x, eps, height, gas) for x in uu], "-",
            label=f"Beetstra fixed bed, own bed (eps {eps:.3f}, H {height * 1e3:.1f} mm)")
    ax.plot(uu, [series_dp(x, result["layer_voidages"], result["layer_height_m"], gas) for x in uu], "-", color="C4",
            label="Beetstra fixed bed, the bed's own layers in series")
    ax.plot(uu, [fixed_bed_dp(x, 0.40, 0.030, gas) for x in uu], "--", label="Beetstra fixed bed, eps 0.40, H 30 mm")
    ax.axhline(w_over_a, color="grey", ls=":", label=f"W/A = {w_over_a:.1f} Pa")
    if math.isfinite(result.get("plateau_pa", float("nan"))):
        ax.axhline(result["plateau_pa"], color="C3", ls="-.", label=f"plateau {result['plateau_pa']:.1f} Pa")
    if math.isfinite(result.get("umf_m_s", float("nan"))):
        ax.axvline(result["umf_m_s"], color="C2", ls=":", label=f"U_mf = {result['umf_m_s']:.3f} m/s")
    ax.set_ylim(0, 1.3 * max(w_over_a, dp.max()))
    ax.set_xlabel("superficial velocity U [m/s]")
    ax.set_ylabel("bed pressure drop [Pa]")
    ax.legend(fontsize=7)
    fig.savefig(png, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
