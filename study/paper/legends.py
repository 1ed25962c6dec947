"""Titles and column legends of the paper study's tables (issue 28: every table describes
itself): one home for the text that ``study.tools.tables.write_rows`` puts in the CSV's ``#``
comment lines and under the Markdown table. Pure data; no imports from the study layer."""
from __future__ import annotations

_SEEDS_BOOT = ("bootstrap 95 % interval (seeds resampled, jointly with the calibration where the "
               "check depends on it; study.paper.validation.bootstrap)")
_T = "Student-t 95 % interval of the seed mean (study.tools.tables.mean_interval; empty below 2 seeds)"
_DISC_RHO = "disc density rho (material.density, kg/m3), not the bulk density"

TABLES = {
    "predictions": (
        "Predictions of the paper study: the checks that could have failed, value with its "
        "bootstrap 95 % interval against its target",
        {"check": "what is compared (figure, quantity, seed role)",
         "could_fail": "yes: the check was free to fail; no: a fitted parameter forces it (see why)",
         "independent": "whether the check counts as a datum of its own",
         "why": "why it could or could not fail",
         "value": "measured value (units in unit); speeds at the headline route's alpha and disc density rho",
         "ci_low": "low end of the " + _SEEDS_BOOT, "ci_high": "high end of the same interval",
         "unit": "unit of value, ci_low, ci_high and target", "target": "what the paper reports or the check requires",
         "passed": "whether value meets the target within the check's tolerance"}),
    "cycle_convention": (
        "Cycle convention, per reading and seed: the 2L/c and 4L/c readings of the paper's period",
        {"reading": "cycle reading of the calibration (2L/c or 4L/c)", "seed": "packing seed",
         "alpha": "bond half-width alpha of the reading's calibration (1)",
         "density_kg_m3": _DISC_RHO + ", of the reading's calibration",
         "speed_4Lf_m_s": "speed the reading gives the paper's frequency (m/s)",
         "pulse_s": "pulse length fitted to Fig. 7c (s)",
         "fig5c_faster_share": "Fig. 5c: share of discs faster than the boundary at the end of the pulse (1)",
         "fig8_first_extremum_s": "Fig. 8: time of the first top-velocity extremum (s; paper 26 us)"}),
    "cycle_convention_summary": (
        "Cycle convention per reading: means over seeds (no interval; standard deviations over seeds)",
        {"reading": "cycle reading (2L/c or 4L/c)", "n_seeds": "seeds in the mean",
         "density_kg_m3": _DISC_RHO, "pulse_us": "pulse length fitted to Fig. 7c, seed mean (us)",
         "pulse_std_us": "its standard deviation over seeds (us)",
         "fig5c_faster_share": "Fig. 5c share of discs faster than the boundary, seed mean (1)",
         "fig5c_most_faster": "whether that share is above one half",
         "fig8_first_extremum_us": "Fig. 8 first top-velocity extremum, seed mean (us)",
         "fig8_first_extremum_std_us": "its standard deviation over seeds (us)",
         "fig8_vs_paper_26us": "seed mean / 26 us - 1", "fits": "whether the reading fits both times"}),
    "sensitivity": (
        "Sensitivity of the paper study to its modelling choices: seed mean and standard deviation "
        "per choice and value (no interval)",
        {"choice": "modelling choice varied", "value": "its value (units in unit)", "unit": "unit of value",
         "quantity": "quantity measured", "mean": "mean over the seeds with a value (units in quantity_unit)",
         "std": "standard deviation over those seeds", "n": "seeds with a value",
         "quantity_unit": "unit of mean and std"}),
    "alpha_scan": (
        "Alpha scan of the calibration: seed means (modal estimator) against the bond half-width alpha",
        {"alpha": "bond half-width alpha (1)",
         "ratio_12_11": "seed mean of c(Fig. 12) / c(Fig. 11), rho-free (1)",
         "fig8_speed_rho2400": "seed mean of c(Fig. 8) at disc density rho = 2400 kg/m3 (m/s)"}),
    "effective_medium": (
        "Effective medium of the periodic cells per bond cut-off and intact fraction: seed means "
        "with Student-t 95 % intervals",
        {"cutoff_R": "bond cut-off gap (in disc radii R)", "intact_fraction": "share of bonds intact (1)",
         "n_seeds": "cells (seeds) in the means", "n_wrapping": "cells whose bond network wraps both directions",
         "bond_modulus_Pa": "bond modulus E (Pa)",
         "z": "z: coordination 2 B / N over every disc, seed mean",
         "z_cluster": "coordination of the wrapping cluster, seed mean",
         "z_mech": "z_mech: bonds per disc on the load-bearing backbone (no dead ends), seed mean",
         "C22": "relaxed (non-affine) modulus C22 of the cell (Pa), seed mean",
         "C22_affine": "affine modulus C22 (Pa), seed mean",
         "G": "relaxed shear modulus C33 (Pa), seed mean", "G_affine": "affine shear modulus (Pa), seed mean",
         "ratio_C22": "C22 / C22_affine (1), seed mean", "ratio_G": "G / G_affine (1), seed mean",
         "c_P": "P speed sqrt(C22 / rho_cell) (m/s), rho_cell the bulk density (disc density x area fraction)",
         "c_P_affine": "sqrt(C22_affine / rho_cell) (m/s)",
         "_ci_low / _ci_high": _T}),
    "effective_medium_fit": (
        "Threshold-law fit M / E = slope (z - z_c) per intact fraction, modulus and coordination, "
        "with seed-bootstrap 95 % intervals",
        {"intact_fraction": "share of bonds intact (1)", "modulus": "fitted modulus over the bond modulus",
         "coordination": "coordination the law uses: z (all discs) or z_mech (backbone)",
         "z_c": "fitted threshold coordination", "z_c_ci_low": "2.5 % percentile of the seed bootstrap "
         "(empty below 20 finite draws)", "z_c_ci_high": "97.5 % percentile",
         "slope": "fitted slope (1)", "slope_ci_low": "2.5 % percentile of the seed bootstrap",
         "slope_ci_high": "97.5 % percentile", "r2": "coefficient of determination",
         "n_points": "(cell, cut-off) points in the fit", "n_groups": "seeds (resampled as groups)"}),
    "size_convergence": (
        "Size convergence: wave speed seed means per figure, length, width and estimator, "
        "with Student-t 95 % intervals",
        {"figure": "figure number in Trent (1989)", "length_m": "column length, or cell height for c_inf_cell (m)",
         "width_m": "column or cell width (m)", "n_seeds": "seeds with a speed",
         "estimator": "wave-speed estimator (c_inf_cell: the periodic cells' material speed)",
         "mean_m_s": "seed mean of the speed (m/s), at the study's alpha and disc density rho",
         "ci_low_m_s": "low end of the " + _T, "ci_high_m_s": "high end of the same interval"}),
    "comparison": (
        "DEM against continuum per paper case: speeds (m/s), misfits and fitted moduli",
        {"figure": "figure number in Trent (1989)",
         "c_dem": "DEM speed, seed mean of the modal estimator, paper's length convention (m/s)",
         "c_dem_acoustic": "c_dem on the acoustic length (m/s)", "c_static": "static speed sqrt(M_static / rho_eff), bulk density (m/s)",
         "c_fem": "FEM twin's resonance speed (m/s)",
         "c_eq3_bond": "the paper's own comparison: Eq. 3 speed of the bond material at nu 0.18, rho 2400 kg/m3 (m/s), not the DEM's density",
         "c_eq3_fitted": "Eq. 3 speed of the fitted E_fit, nu_fit, rho_eff (m/s)",
         "misfit": "normalised RMS misfit of the region velocities DEM vs FEM (1)",
         "misfit_first_transit": "the same over the first transit only (1)",
         "ratio_dem_static": "c_dem_acoustic / c_static", "ratio_fem_static": "c_fem / c_static",
         "ratio_eq3_bond_dem": "c_eq3_bond / c_dem: mixes two densities (Eq. 3 at 2400 kg/m3, the DEM at its own); "
                               "c_eq3_fitted compares at one density (rho_eff)",
         "M_static": "static column modulus M = C22 of the homogenised packing (Pa), seed mean", "M_dynamic": "rho_eff c_dem_acoustic^2 (Pa)",
         "E_fit": "Young's modulus of the fitted isotropic continuum (Pa)", "nu_fit": "its Poisson ratio (1)",
         "rho_eff": "bulk density rho_eff = particle mass / sample area (kg/m3), not the disc density",
         "anisotropy": "|C - C_iso| / |C| of the static moduli' isotropic fit, seed mean (1)",
         **{f"arrival_dt_r{k}_us": f"FEM minus DEM first-arrival time in band {k} (us)" for k in range(1, 7)}}),
    "fem_convergence": (
        "FEM dispersion error against the element size, with the observed order",
        {"h_m": "element size h (m)", "phase_speed_error": "relative phase-speed error c_measured / c - 1 of the FEM column (1)",
         "observed_order": "observed order of convergence between this and the previous size"}),
}


def describe(name: str, columns=None) -> dict:
    """``title=`` and ``legend=`` for :func:`study.tools.tables.write_rows`: the legend restricted to
    ``columns`` (all if None), in their order; ``*_ci_low``/``*_ci_high`` columns without an entry
    of their own fall back on the ``_ci_low / _ci_high`` entry."""
    title, legend = TABLES[name]
    if columns is None:
        return {"title": title, "legend": dict(legend)}
    out = {}
    for c in columns:
        if c in legend:
            out[c] = legend[c]
        elif c.endswith(("_ci_low", "_ci_high")) and "_ci_low / _ci_high" in legend:
            base = c.rsplit("_ci_", 1)[0]
            out[c] = f"{'low' if c.endswith('low') else 'high'} end of the {base} " + legend["_ci_low / _ci_high"]
    return {"title": title, "legend": out}
