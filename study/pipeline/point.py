"""One sweep point (parameters + seed): validity, DEM run, wave-speed estimators, quasi-static
moduli with the affine bound, the FEM twin and the DEM-FEM comparison, as one small Dataset.

A point whose network is not rigid (``study.tools.validity``) gets NaN for every speed, modulus and
misfit, ``valid = 0`` and the reason in ``invalid_reason`` and the ``warning`` attribute; the
DEM and FEM are then not run. The FEM twin uses a coarse mesh (``fem.mesh_size``, 1 mm by
default, about 14 elements per 14 mm pulse wavelength at the slowest sweep speeds): it is
there to check the homogenised continuum against the DEM point by point, not to converge;
``results/continuum/convergence.png`` gives its dispersion error against h (second order,
~1 % at 1 mm for a 50 us pulse).
"""
from __future__ import annotations

import json
import math
import sys
import time

import numpy as np

from study.tools.estimators import ESTIMATORS


def _scalar(v, units, long_name):
    return ((), v, {"units": units, "long_name": long_name})


def p_wave_modulus(E, nu):
    """M_Eq3 = E (1 - nu) / ((1 + nu)(1 - 2 nu)), Pa: the P-wave modulus behind Eq. 3
    (c_Eq3 = sqrt(M_Eq3 / rho))."""
    return float(E) * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))


def admissibility(pos, width, bonds, radius, alpha) -> dict:
    """alpha_max of a built bond network (dem.cement), the share of adjacent bond pairs whose
    cement overlaps at ``alpha`` (NaN: no disc has two bonds), and ``admissible`` = alpha <= alpha_max (a bool)."""
    from dem import cement
    amax = cement.network_alpha_max(pos, width, bonds.i, bonds.j, radius)
    share = cement.network_overlap_fraction(pos, width, bonds.i, bonds.j, radius, alpha)
    return {"alpha_max": float(amax), "overlap_share": float(share),
            "admissible": bool(alpha <= amax)}


