"""The reference results of tests/test_reference.py: what is computed, stored and compared.

One case, the paper's Fig. 8 run (config/paper/fig08.yaml: 270 discs, periodic in x, elastic,
no contacts) cut to its first 300 us and recorded every 1 us:

* its region histories ``vx``, ``vy`` (time x region);
* its wave-speed table: every estimator of ``study.tools.measure.measure`` on that run (value and
  uncertainty; NaN where an estimator finds no answer in 300 us);
* the relaxed moduli of its packing: ``dem.homogenise.effective_moduli`` (the Voigt matrix C
  and the isotropic fit).

The case's config is stored with the results (with its time step fixed to the recorded one,
so that the run does not depend on how the Lanczos estimate of the critical step rounds);
the test builds from the stored config, so an edit of config/paper/ does not move the
references, only an edit of the code does. ``dt_critical`` is compared to the Lanczos
tolerance (``LANCZOS_TOL``, the ``tol`` of ``dem.system.max_eigenvalue``).

Every number is stored with its round-off floor (tests/roundoff.py): the largest change that
moving every initial position by one ulp (seeds 0 and 1) makes to it, for the histories at
each output time (running maximum over time, maximum over regions). A current number passes
if it differs from the stored one by at most FACTOR (10) times the larger of the floor stored
and the floor measured now.
"""
from __future__ import annotations

import copy
import json
import math
import platform
from pathlib import Path

import numpy as np
import xarray as xr

from tests import roundoff

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SOURCE = ROOT / "config" / "paper" / "fig08.yaml"
NAME = "fig08_short"
HISTORY_FILE = HERE / f"{NAME}.nc"
TABLE_FILE = HERE / f"{NAME}.json"
T_END, INTERVAL = 3.0e-4, 1.0e-6
HISTORIES = ("vx", "vy")
MODULI = ("C", "lambda", "mu", "M", "M_iso", "E", "nu", "rho_eff", "area", "anisotropy",
          "c_static")
LANCZOS_TOL = 1e-8      # dem.system.max_eigenvalue: eigsh(..., tol=1e-8) above 200 dofs
FLOOR_METHOD = ("round-off floor: the largest |reference - the same case with every initial "
                "position moved by one ulp (tools.verify_engine.perturb_ulp, after the bonds "
                f"are made)| over seeds {list(roundoff.SEEDS)}; for a history at each output time "
                "the running maximum over time of the maximum over regions. A current number "
                f"passes within {roundoff.FACTOR:g} x the larger of this floor and the one measured "
                "by the current code (tests/roundoff.py).")


def source_config() -> dict:
    """config/paper/fig08.yaml cut to T_END, recorded every INTERVAL, without progress bar."""
    from dem.config import load
    cfg = load(SOURCE)
    cfg["time"]["t_end"] = T_END
    cfg["output"].update(interval=INTERVAL, progress=False, snapshots=[])
    return cfg


def _builder(cfg):
    from dem import simulate
    return lambda: simulate.build(copy.deepcopy(cfg))


def _moduli(model, state):
    from dem import homogenise
    res = homogenise.effective_moduli(state.pos, model.radius, model.width, model.bonds,
                                      model.mass)
    return {k: np.asarray(res[k], dtype=float) for k in MODULI}


def _speeds(ds):
    from study.tools.measure import measure
    out = {}
    for name, est in measure(ds).items():
        out[f"{name}.value"] = float(est.value)
        out[f"{name}.uncertainty"] = float(est.uncertainty)
    return out


def _scalar_floor(ref: dict, perturbed: list) -> dict:
    return {k: float(roundoff.floor_envelope(ref[k], [p[k] for p in perturbed], timed=False)[-1])
            for k in ref}


def compute(cfg: dict, floors: bool = True) -> dict:
    """Every reference quantity of the case ``cfg`` by the current code, with its floor
    (``floors=False``: without, for a run judged on the stored floors only)."""
    from dem import simulate
    build = _builder(cfg)
    model, state = build()
    run = simulate.run(model, state)
    moduli = _moduli(*build())
    out = {"config": cfg, "time": run["time"].values, "region_height": run["region_height"].values,
           "n_steps": int(run.attrs["n_steps"]), "dt": float(run.attrs["dt"]),
           "dt_critical": float(run.attrs["dt_critical"]),
           "speeds": _speeds(run), "moduli": moduli}
    for v in HISTORIES:
        out[v] = run[v].values
    if floors:
        runs = roundoff.perturbed(build, simulate.run)
        for v in HISTORIES:
            out[f"floor_{v}"] = roundoff.floor_envelope(run[v].values, [r[v].values for r in runs])
        out["floor_speeds"] = _scalar_floor(out["speeds"], [_speeds(r) for r in runs])
        out["floor_moduli"] = _scalar_floor(moduli, roundoff.perturbed(build, _moduli))
    return out


