"""The run-output schema shared by DEM (``dem.simulate``) and FEM (``continuum.run``) runs.

Every run Dataset holds, with ``units`` and ``long_name``:

=====================  ==============  ======  ============================================
variable               dims            units   meaning
=====================  ==============  ======  ============================================
``time``               time            s       output times
``region``             region          1       probe band number, 1 = driven bottom .. n
``vy``, ``vx``         time, region    m s-1   band-averaged velocity
``region_y_lo/_hi``    region          m       band bounds (initial positions)
``region_height``      region          m       mean initial height of the band's mass
``region_count``       region          1       particles (DEM) or mesh nodes (FEM) in the band
``energy_kinetic_translational`` time  J m-1   translational kinetic energy
``energy_strain``      time            J m-1   strain energy (DEM: bonds and contacts)
``energy_work_boundary`` time          J m-1   work done by the driven boundary
``energy_total``       time            J m-1   energy balance (constant up to round-off)
=====================  ==============  ======  ============================================

Geometry: a DEM run carries its particles (``y0``, ``radius``, ``driven_set``) and is driven
at the driven layer's centre line; a FEM run is driven at y = 0 and is ``geometry.L`` long.
"""
from __future__ import annotations

RUN_VARIABLES = {
    "vy": ("time", "region"), "vx": ("time", "region"),
    "region_y_lo": ("region",), "region_y_hi": ("region",), "region_height": ("region",),
    "region_count": ("region",), "energy_kinetic_translational": ("time",),
    "energy_strain": ("time",), "energy_work_boundary": ("time",), "energy_total": ("time",),
}


def check_run(ds) -> None:
    """ValueError naming the first variable of the shared schema that is missing or misshaped."""
    for name, dims in RUN_VARIABLES.items():
        if name not in ds:
            raise ValueError(f"run dataset: variable {name!r} missing; the shared run schema needs "
                             f"{sorted(RUN_VARIABLES)} (study.tools.runschema)")
        if tuple(ds[name].dims) != dims:
            raise ValueError(f"run dataset: {name!r} has dims {ds[name].dims}, need {dims}")
        for key in ("units", "long_name"):
            if key not in ds[name].attrs:
                raise ValueError(f"run dataset: {name!r} has no {key!r} attribute")
    reg = ds["region"].values
    if reg.dtype.kind not in "iu" or list(reg) != list(range(1, reg.size + 1)):
        raise ValueError(f"run dataset: region coordinate {list(reg)}; need the integers 1..n")


def is_particle_run(ds) -> bool:
    return all(k in ds for k in ("y0", "radius", "driven_set"))


def drive_height(ds) -> float:
    """Height (m) of the line where the prescribed velocity acts."""
    if is_particle_run(ds):
        driven = ds["driven_set"].values >= 0
        return float(ds["y0"].values[driven].mean()) if driven.any() else 0.0
    return 0.0


def sample_length(ds) -> float:
    """The length L the estimators use: the paper's sample length for a DEM run (bottom of
    the lowest disc to the top of the highest), the column length for a FEM run."""
    if is_particle_run(ds):
        from dem.system import span
        return span(ds["y0"].values, ds["radius"].values)
    return float(ds.attrs["geometry.L"])


def acoustic_length(ds) -> float:
    """Free surface to the driven line (m)."""
    if is_particle_run(ds):
        y, r = ds["y0"].values, ds["radius"].values
        return float((y + r).max() - drive_height(ds))
    return float(ds.attrs["geometry.L"])
