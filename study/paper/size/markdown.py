"""The size study in Markdown: the intervals reached per column and the L -> inf fits."""
from __future__ import annotations

import numpy as np

from study.tools.stats import relative_half_width


def interval_markdown(ds, level=0.95):
    """Per (figure, width, length): seeds drawn and the relative half-width reached by every
    column estimator (Markdown); the stopping estimators decide ``reached``."""
    est = list(ds["estimator"].values)
    out = ["| figure | W | L (mm) | seeds | target reached | " + " | ".join(f"{e} ±" for e in est) + " |",
           "|---|---|---|---|---|" + "---|" * len(est)]
    for f in ds["figure"].values:
        for wf in ds["width_factor"].values:
            for L in ds["length"].values:
                x = ds["speed"].sel(figure=f, width_factor=wf, length=L)
                n = int((ds["seed"].sel(figure=f, width_factor=wf, length=L).values >= 0).sum())
                hw = []
                for e in est:
                    v = x.sel(estimator=e).values
                    k = int(np.isfinite(v).sum())
                    h = relative_half_width(v, level)
                    hw.append("" if k == 0 else f"{100 * h:.1f} % ({k})" if np.isfinite(h) else f"- ({k})")
                ok = "yes" if int(ds["target_reached"].sel(figure=f, width_factor=wf, length=L)) else "no"
                sk = int(ds["seeds_skipped"].sel(figure=f, width_factor=wf, length=L)) if "seeds_skipped" in ds else 0
                n_txt = f"{n} (+{sk} skipped: no assembly)" if sk else f"{n}"
                out.append(f"| {int(f)} | {wf:g}x | {1e3 * L:.0f} | {n_txt} | {ok} | " + " | ".join(hw) + " |")
    return "\n".join(out) + "\n"


def extrapolation_markdown(rows):
    """The L -> inf fits as a Markdown table."""
    f = lambda v, d=0: "" if not np.isfinite(v) else f"{v:.{d}f}"
    out = ["| figure | W | estimator | shortest L (mm) | mean there (m/s) | fit c_inf (m/s) | 95 % CI | "
           "a (m^2/s) | chi2_red | cells c_inf (m/s) | 95 % CI | shortest / cells |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['figure']} | {r['width_factor']:g}x | {r['estimator']} | "
                   f"{f(1e3 * r['shortest_length'])} | {f(r['shortest_mean'])} | {f(r['c_inf'])} | "
                   f"{f(r['c_inf_low'])}..{f(r['c_inf_high'])} | {f(r['a'], 2)} | {f(r['chi2_red'], 2)} | "
                   f"{f(r['cell_c_inf'])} | {f(r['cell_c_inf_low'])}..{f(r['cell_c_inf_high'])} | "
                   f"{f(r['shortest_over_cell'], 3)} |")
    return "\n".join(out) + "\n"