def compare(cur: dict, ref: dict) -> list:
    """Verdicts (tests/roundoff.py) of every quantity of ``cur`` against the reference ``ref``;
    each is judged on the larger of the two floors (those of ``cur`` if it has them)."""
    V = roundoff.Verdict
    out = []
    for key in ("n_steps", "dt"):       # the run's grid: the stored config fixes dt
        same = cur[key] == ref[key]
        out.append(V(key, 0.0 if same else math.inf, 0.0, 0.0 if same else math.inf, -1, same,
                     f"{cur[key]!r}, reference {ref[key]!r}" + ("" if same else ": FAIL")))
    rel = abs(cur["dt_critical"] - ref["dt_critical"]) / ref["dt_critical"]
    out.append(V("dt_critical", rel, LANCZOS_TOL, rel / LANCZOS_TOL, -1, rel <= LANCZOS_TOL,
                 basis="Lanczos tolerance", allowed=1.0))
    scale = float(np.abs(ref["vy"]).max())          # the histories on the peak speed
    for v in HISTORIES:
        env = np.maximum(ref[f"floor_{v}"], cur.get(f"floor_{v}", 0.0))
        out.append(roundoff.judge(v, ref[v], cur[v], env, scale=scale))
    for group in ("speeds", "moduli"):
        for k, r in ref[group].items():
            if k not in cur[group]:
                out.append(V(f"{group}.{k}", math.inf, 0.0, math.inf, -1, False,
                             "missing from the current results"))
                continue
            env = max(ref[f"floor_{group}"][k], cur.get(f"floor_{group}", {}).get(k, 0.0))
            out.append(roundoff.judge(f"{group}.{k}", r, cur[group][k], np.array([env]),
                                      timed=False))
        for k in sorted(set(cur[group]) - set(ref[group])):
            out.append(V(f"{group}.{k}", math.inf, 0.0, math.inf, -1, False,
                         "new in the current results: regenerate the references"))
    return out


def _json_number(x):
    x = float(x)
    return None if math.isnan(x) else x


def _host():
    import numba
    from numba.core import config as ncfg
    import llvmlite.binding as ll
    return {"machine": platform.machine(), "processor": platform.processor() or "",
            "numba_cpu": ncfg.CPU_NAME or ll.get_host_cpu_name(), "numba": numba.__version__,
            "numpy": np.__version__, "python": platform.python_version()}


def save(res: dict, reason: str = ""):
    """Write the results (``compute``) to HISTORY_FILE and TABLE_FILE."""
    attrs = lambda u, ln: {"units": u, "long_name": ln}
    ds = xr.Dataset(
        {v: (("time", "region"), res[v], attrs("m s-1", f"region-average {v} (reference)"))
         for v in HISTORIES} |
        {f"floor_{v}": ("time", res[f"floor_{v}"],
                        attrs("m s-1", f"round-off floor of {v}: running max over time of the max "
                                       "over regions and seeds of |reference - 1-ulp perturbed|"))
         for v in HISTORIES} |
        {"region_height": ("region", res["region_height"], attrs("m", "region centre height"))},
        coords={"time": ("time", res["time"], attrs("s", "output time")),
                "region": ("region", np.arange(1, len(res["region_height"]) + 1),
                           attrs("1", "region, numbered from the driven base"))},
        attrs={"about": __doc__.split("\n\n")[0], "floor_method": FLOOR_METHOD,
               "regenerate": "python -m tests.reference.regenerate",
               "config_json": json.dumps(res["config"], sort_keys=True),
               "n_steps": res["n_steps"], "dt": res["dt"], "dt_critical": res["dt_critical"],
               "recorded_with": json.dumps(_host(), sort_keys=True), "reason": reason})
    ds.to_netcdf(HISTORY_FILE, engine="h5netcdf")
    table = {
        "about": "wave-speed table (study.tools.measure.measure) and relaxed moduli "
                 "(dem.homogenise.effective_moduli) of the case in " + HISTORY_FILE.name,
        "floor_method": FLOOR_METHOD, "regenerate": "python -m tests.reference.regenerate",
        "reason": reason, "recorded_with": _host(),
        "speeds": {k: _json_number(v) for k, v in res["speeds"].items()},
        "floor_speeds": res["floor_speeds"],
        "moduli": {k: (np.asarray(v).tolist() if np.ndim(v) else float(v))
                   for k, v in res["moduli"].items()},
        "floor_moduli": res["floor_moduli"],
    }
    TABLE_FILE.write_text(json.dumps(table, indent=1, sort_keys=False) + "\n")


def load() -> dict:
    """The stored references, in the form of ``compute``'s results."""
    with xr.open_dataset(HISTORY_FILE, engine="h5netcdf") as ds:
        ds = ds.load()
    table = json.loads(TABLE_FILE.read_text())
    out = {"config": json.loads(ds.attrs["config_json"]), "time": ds["time"].values,
           "region_height": ds["region_height"].values, "n_steps": int(ds.attrs["n_steps"]),
           "dt": float(ds.attrs["dt"]), "dt_critical": float(ds.attrs["dt_critical"]),
           "speeds": {k: math.nan if v is None else float(v) for k, v in table["speeds"].items()},
           "floor_speeds": table["floor_speeds"],
           "moduli": {k: np.asarray(v, dtype=float) for k, v in table["moduli"].items()},
           "floor_moduli": table["floor_moduli"], "attrs": dict(ds.attrs), "table": table}
    for v in HISTORIES:
        out[v] = ds[v].values
        out[f"floor_{v}"] = ds[f"floor_{v}"].values
    return out


def fixed_dt_config(cfg: dict) -> dict:
    """``cfg`` with time.dt set to the step the build chooses (so the stored case keeps it)."""
    from dem import simulate
    cfg = copy.deepcopy(cfg)
    if cfg["time"].get("dt") is None:
        cfg["time"]["dt"] = float(simulate.build(copy.deepcopy(cfg))[0].dt)
    return cfg