def run_point(raw: dict, min_rigid_fraction=0.9, fem=None, headline="modal", log=None, dynamics=True,
              modal_speed=True, moduli=True):
    """Everything measured at one point; ``raw`` is the point's (unresolved) run config,
    ``fem`` = {"enabled", "mesh_size"}. ``dynamics=False``: no time integration (only the
    mode-based speeds, the moduli and validity; the FEM twin needs the DEM run and is skipped);
    ``modal_speed``: whether to compute the mode-based speeds (line_modes and modal),
    ``moduli``: the moduli (the FEM twin needs them)."""
    import xarray as xr

    from continuum.elastic import eq3_speed
    from continuum.run import run as fem_run
    from common import provenance
    from dem import homogenise
    from dem.config import resolve
    from dem.simulate import build, run

    from study.tools import modal, validity
    from study.tools.compare import compare
    from study.tools.link import fem_config
    from study.tools.measure import measure
    from study.tools.moduli import moduli_of
    from study.paper.facts import NU_EQ3, RHO_EQ3
    log = log or (lambda m: print(m, file=sys.stderr, flush=True))
    fem = {"enabled": True, "mesh_size": 1e-3, **(fem or {})}
    t0 = time.perf_counter()
    cfg = resolve(raw)
    cfg["output"]["progress"] = False
    cfg["output"]["snapshots"] = []
    model, state = build(cfg)
    rec = validity.assess(model, state, min_rigid_fraction)
    nan = math.nan
    speed = {k: nan for k in ESTIMATORS}
    unc = {k: nan for k in ESTIMATORS}
    errors = {}
    mod = {"C11": nan, "C22": nan, "C33": nan, "C12": nan, "anisotropy": nan, "M_affine": nan,
           "rho_eff": nan, "c_static": nan, "E_fit": nan, "nu_fit": nan}
    cmp = {"c_fem": nan, "c_fem_uncertainty": nan, "c_eq3_fitted": nan, "misfit": nan,
           "misfit_first_transit": nan, "c_dem_acoustic": nan}
    E_bond = float(cfg["bonds"]["modulus"])
    nu_bond = float(cfg["bonds"].get("poisson", NU_EQ3))
    # Eq. 3 at one density: the DEM column's long-wavelength speed is sqrt(C22 / rho_bulk), with
    # rho_bulk = particle mass / sample area (dem.homogenise.effective_moduli's rho_eff, the disc
    # density x the area fraction of the packing), so Eq. 3 is evaluated at that same rho
    rho_bulk = float(model.mass.sum() / homogenise.cell_area(state.pos, model.radius, model.width))
    eq3_bulk = float(eq3_speed(E_bond, nu_bond, rho_bulk))
    M_eq3 = p_wave_modulus(E_bond, nu_bond)
    adm = admissibility(state.pos, model.width, model.bonds, model.radius, float(cfg["bonds"]["alpha"]))
    if not adm["admissible"]:
        log(f"WARNING {cfg['name']}: inadmissible: alpha {float(cfg['bonds']['alpha']):.3g} > alpha_max "
            f"{adm['alpha_max']:.3g} of the network ({100 * adm['overlap_share']:.1f} % of adjacent bond pairs share cement)")
    dissipated = nan
    runner_up = nan
    if not rec["valid"]:
        log(f"WARNING {cfg['name']}: not a rigid network, speeds are NaN: {rec['reason']}")
    else:
        # the linear analyses use the initial state; the run then moves the discs
        if modal_speed:
            m = modal.column_speed(model, state)
            speed["modal"], unc["modal"] = m["speed"], m["uncertainty"]
            try:
                ln = modal.line_speed(model, state)
                speed["line_modes"], unc["line_modes"] = ln["speed"], ln["uncertainty"]
                runner_up = ln["runner_up_ratio"]
            except ValueError as exc:
                errors["line_modes"] = str(exc)
        if moduli:
            r = moduli_of(model, state)
            aff = moduli_of(model, state, affine=True)
        if dynamics:
            ds = run(model, state)
            for k, e in measure(ds).items():
                speed[k], unc[k] = e.value, e.uncertainty
                if "error" in e.info:
                    errors[k] = e.info["error"]
            w = float(ds["energy_work_boundary"].values[-1])
            dissipated = float(ds["energy_dissipated_damping"].values[-1]) / w if w > 0 else nan
    if rec["valid"] and moduli:
        C = r["C"]
        mod.update(C11=float(C[0, 0]), C22=float(C[1, 1]), C33=float(C[2, 2]), C12=float(C[0, 1]),
                   anisotropy=r["anisotropy"], M_affine=float(aff["C"][1, 1]), rho_eff=r["rho_eff"],
                   c_static=r["c_static"], E_fit=r["E"], nu_fit=r["nu"])
        if not r["M"] > 0:
            # rigid but carries no load along the column: no continuum twin exists
            rec.update(valid=False, reason=f"quasi-static modulus C22 = {r['M']:.3g} Pa is not positive")
            speed = {k: nan for k in ESTIMATORS}
            unc = dict(speed)
            log(f"WARNING {cfg['name']}: {rec['reason']}, speeds are NaN")
        elif fem["enabled"] and dynamics:
            moduli_ds = homogenise.to_dataset(r, model.cfg)
            ds.attrs["config_json"] = json.dumps(model.cfg)
            fcfg = fem_config([ds], moduli_ds, fem["mesh_size"])
            fcfg["snapshots"] = {"times": []}
            fds = fem_run(fcfg)
            sp = xr.Dataset({"wave_speed": ("estimator", [speed[headline]])},
                            coords={"estimator": [headline]})
            row, _ = compare(0, [ds], sp, moduli_ds, fds, headline)
            cmp.update({k: float(row[k]) for k in cmp})
    wall = time.perf_counter() - t0
    est_attrs = {"units": "1", "long_name": "wave-speed estimator"}
    out = xr.Dataset(
        {"wave_speed": ("estimator", [speed[k] for k in ESTIMATORS],
                        {"units": "m s-1", "long_name": "DEM longitudinal wave speed (paper's length convention)"}),
         "wave_speed_uncertainty": ("estimator", [unc[k] for k in ESTIMATORS],
                                    {"units": "m s-1", "long_name": "uncertainty of the wave speed: one sigma; line_modes: identification range (docs/wavespeed.md)"}),
         "line_runner_up_ratio": _scalar(runner_up, "1",
                                         "second-strongest / dominant free-surface line amplitude (modes)"),
         "C11": _scalar(mod["C11"], "Pa", "quasi-static stiffness C11 (across the column)"),
         "C22": _scalar(mod["C22"], "Pa", "quasi-static stiffness C22 (along the column, P-wave modulus M)"),
         "C33": _scalar(mod["C33"], "Pa", "quasi-static shear stiffness C33"),
         "C12": _scalar(mod["C12"], "Pa", "quasi-static stiffness C12"),
         "anisotropy": _scalar(mod["anisotropy"], "1", "|C - C_iso| / |C| of the isotropic fit"),
         "C22_affine": _scalar(mod["M_affine"], "Pa", "affine (Voigt) bound of C22: every disc follows the strain"),
         "rho_eff": _scalar(mod["rho_eff"], "kg m-3", "particle mass per sample area"),
         "static_speed": _scalar(mod["c_static"], "m s-1", "quasi-static P-wave speed sqrt(C22 / rho_eff)"),
         "fem_speed": _scalar(cmp["c_fem"], "m s-1", "resonance speed of the homogenised FEM twin (acoustic length)"),
         "fem_speed_uncertainty": _scalar(cmp["c_fem_uncertainty"], "m s-1", "one-sigma uncertainty of fem_speed"),
         "dem_speed_acoustic": _scalar(cmp["c_dem_acoustic"], "m s-1",
                                       "headline DEM speed rescaled to the acoustic length (as the FEM)"),
         "eq3_speed_bond": _scalar(eq3_speed(E_bond, NU_EQ3, RHO_EQ3), "m s-1",
                                   "the paper's own comparison: Eq. 3 speed of the bond material at "
                                   "nu 0.18, rho 2400 kg/m3 (not at the DEM's density)"),
        "eq3_speed_bulk": _scalar(eq3_bulk, "m s-1",
                                  "Eq. 3 speed of the bond material (E = bonds.modulus, nu = bonds.poisson) "
                                  "at the DEM column's bulk density bulk_density, the density of the DEM speed"),
        "bulk_density": _scalar(rho_bulk, "kg m-3",
                                "bulk density of the column: particle mass per sample area (disc density x area fraction)"),
        "C22_over_M_eq3": _scalar(mod["C22"] / M_eq3, "1",
                                  "density-free C22 / M_Eq3, M_Eq3 = E (1 - nu) / ((1 + nu)(1 - 2 nu)) of the bond material"),
        "alpha_max": _scalar(adm["alpha_max"], "1",
                             "largest bond half-width at which no two bonds of a disc share cement (dem.cement)"),
        "cement_overlap_share": _scalar(adm["overlap_share"], "1",
                                        "share of angularly adjacent bond pairs whose cement overlaps at the point's alpha"),
        "admissible": _scalar(adm["admissible"], "1",
                              "True if the point's alpha <= alpha_max of its bond network (no shared cement)"),
         "eq3_speed_fitted": _scalar(cmp["c_eq3_fitted"], "m s-1",
                                     "Eq. 3 speed with the fitted E, nu and rho_eff"),
         "misfit": _scalar(cmp["misfit"], "1", "DEM-FEM normalised RMS misfit of the region histories"),
         "misfit_first_transit": _scalar(cmp["misfit_first_transit"], "1",
                                         "DEM-FEM misfit over the first transit (pulse, top, return)"),
         "dissipated_fraction": _scalar(dissipated, "1",
                                        "share of the boundary work dissipated by damping at t_end"),
         "bond_count": _scalar(rec["n_bonds"], "1", "number of bonds"),
         "coordination": _scalar(rec["coordination"], "1", "mean coordination number 2 B / N"),
         "mechanical_coordination": _scalar(rec["mechanical_coordination"], "1",
                                            "bonds per disc on the load-bearing backbone (spanning cluster without dead ends)"),
         "detached": _scalar(rec["detached"], "1", "discs with no bond"),
         "clusters": _scalar(rec["clusters"], "1", "bonded clusters (two or more discs)"),
         "spanning": _scalar(int(rec["spanning"]), "1", "1 if a bonded cluster joins the driven layer to the free surface"),
         "rigid_fraction": _scalar(rec["rigid_fraction"], "1", "share of the discs on the spanning cluster"),
         "floppy_modes": _scalar(rec["floppy_modes"], "1", "zero modes of the spanning cluster with the driven layer held"),
         "valid": _scalar(int(rec["valid"]), "1", "1 if the network is rigid and speeds are reported"),
         "invalid_reason": _scalar(rec["reason"], "1", "why the point has no speed (empty if valid)"),
         "estimator_errors": _scalar(np.array("; ".join(f"{k}: {v}" for k, v in errors.items()), dtype=object), "1",
                                     "why an estimator of a valid point gave no speed (empty: every one did)"),
         "bond_modulus": _scalar(E_bond, "Pa", "bond material Young's modulus used"),
         # named apart from the dimensions a sweep over bonds.alpha or material.density makes
         # (alpha, density), so that both stay in sweep.nc (study.pipeline.collect.dim_names)
         "disc_density": _scalar(float(cfg["material"]["density"]), "kg m-3",
                                 "disc density used at the point (material.density)"),
         "bond_alpha": _scalar(float(cfg["bonds"]["alpha"]), "1",
                               "bond half-width alpha used at the point (bonds.alpha)"),
         "wall_time": _scalar(wall, "s", "wall time of the point"),
         },
        coords={"estimator": ("estimator", list(ESTIMATORS), est_attrs)})
    out.attrs.update(code_version=provenance.code_version(), config_json=json.dumps(cfg, sort_keys=True),
                     estimator_errors="; ".join(f"{k}: {v}" for k, v in errors.items()),
                     warning=rec["reason"])
    return out
