"""Small Markdown summaries of the paper study's JSON results, for results/report.md and the
HTML report: the calibration of every route and the assembly of the figure seed."""
from __future__ import annotations

from .calibration import ROUTES
from .facts import NU_EQ3, RHO_EQ3, paper_table


def _overlap(r: dict) -> str:
    return ", ".join(f"{k} {100 * v:.0f} %" for k, v in r.get("overlap_fraction", {}).items())


def calibration_markdown(cal: dict, title: str | None = "Calibration of the parameters the paper does not give") -> str:
    """The admissibility bound and the alpha, rho of every route in ``calibration.json``."""
    adm = cal["admissibility"]
    lines = [f"# {title}", ""] if title else []
    lines += [f"Admissibility bound (smallest alpha_max over the calibration seeds' networks): "
              f"alpha = {adm['alpha_bound']:.4f}; per network: "
              + "; ".join(f"{k} {v['min']:.3f}-{v['max']:.3f}" for k, v in adm["spread"].items()) + ". "
              f"Calibration seeds: {cal['calibration_seeds']}; estimator: `{cal['estimator']}`.", "",
              "| route | alpha | density (kg/m^3) | fitted | target matched | admissible | cement overlap |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {r} | {cal[r]['alpha']:.4f} | {cal[r]['density']:.0f} | {', '.join(cal[r]['fitted'])} | "
              f"{cal[r]['matched']} | {cal[r]['admissible']} | {_overlap(cal[r])} |" for r in ROUTES if r in cal]
    return "\n".join(lines) + "\n"


def assembly_markdown(topo: dict) -> str:
    """Bonds, coordination, detached discs and small clusters of the figure seed (``topology.json``)."""
    lines = ["| figure | cutoff (m) | bonds | coordination | detached | small clusters |",
             "|---|---|---|---|---|---|"]
    lines += [f"| {k} | {v['cutoff_gap_m']:g} | {v['n_bonds']} | {v['coordination']:.3f} | "
              f"{len(v['detached'])} | {v['cluster_sizes']} |" for k, v in topo.items()]
    return "\n".join(lines) + "\n"


def eq3_sentence(table=None) -> str:
    """Eq. 3 with the bond material against the paper's speeds, per bond modulus (config/paper_results.csv)."""
    from continuum.elastic import eq3_speed
    table = table or paper_table()
    by_e = {}
    for f, r in sorted(table.items()):
        if r["paper_m_s"] == r["paper_m_s"]:                       # the figures with a speed
            by_e.setdefault(r["modulus"], []).append(r)
    parts = []
    for e, rows in sorted(by_e.items(), reverse=True):
        c = float(eq3_speed(e, NU_EQ3, RHO_EQ3))
        ratios = "; ".join(f"Fig. {r['figure']}: {c / r['paper_m_s']:.2f} times the paper's {r['paper_m_s']:.0f} m/s"
                           for r in rows)
        parts.append(f"{c:.0f} m/s at {e / 1e9:g} GPa ({ratios})")
    return (f"Eq. 3 speeds use the bond material (nu = {NU_EQ3:g}, rho = {RHO_EQ3:.0f} kg/m^3): "
            + ", and ".join(parts) + ".")
