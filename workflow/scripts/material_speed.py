"""Snakemake: collect the ladder and the column checks -> material_speed.{csv,md,nc}, column_check.{csv,md}."""
import json
import os
import sys

from common.io import write_netcdf
from study.paper import column_check as cc
from study.paper import material as mt

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
out = snakemake.output
spec = dict(snakemake.params.spec)
cells = [json.load(open(p)) for p in snakemake.input.cells]
cols = [json.load(open(p)) for p in snakemake.input.columns]
seam = json.load(open(snakemake.input.seam))
ar = {(p["alpha"], p["density"], p["alpha_density_source"]) for p in cells + cols + [seam]}
if len(ar) != 1:
    raise ValueError(f"material: the parts were made with different (alpha, density, source) {sorted(ar)}; "
                     "delete the stale material/*.json and rerun")
alpha, rho, source = ar.pop()
SPEED_TITLE = "Material speed of the paper's microstructures"
CHECK_TITLE = "Static column check of the material speed"
rows = mt.speed_rows(cells, spec["tolerance"])
write_netcdf(mt.speed_dataset(cells, spec), out.nc, overwrite=True)
sizes = ", ".join(f"{1e3 * p['size']:g} mm ({len(p['seeds'])} seeds)" for p in sorted(cells, key=lambda p: p["size"]))
note = (f"Square doubly periodic cells of the column generator's packing, relaxed (non-affine) moduli; "
        f"alpha = {alpha:.4f}, disc density rho = {rho:.0f} kg/m3 ({source}). Ladder: {sizes}; the largest size is what "
        f"these numbers stand on unless a size is marked converged (change < {100 * spec['tolerance']:g} % "
        f"per doubling and 95 % intervals within +-{100 * spec['tolerance']:g} %). docs/material_speed.md.")
mt.write_csv(rows, mt.SPEED_COLUMNS, out.csv, SPEED_TITLE, mt.SPEED_LEGEND, [note])
fmt = {"cell_size_m": "g", "c_P_m_s": ".0f", "c_P_low_m_s": ".0f", "c_P_high_m_s": ".0f", "c_S_m_s": ".0f",
       "c_S_low_m_s": ".0f", "c_S_high_m_s": ".0f", "c_P_x_m_s": ".0f", "n_discs_mean": ".0f",
       "C11_Pa": ".3e", "C22_Pa": ".3e", "C33_Pa": ".3e", "C12_Pa": ".3e", "rho_wave_kg_m3": ".0f",
       "wrapping_probability": ".2f", "c_P_change_per_doubling": "+.3f", "c_P_half_width_rel": ".3f",
       "seam_excess_mean": "+.3f", "seam_excess_low": "+.3f", "seam_excess_high": "+.3f"}
show = ("figure", "cell_size_m", "n_discs_mean", "n_seeds", "seeds_without_cell", "c_P_m_s", "c_P_low_m_s", "c_P_high_m_s",
        "c_S_m_s", "c_S_low_m_s", "c_S_high_m_s", "c_P_x_m_s", "C11_Pa", "C22_Pa", "C33_Pa",
        "wrapping_probability", "c_P_change_per_doubling", "c_P_half_width_rel", "seam_excess_mean",
        "seam_excess_low", "seam_excess_high", "status")
with open(out.md + ".tmp", "w") as fh:
    fh.write(mt.markdown_table(rows, show, mt.SPEED_LEGEND, SPEED_TITLE,
                               note, fmt))
    srows = mt.seam_rows(seam)
    sfmt = {"cell_size_m": "g", "c_P_short_m_s": ".0f", "c_P_tall_m_s": ".0f", "ratio": ".4f",
            "ratio_low": ".4f", "ratio_high": ".4f", "seam_excess_short": "+.3f", "seam_excess_tall": "+.3f"}
    fh.write("\n" + mt.markdown_table(srows, mt.SEAM_COLUMNS, mt.SEAM_LEGEND,
                                      "Seam check: a cell twice as tall, cut from the same deposit",
                                      f"{len(seam['seeds'])} deposits of width {1e3 * seam['size']:g} mm (seeds "
                                      f"{seam['seeds'][0]}..{seam['seeds'][-1]}).", sfmt).replace("# Seam", "## Seam", 1))
os.replace(out.md + ".tmp", out.md)
crows = cc.check_rows(cols, rows)
cnote = (f"Columns clamped at the driven layer (the lowest 20 x W/47 mm discs), free top, periodic sides; "
         f"c = L sqrt(m / (3 r^T M K^-1 M r)), one sparse solve per column; alpha = {alpha:.4f}, "
         f"disc density rho = {rho:.0f} kg/m3 ({source}). Compared with the cells' material speed at the size named "
         f"in cell_size_m. docs/material_speed.md.")
mt.write_csv(crows, cc.CHECK_COLUMNS, out.check_csv, CHECK_TITLE, cc.CHECK_LEGEND, [cnote])
cfmt = {"length_m": "g", "width_factor": "g", "width_m": "g", "cell_size_m": "g", "n_discs_mean": ".0f",
        **{k: ".0f" for k in cc.CHECK_COLUMNS if k.endswith("_m_s")},
        "static_over_cell": ".3f", "static_over_cell_low": ".3f", "static_over_cell_high": ".3f",
        "excess_length_m": ".4f", "static_over_same_width": ".3f", "static_over_same_width_low": ".3f", "static_over_same_width_high": ".3f"}
with open(out.check_md + ".tmp", "w") as fh:
    fh.write(mt.markdown_table(crows, cc.CHECK_COLUMNS, cc.CHECK_LEGEND, CHECK_TITLE,
                               cnote, cfmt))
os.replace(out.check_md + ".tmp", out.check_md)
print(f"material speed: {len(rows)} rows, column check: {len(crows)} rows", flush=True)
