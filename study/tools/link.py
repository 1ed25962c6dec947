"""The homogenisation-to-continuum link: the FEM twin of a DEM test.

A FEM column with the DEM's width, its acoustic length (free surface to the driven layer's
centre line, which is where the DEM's prescribed velocity acts), the DEM's effective density
and moduli (``dem.homogenise``; M = C22, because in the laterally constrained column only the
modulus along it acts, with the isotropic fit's Poisson ratio), the same drive history and
the same probe bands (shifted by the driven layer's height).
"""
from __future__ import annotations

import json

import numpy as np

from .runschema import acoustic_length


def fem_config(runs, moduli, mesh_h=5e-4) -> dict:
    """A continuum run config reproducing the DEM test on a homogeneous column."""
    run0 = runs[0]
    dem_cfg = json.loads(run0.attrs["config_json"])
    y0, driven = run0["y0"].values, run0["driven_set"].values >= 0
    y_drive = float(y0[driven].mean())
    length = float(np.mean([acoustic_length(r) for r in runs]))
    bands = np.column_stack([run0["region_y_lo"].values, run0["region_y_hi"].values]) - y_drive
    bands = np.clip(bands, 0.0, length)
    out = dem_cfg["output"]
    tau = float(dem_cfg["drive"][0]["history"]["duration"])
    return {
        "geometry": {"W": float(run0.attrs["width"]), "L": length},
        # the column is in uniaxial strain (rollers), so only the modulus along it acts:
        # M = C22 of the (anisotropic) DEM network, with the isotropic fit's Poisson ratio
        "material": {"rho": float(moduli["rho_eff"].mean()), "M": float(moduli["M"].mean()),
                     "nu": float(moduli["nu"].mean())},
        "boundary": {"lateral": "rollers"},
        "mesh": {"h": float(mesh_h)},
        "drive": dem_cfg["drive"][0]["history"],
        "time": {"t_end": float(dem_cfg["time"]["t_end"])},
        "output": {"interval": float(out["interval"])},
        "regions": {"bands": bands.tolist()},
        # midway through the pulse, its end and twice its length (Figs. 5b, 5c of the paper)
        "snapshots": {"times": [t for t in (0.5 * tau, tau, 2.0 * tau) if t <= dem_cfg["time"]["t_end"]]},
    }
