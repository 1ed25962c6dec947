"""One run of the study: a case config (a figure or sweep point with alpha, rho and a seed),
the DEM run with its mode-based speeds (the dominant line ``line_speed``, the headline, and the
modal band mean ``modal_speed``), and the lengths the estimators use.

Speeds use the paper's length convention: L = sample length (bottom of the lowest disc to
the top of the highest, 32 mm), as in "the wave must travel 64 mm for a complete cycle".
The fixed end is really the driven layer's centre line about one radius higher, so the
acoustic length (``study.tools.runschema.acoustic_length``) is ~3 % shorter; it is recorded beside it.
"""
from __future__ import annotations

from common.config import merge
from dem.config import resolve


def case_config(raw: dict, alpha: float | None, rho: float | None, seed: int,
                assembly_csv: str | None = None) -> dict:
    """A resolved run config: ``raw`` with alpha, rho (None: keep raw's) and a seed."""
    over = {"name": f"{raw.get('name', 'run')}_seed{seed}", "seed": int(seed)}
    if rho is not None:
        over["material"] = {"density": float(rho)}
    if alpha is not None:
        over["bonds"] = {"alpha": float(alpha)}
    cfg = merge(raw, over)
    if assembly_csv is not None:
        cfg["assembly"] = {"source": "csv", "csv": {"path": str(assembly_csv)}}
    return resolve(cfg)


def run_case(cfg: dict):
    """Build, take the mode-based speeds of the linearised column (before the run moves the
    discs), run; one Dataset."""
    from dem.simulate import build, run

    from study.tools import modal
    model, state = build(cfg)
    m = modal.column_speed(model, state)
    try:
        line = modal.line_speed(model, state)
        line_error = ""
    except ValueError as exc:           # e.g. a drive that is not a translation of the layer
        nan = float("nan")
        line = {"speed": nan, "uncertainty": nan, "frequency": nan, "runner_up_ratio": nan,
                "runner_up_speed": nan}
        line_error = str(exc)
    ds = run(model, state)
    scalar = lambda v, u, ln: ((), float(v), {"units": u, "long_name": ln})
    ds["modal_speed"] = scalar(m["speed"], "m s-1", "modal band-mean speed 4 L f of the fixed-free column")
    ds["modal_speed_uncertainty"] = scalar(m["uncertainty"], "m s-1",
                                           "effective-mass-weighted spread of the fundamental band, times 4 L")
    ds["modal_frequency"] = scalar(m["frequency"], "Hz", "fundamental frequency (effective-mass-weighted band)")
    ds["modal_mass_fraction"] = scalar(m["mass_fraction"], "1",
                                       "share of the vertical mass in the fundamental band")
    ds["line_speed"] = scalar(line["speed"], "m s-1",
                              "dominant-line speed 4 L f_line of the free-surface velocity (from the modes)")
    ds["line_speed_uncertainty"] = scalar(line["uncertainty"], "m s-1",
                                          "4 L x largest distance to a line of >= 0.5 x the dominant amplitude")
    ds["line_frequency"] = scalar(line["frequency"], "Hz", "frequency of the dominant free-surface line")
    ds["line_runner_up_ratio"] = scalar(line["runner_up_ratio"], "1",
                                        "amplitude of the second-strongest line / the dominant's")
    ds["line_runner_up_speed"] = scalar(line["runner_up_speed"], "m s-1",
                                        "4 L f of the second-strongest free-surface line")
    if line_error:
        ds.attrs["line_error"] = line_error
    return ds
