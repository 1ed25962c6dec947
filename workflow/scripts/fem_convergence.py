"""Snakemake: dispersion error of the FEM against the mesh size, with its observed order."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from continuum.verify import convergence_study, observed_order
from dem import plots
from study.paper.legends import describe
from study.tools.tables import write_rows

h, err = convergence_study()
order = observed_order(h, err)
write_rows([{"h_m": float(a), "phase_speed_error": float(b),
                   "observed_order": float(o) if k else float("nan")}
                  for k, (a, b, o) in enumerate(zip(h, err, np.r_[np.nan, order]))],
                 snakemake.output.csv, str(Path(snakemake.output.csv).with_suffix(".md")),
                 **describe("fem_convergence"))
fig = Figure(figsize=(3.5, 2.6), layout="constrained")
ax = fig.add_subplot()
ax.loglog(np.asarray(h) * 1e3, np.abs(err), "o-", label="P1, lumped mass, central differences")
ax.loglog(np.asarray(h) * 1e3, np.abs(err[0]) * (np.asarray(h) / h[0]) ** 2, "k--", lw=0.7,
          label="second order")
ax.set_xlabel("element size h (mm)", fontsize=7)
ax.set_ylabel("relative phase-speed error", fontsize=7)
ax.tick_params(labelsize=6)
ax.legend(fontsize=6, frameon=False)
ax.set_title(f"FEM dispersion; observed orders {', '.join(f'{o:.2f}' for o in order)}", fontsize=7)
plots.save(fig, str(Path(snakemake.output.png).with_suffix("")))
