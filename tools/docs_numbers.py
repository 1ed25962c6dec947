"""The result numbers of README.md and docs/*.md, generated from what `make run` wrote to results/.

A page quotes a result only between markers; everything between them is rewritten from the
results files:

    <!-- results:calibration_routes -->            a block: a table or a list, on lines of its own
    | route | ... |
    <!-- /results -->

    α = <!-- results:alpha.admissible -->0.414<!-- /results -->     a value: inline, in a sentence

Long runs that CI cannot regenerate (the full material-speed ladder) are recorded in the
repository, docs/data/ with a provenance.json (`make material-full`, tools/record_material.py),
and read from there (`Results.recorded`) whatever --results says.

`BLOCKS` and `VALUES` below list the names (`python -m tools.docs_numbers --list`). Every
number is read from a results file by its column or key name; a file, column or key that is
missing is an error naming it (and the columns on offer), never a blank.

    python -m tools.docs_numbers                 # rewrite the marked blocks of README.md, docs/*.md
                                                 # and write docs/results.md, from results/
    python -m tools.docs_numbers --check         # regenerate in memory; exit 1 with a diff if a
                                                 # committed page differs (CI, after make run)
    python -m tools.docs_numbers --results DIR   # another results folder
    python -m tools.docs_numbers --list          # the marker names
"""
from __future__ import annotations

import argparse
import csv
import difflib
import json
import math
import re
import sys
from functools import cached_property
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS_PAGE = "docs/results.md"
RECORDED = "docs/data"
MARKER = re.compile(r"<!-- results:(?P<name>[A-Za-z0-9_./-]+) -->(?P<body>.*?)<!-- /results -->", re.S)
ROUTES = ("admissible", "one_parameter", "two_parameter")


class ResultsError(Exception):
    """A results file, column, key or marker that the pages need is missing or malformed."""


# --- reading results by name -----------------------------------------------------------------
class Table:
    """The rows of a results CSV; columns are read by name, and a missing one is an error."""

    def __init__(self, path: Path, rows: list[dict], columns: list[str]):
        self.path, self.rows, self.columns = path, rows, columns

    def need(self, *names):
        missing = [n for n in names if n not in self.columns]
        if missing:
            raise ResultsError(f"{self.path}: no column {', '.join(map(repr, missing))} "
                               f"(columns: {', '.join(self.columns)})")

    def where(self, **match) -> list[dict]:
        """Rows whose columns equal ``match`` (compared as text, numbers as numbers)."""
        self.need(*match)
        out = []
        for r in self.rows:
            if all(_same(r[k], v) for k, v in match.items()):
                out.append(r)
        return out

    def one(self, **match) -> dict:
        rows = self.where(**match)
        if len(rows) != 1:
            raise ResultsError(f"{self.path}: {len(rows)} rows with {match}, expected one")
        return rows[0]

    def get(self, row: dict, name: str) -> float:
        self.need(name)
        return num(row[name])

    def text(self, row: dict, name: str) -> str:
        self.need(name)
        return row[name]


def _same(cell: str, value) -> bool:
    if isinstance(value, str):
        return cell == value
    try:
        return math.isclose(float(cell), float(value), rel_tol=1e-9, abs_tol=1e-12)
    except ValueError:
        return False


def num(cell) -> float:
    if isinstance(cell, (int, float, np.floating, np.integer)):
        return float(cell)
    cell = str(cell).strip()
    if cell in ("", "nan", "NaN"):
        return math.nan
    if cell in ("True", "False"):
        return float(cell == "True")
    return float(cell)


class Results:
    """Lazy access to the files of a results folder (the `results` of config/config.yaml)."""

    def __init__(self, root: Path, repo: Path | None = None,
                 hint: str = "written by `make run`; run it first, or pass --results"):
        self.root = Path(root)
        self.repo = Path(repo) if repo is not None else ROOT      # the repository: docs/data/, config/
        self.hint = hint
        self._cache = {}

    def path(self, rel: str) -> Path:
        p = self.root / rel
        if not p.exists():
            raise ResultsError(f"{p}: missing ({self.hint})")
        return p

    @cached_property
    def recorded(self) -> "Results":
        """The long runs recorded in the repository (docs/data/), which CI cannot regenerate."""
        return Results(self.repo / RECORDED, self.repo, hint="recorded by `make material-full`")

    def table(self, rel: str) -> Table:
        if rel not in self._cache:
            with open(self.path(rel), newline="") as fh:
                # a table may open with '#' lines (a title, a column legend): not part of the CSV
                reader = csv.DictReader(line for line in fh if not line.startswith("#"))
                rows = list(reader)
                self._cache[rel] = Table(self.root / rel, rows, list(reader.fieldnames or []))
        return self._cache[rel]

    def json(self, rel: str) -> dict:
        if rel not in self._cache:
            with open(self.path(rel)) as fh:
                self._cache[rel] = json.load(fh)
        return self._cache[rel]

    def key(self, rel: str, *keys):
        """``json(rel)[k1][k2]...``; a missing key is an error naming the path of keys."""
        v = self.json(rel)
        for i, k in enumerate(keys):
            if not isinstance(v, dict) or k not in v:
                have = ", ".join(map(str, v)) if isinstance(v, dict) else type(v).__name__
                raise ResultsError(f"{self.root / rel}: no key {'/'.join(map(str, keys[:i + 1]))} (has: {have})")
            v = v[k]
        return v

    def dataset(self, rel: str):
        if rel not in self._cache:
            import xarray as xr
            with xr.open_dataset(self.path(rel)) as ds:
                self._cache[rel] = ds.load()
        return self._cache[rel]

    def var(self, rel: str, name: str):
        ds = self.dataset(rel)
        if name not in ds.variables:
            raise ResultsError(f"{self.root / rel}: no variable {name!r} (has: {', '.join(map(str, ds.variables))})")
        return ds[name]

    @cached_property
    def calibration(self) -> dict:
        return self.json("paper/calibration.json")

    def route(self, name: str) -> dict:
        return self.key("paper/calibration.json", name)


# --- formatting ------------------------------------------------------------------------------
def sig(v: float, digits: int = 3) -> str:
    """``digits`` significant digits, integers above 10**digits shown whole (1467, 0.884, 2.47)."""
    if v is None or not math.isfinite(v):
        return "n/a"
    if v == 0:
        return "0"
    a = abs(v)
    if a >= 10 ** (digits - 1):
        return f"{v:.0f}"
    d = max(0, digits - 1 - int(math.floor(math.log10(a))))
    return f"{v:.{d}f}"


def grouped(v: float, step: float = 10) -> str:
    """A large value rounded to ``step``, with a space between thousands from 10 000 on: 18 600, 4650."""
    if not math.isfinite(v):
        return "n/a"
    r = round(v / step) * step
    return f"{r:,.0f}".replace(",", " ") if abs(r) >= 10_000 else f"{r:.0f}"


def fixed(v: float, places: int) -> str:
    return "n/a" if not math.isfinite(v) else f"{v:.{places}f}"


def pct(v: float, places: int = 1) -> str:
    """A relative error as a signed percentage with a true minus: +0.5 %, −2.6 %."""
    if not math.isfinite(v):
        return "n/a"
    return f"{100 * v:+.{places}f} %".replace("-", "−")


def interval(m, lo, hi, fmt=sig) -> str:
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return fmt(m)
    return f"{fmt(m)} [{fmt(lo)}, {fmt(hi)}]"


def span(values, fmt=sig) -> str:
    """min–max of the finite ``values`` (one value if they agree to the format)."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return "n/a"
    a, b = fmt(float(v.min())), fmt(float(v.max()))
    return a if a == b else f"{a}–{b}"


def md_table(header, rows) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


# --- the study's numbers ---------------------------------------------------------------------
WAVE = "paper/wave_speeds.csv"
PRED = "paper/predictions.csv"
CYCLE = "paper/cycle_convention.csv"
EMT = "paper/effective_medium.csv"
EMT_FIT = "paper/effective_medium_fit.csv"
DISP = "paper/dispersion.nc"
SIZE = "paper/size_convergence.csv"
ALPHA_SCAN = "paper/alpha_scan.csv"


def headline_estimator(R: Results) -> str:
    return str(R.key("paper/calibration.json", "estimator"))


def speed_row(R: Results, figure: int, route: str, estimator: str, role: str = "validation") -> dict:
    t = R.table(WAVE)
    return t.one(figure=figure, route=route, estimator=estimator, role=role)


def speed_cell(R, figure, route, estimator, role="validation", ci=True, rel=True) -> str:
    t = R.table(WAVE)
    r = speed_row(R, figure, route, estimator, role)
    m = t.get(r, "mean_m_s")
    text = interval(m, t.get(r, "ci_low_m_s"), t.get(r, "ci_high_m_s")) if ci else sig(m)
    if rel:
        text += f" ({pct(t.get(r, 'rel_error'))})"
    return text


def ratio_row(R: Results) -> dict:
    """The crack-sensitivity check of predictions.csv (c12/c11 on the validation seeds)."""
    t = R.table(PRED)
    t.need("check")
    rows = [r for r in t.rows if "c12/c11" in r["check"]]
    if len(rows) != 1:
        raise ResultsError(f"{t.path}: {len(rows)} rows whose check names c12/c11, expected one")
    return rows[0]


def speed_figures(R: Results) -> list[int]:
    t = R.table(WAVE)
    t.need("figure", "paper_m_s")
    return sorted({int(num(r["figure"])) for r in t.rows if math.isfinite(num(r["paper_m_s"]))})


def b_headline_speeds(R: Results) -> str:
    """Paper against the headline route and estimator, validation seeds, with 95 % intervals."""
    est = headline_estimator(R)
    t = R.table(WAVE)
    rows = []
    for f in speed_figures(R):
        r = speed_row(R, f, ROUTES[0], est)
        rows.append([f"Fig. {f}", sig(t.get(r, "paper_m_s")), speed_cell(R, f, ROUTES[0], est)])
    rr = ratio_row(R)
    p = R.table(PRED)
    paper = num(R.key("paper/calibration.json", "targets", "ratio_12_11"))
    rows.append(["c₁₂/c₁₁ (crack sensitivity)", fixed(paper, 4),
                 f"{interval(p.get(rr, 'value'), p.get(rr, 'ci_low'), p.get(rr, 'ci_high'))} "
                 f"({'met' if p.get(rr, 'passed') else 'missed'})"])
    return md_table(["figure", "paper (m/s)", f"`{ROUTES[0]}` route, `{est}`, validation seeds (m/s)"], rows)


def b_speeds_routes(R: Results) -> str:
    """Every route and the modal band mean: validation-seed means and errors against the paper."""
    est = headline_estimator(R)
    t = R.table(WAVE)
    routes = [r for r in ROUTES if t.where(route=r)]
    header = ["figure", "paper (m/s)", f"{ROUTES[0]} (headline)", f"modal band mean, {ROUTES[0]}"] + list(routes[1:])
    rows = []
    for f in speed_figures(R):
        paper = t.get(speed_row(R, f, ROUTES[0], est), "paper_m_s")
        row = [f"Fig. {f}", sig(paper), speed_cell(R, f, ROUTES[0], est),
               speed_cell(R, f, ROUTES[0], "modal", ci=False)]
        row += [pct(t.get(speed_row(R, f, r, est), "rel_error")) for r in routes[1:]]
        rows.append(row)
    return md_table(header, rows)


def b_calibration_routes(R: Results) -> str:
    """α and ρ of every route in calibration.json, with what was fitted and the cement overlap."""
    rows = []
    wave = R.table(WAVE)
    est = headline_estimator(R)
    for name in ROUTES:
        route = R.route(name)
        fitted = list(route.get("fitted", []))
        ref = speed_row(R, 8, name, est, "calibration")       # the bootstrap intervals
        a = interval(num(route["alpha"]), wave.get(ref, "alpha_ci_low"), wave.get(ref, "alpha_ci_high"))
        rho = interval(num(route["density"]), wave.get(ref, "density_ci_low"), wave.get(ref, "density_ci_high"),
                       fmt=grouped)
        ov = R.key("paper/calibration.json", name, "overlap_fraction")
        ov_text = ", ".join(f"{100 * num(v):.0f} %" for v in (ov.values() if isinstance(ov, dict) else [ov]))
        rows.append([f"`{name}`", a + ("" if "alpha" in fitted else " (rule)" if name == ROUTES[0] else ""),
                     rho, ", ".join(fitted) or "none", ov_text,
                     "yes" if R.key("paper/calibration.json", name, "admissible") else "**no**"])
    return md_table(["route", "α", "ρ (kg/m³)", "fitted", "cement overlap (R/4, R/2)", "admissible"], rows)


def b_admissibility(R: Results) -> str:
    """α_max per calibration assembly: min, mean, max per network."""
    spread = R.key("paper/calibration.json", "admissibility", "spread")
    rows = [[net, fixed(num(s["min"]), 3), fixed(num(s["mean"]), 3), fixed(num(s["max"]), 3)]
            for net, s in spread.items()]
    return md_table(["network", "α_max min", "mean", "max"], rows)


def b_predictions(R: Results) -> str:
    """Every check of predictions.csv: value with interval, target, met."""
    t = R.table(PRED)
    t.need("check", "value", "ci_low", "ci_high", "unit", "target", "passed", "could_fail")
    rows = []
    for r in t.rows:
        unit = {"us": "µs"}.get(r["unit"].strip(), r["unit"].strip())
        v = interval(num(r["value"]), num(r["ci_low"]), num(r["ci_high"])) + (f" {unit}" if unit else "")
        target = r["target"].replace(" us", " µs")
        rows.append([re.sub(r"\b(\d+(?:/\d+)*) us\b", r"\1 µs", r["check"]), v, target, r["could_fail"], "yes" if num(r["passed"]) else "no"])
    return md_table(["check", "ours", "target", "could fail", "met"], rows)


def v_predictions_count(R: Results) -> str:
    """'N free parameters against M independent data; K checks that could fail: P pass, F fail'."""
    t = R.table(PRED)
    t.need("independent", "passed", "could_fail")
    counted = [r for r in t.rows if num(r["independent"])]
    passed = sum(bool(num(r["passed"])) for r in counted)
    fitted = len(R.route(ROUTES[0]).get("fitted", [])) + 1      # + the pulse length, fitted to Fig. 7c
    return (f"{fitted} free parameters fitted against {fitted + len(counted)} independent data; "
            f"of the {len(counted)} checks that could have failed, {passed} pass and {len(counted) - passed} fail")


def cycle_summary(R: Results) -> list[dict]:
    t = R.table(CYCLE)
    t.need("reading", "density_kg_m3", "pulse_s", "fig5c_faster_share", "fig8_first_extremum_s")
    out = []
    for name in dict.fromkeys(r["reading"] for r in t.rows):
        sub = t.where(reading=name)
        col = lambda k: np.array([num(r[k]) for r in sub])
        sd = lambda x: float(x.std(ddof=1)) if x.size > 1 else math.nan
        pulse, ext = 1e6 * col("pulse_s"), 1e6 * col("fig8_first_extremum_s")
        out.append({"reading": name, "n": len(sub), "density": float(col("density_kg_m3")[0]),
                    "pulse": float(pulse.mean()), "pulse_sd": sd(pulse),
                    "share": float(col("fig5c_faster_share").mean()),
                    "extremum": float(ext.mean()), "extremum_sd": sd(ext),
                    "vs_paper": float(ext.mean()) / 26.0 - 1})
    return out


def b_cycle_convention(R: Results) -> str:
    """Both cycle readings, each with its own ρ and pulse fitted to Fig. 7c (mean ± sd over seeds)."""
    rows = [[s["reading"], grouped(s["density"]), f"{s['pulse']:.1f} ± {s['pulse_sd']:.1f} µs",
             f"{s['share']:.2f}", f"{s['extremum']:.1f} ± {s['extremum_sd']:.1f} µs", pct(s["vs_paper"], 0)]
            for s in cycle_summary(R)]
    return md_table(["reading", "ρ (kg/m³)", "pulse from Fig. 7c", "Fig. 5c faster share",
                     "Fig. 8 first extremum", "vs 26 µs"], rows)


def _cycle(R, reading, key):
    for s in cycle_summary(R):
        if s["reading"] == reading:
            return s[key]
    raise ResultsError(f"{R.root / CYCLE}: no reading {reading!r}")


def b_effective_medium(R: Results) -> str:
    """Coordination and relaxed/affine moduli per cut-off at the largest intact fraction."""
    t = R.table(EMT)
    t.need("cutoff_R", "intact_fraction", "z", "z_mech", "ratio_C22", "ratio_C22_ci_low", "ratio_C22_ci_high",
           "n_wrapping", "n_seeds", "c_P", "c_P_affine")
    top = max(num(r["intact_fraction"]) for r in t.rows)
    rows = []
    for r in sorted(t.where(intact_fraction=top), key=lambda r: num(r["cutoff_R"])):
        g = lambda k: num(r[k])
        ratio = g("ratio_C22")
        rows.append([f"{sig(g('cutoff_R'))} R", f"{g('n_wrapping'):.0f}/{g('n_seeds'):.0f}", fixed(g("z"), 2),
                     fixed(g("z_mech"), 2),
                     interval(ratio, g("ratio_C22_ci_low"), g("ratio_C22_ci_high"), fmt=lambda v: fixed(v, 2)),
                     fixed(math.sqrt(ratio), 2) if math.isfinite(ratio) and ratio >= 0 else "n/a",
                     sig(g("c_P"))])
    return (f"Intact fraction {sig(top)}; mean over seeds with 95 % intervals "
            f"(`results/{EMT}`).\n\n"
            + md_table(["cut-off", "wrapping cells", "z", "z_mech", "C₂₂ relaxed / affine",
                        "speed ratio √", "c_P relaxed (m/s)"], rows))


def emt_fit(R: Results, modulus="C22/E", coordination="z_mech") -> dict:
    t = R.table(EMT_FIT)
    t.need("intact_fraction", "modulus", "coordination", "z_c", "z_c_ci_low", "z_c_ci_high", "r2")
    rows = [r for r in t.where(modulus=modulus, coordination=coordination)]
    if not rows:
        raise ResultsError(f"{t.path}: no fit of {modulus} against {coordination}")
    return max(rows, key=lambda r: num(r["intact_fraction"]))


def b_effective_medium_fit(R: Results) -> str:
    """The threshold law M/E = s (z − z_c): z_c with its interval and R² per modulus and coordination."""
    t = R.table(EMT_FIT)
    t.need("intact_fraction", "modulus", "coordination", "z_c", "z_c_ci_low", "z_c_ci_high", "slope", "r2")
    rows = []
    for r in t.rows:
        g = lambda k: num(r[k])
        rows.append([r["modulus"], f"`{r['coordination']}`", sig(g("intact_fraction")),
                     interval(g("z_c"), g("z_c_ci_low"), g("z_c_ci_high"), fmt=lambda v: fixed(v, 2)),
                     sig(g("slope")), fixed(g("r2"), 2)])
    return md_table(["modulus", "coordination", "intact", "z_c [95 %]", "slope s", "R²"], rows)


def _zc(R, modulus, coordination="z_mech"):
    r = emt_fit(R, modulus, coordination)
    return interval(num(r["z_c"]), num(r["z_c_ci_low"]), num(r["z_c_ci_high"]), fmt=lambda v: fixed(v, 2))


def _emt_ratio(R, cutoff):
    t = R.table(EMT)
    top = max(num(r["intact_fraction"]) for r in t.rows)
    return fixed(t.get(t.one(cutoff_R=cutoff, intact_fraction=top), "ratio_C22"), 2)


def _fundamental_ratio(R, figure, direction="y", branch="P"):
    """Phase speed at the column's fundamental k over the k -> 0 speed, per seed."""
    ds = R.dataset(DISP)
    for name in ("phase_velocity", "speed_k0", "fundamental_k"):
        R.var(DISP, name)
    pv = ds.phase_velocity.sel(figure=figure, direction=direction, branch=branch)
    k0 = float(np.asarray(ds.fundamental_k).ravel()[0])
    at = pv.interp(k=k0)
    return np.asarray(at / ds.speed_k0.sel(figure=figure, direction=direction, branch=branch), float)


def round_off_bound(err: float) -> str:
    """A small error (an oracle's, set by solver tolerance and round-off) as the decade that bounds
    it, '< 1e-04': its leading digit moves with the machine's rounding, the decade does not."""
    if not np.isfinite(err):
        return "NaN"
    if err == 0:
        return "0"
    return f"< {10.0 ** math.ceil(math.log10(err)):.0e}"


def b_dispersion(R: Results) -> str:
    """Per figure: the k → 0 oracle, the P phase speed at the column's fundamental over its
    k → 0 value (range over seeds), and the seed scatter (std/mean) of the k → 0 P speed."""
    ds = R.dataset(DISP)
    for name in ("oracle_rel_error", "speed_k0"):
        R.var(DISP, name)
    rows = []
    for f in np.asarray(ds.figure.values).tolist():
        err = float(np.nanmax(np.abs(ds.oracle_rel_error.sel(figure=f).values)))
        k0 = ds.speed_k0.sel(figure=f, branch="P")
        scat = [float(k0.sel(direction=d).std("seed", ddof=1) / k0.sel(direction=d).mean("seed"))
                for d in ("y", "x")]
        rows.append([f"Fig. {f}", round_off_bound(err), span(_fundamental_ratio(R, f), fmt=lambda v: fixed(v, 2)),
                     f"{100 * scat[0]:.0f} %", f"{100 * scat[1]:.0f} %", f"{ds.sizes.get('seed', 0)}"])
    return md_table(["figure", "oracle: max abs(k→0 / Christoffel − 1)", "P phase speed at 4L / k→0 (along y)",
                     "k→0 P scatter along y (std/mean)", "across (x)", "seeds"], rows)


def b_size_convergence(R: Results) -> str:
    """The small size study of make run: the headline estimator's mean per figure, width and length."""
    t = R.table(SIZE)
    t.need("figure", "length_m", "width_m", "estimator", "mean_m_s", "ci_low_m_s", "ci_high_m_s", "n_seeds")
    est = headline_estimator(R)
    rows = [r for r in t.rows if r["estimator"] == est]
    if not rows:
        raise ResultsError(f"{t.path}: no row of the headline estimator {est!r}")
    lengths = sorted({num(r["length_m"]) for r in rows})
    keys = sorted({(int(num(r["figure"])), num(r["width_m"])) for r in rows})
    out = []
    for f, w in keys:
        cells = []
        for L in lengths:
            sub = [r for r in rows if int(num(r["figure"])) == f and num(r["width_m"]) == w
                   and num(r["length_m"]) == L]
            cells.append(f"{interval(num(sub[0]['mean_m_s']), num(sub[0]['ci_low_m_s']), num(sub[0]['ci_high_m_s']))}"
                         f" ({num(sub[0]['n_seeds']):.0f})" if sub else "")
        out.append([f"Fig. {f}", f"{1e3 * w:.0f} mm"] + cells)
    return (f"`{est}`, seed mean [95 % interval] in m/s (seeds), `results/{SIZE}`:\n\n"
            + md_table(["", "width"] + [f"L = {1e3 * L:.0f} mm" for L in lengths], out))


def b_alpha_scan(R: Results) -> str:
    """c12/c11 against α (the calibration's α scan, modal band mean)."""
    t = R.table(ALPHA_SCAN)
    t.need("alpha", "ratio_12_11")
    rows = [[fixed(num(r["alpha"]), 3), fixed(num(r["ratio_12_11"]), 3)] for r in t.rows]
    return md_table(["α", "c₁₂/c₁₁"], rows)


PAPER_BONDS = {0.25: (397, 2.94), 0.5: (480, 3.56)}      # Trent's Figs. 2 and 3: bonds, coordination


def assembly_stats(R: Results) -> dict:
    """Per cut-off (in R): bond counts, coordination, unattached discs and discs outside the largest
    component over the assemblies of results/assemblies/ (the study's seeds), and seed 0's count."""
    if "assembly_stats" in R._cache:
        return R._cache["assembly_stats"]
    from dem.assembly import find_pairs, lowest, read_csv
    from dem.topology import report
    folder = R.path("assemblies")
    files = sorted(folder.glob("seed*.csv"), key=lambda f: int(f.stem[4:]))
    if not files:
        raise ResultsError(f"{folder}: no seed*.csv")
    out = {"seeds": [int(f.stem[4:]) for f in files], "top_mm": []}
    for f in files:
        a = read_csv(f)
        radius = float(np.max(a.radius))
        out["top_mm"].append(1e3 * a.y_top)
        for cut in PAPER_BONDS:
            i, j, _ = find_pairs(a, cut * radius)
            rep = report(a.n, i, j, driven=lowest(a, 20))
            d = out.setdefault(cut, {"bonds": [], "z": [], "unattached": [], "outside": []})
            d["bonds"].append(int(i.size))
            d["z"].append(2.0 * i.size / a.n)
            deg = np.bincount(np.concatenate([i, j]), minlength=a.n)
            d["unattached"].append(int(np.count_nonzero(deg == 0)))
            d["outside"].append(int(rep["not_in_largest"]))
    R._cache["assembly_stats"] = out
    return out


def b_assembly_statistics(R: Results) -> str:
    """Bond counts, coordination and loose discs of the study's assemblies against Trent's."""
    st = assembly_stats(R)
    seeds = st["seeds"]
    rows = []
    for cut, (paper_b, paper_z) in PAPER_BONDS.items():
        d = st[cut]
        b = np.array(d["bonds"], float)
        s0 = d["bonds"][seeds.index(0)] if 0 in seeds else "n/a"
        rows.append([f"gap < {'R/4' if cut == 0.25 else 'R/2'}", f"{paper_b}", f"{b.mean():.1f}",
                     f"{b.std(ddof=1):.1f}", f"{b.min():.0f}–{b.max():.0f}", f"{s0}",
                     f"{paper_z}", f"{np.mean(d['z']):.2f} ({span(d['z'], fmt=lambda v: fixed(v, 2))})",
                     span(d["unattached"], fmt=lambda v: f"{v:.0f}"), span(d["outside"], fmt=lambda v: f"{v:.0f}")])
    lo, hi = seeds[0], seeds[-1]
    return (f"Seeds {lo}–{hi} (`results/assemblies/`); the highest disc top lies at "
            f"{span(st['top_mm'], fmt=lambda v: fixed(v, 2))} mm.\n\n"
            + md_table(["cut-off", "paper bonds", "mean", "std", "range", "seed 0", "paper z", "z mean (range)",
                        "unattached discs", "discs outside the largest component"], rows))


COMPARISON = "continuum/comparison.csv"


def b_comparison(R: Results) -> str:
    """DEM against its continuum twin per paper case: speeds, misfit, anisotropy."""
    t = R.table(COMPARISON)
    cols = ("figure", "c_dem", "c_dem_acoustic", "c_static", "c_fem", "c_eq3_bond", "misfit", "anisotropy")
    t.need(*cols)
    rows = [[f"Fig. {int(num(r['figure']))}"] + [sig(num(r[c])) for c in cols[1:6]]
            + [fixed(num(r["misfit"]), 2), fixed(num(r["anisotropy"]), 2)]
            for r in sorted(t.rows, key=lambda r: num(r["figure"]))]
    return md_table(["case", "c_dem (m/s)", "c_dem_acoustic", "c_static", "c_fem", "c_eq3_bond", "misfit",
                     "anisotropy"], rows)


COVERAGE_CV = (0.02, 0.05, 0.06, 0.08, 0.10, 0.12, 0.15, 0.19)


def b_stopping_coverage(R: Results) -> str:
    """What the size study's stopping rule does to its 95 % intervals (a seeded simulation,
    `stopping_coverage`; no results file): coverage against the spread of one seed."""
    from study.tools.stats import stopping_coverage as fn
    rows = []
    for cv in COVERAGE_CV:
        c = fn(cv, reps=100_000)
        rows.append([f"{100 * cv:.0f} %", f"{c['median_seeds']:.0f}", f"{c['coverage']:.3f}"])
    return ("Target ±3 %, at least 5 seeds, cap 200; 100 000 runs each (Monte Carlo standard error "
            "below 0.001):\n\n" + md_table(["spread of one seed (cv)", "median seeds",
                                                "coverage of the \"95 %\" interval"], rows))


SENSITIVITY = "paper/sensitivity.csv"


def b_sensitivity(R: Results) -> str:
    """Each unstated choice's values against the quantity it moves (seed mean ± sd, seeds)."""
    t = R.table(SENSITIVITY)
    t.need("choice", "value", "unit", "quantity", "mean", "std", "n", "quantity_unit")
    rows = []
    for r in t.rows:
        unit, qunit = r["unit"].strip(), r["quantity_unit"].strip()
        value = num(r["value"])
        shown = (f"{1e6 * value:.0f} µs" if unit == "s" else f"{1e3 * value:.1f} mm" if unit == "m"
                 else ("on" if value else "off") if unit == "1 = on" else f"{value:g}")
        m, sd = num(r["mean"]), num(r["std"])
        v = f"{sig(m)} ± {float(f'{sd:.2g}'):g}" if math.isfinite(sd) else sig(m)
        rows.append([f"`{r['choice']}`", shown, f"`{r['quantity']}`", v + (f" {qunit}" if qunit not in ("", "1") else ""),
                     f"{num(r['n']):.0f}"])
    return md_table(["choice", "value", "quantity", "seed mean ± sd", "seeds"], rows)


def v_alpha(route):
    return lambda R: fixed(num(R.key("paper/calibration.json", route, "alpha")), 3)


def v_rho(route):
    return lambda R: grouped(num(R.key("paper/calibration.json", route, "density")))


def v_speed(figure, route=ROUTES[0]):
    return lambda R: speed_cell(R, figure, route, headline_estimator(R))


def v_ratio(R):
    rr, p = ratio_row(R), R.table(PRED)
    return interval(p.get(rr, "value"), p.get(rr, "ci_low"), p.get(rr, "ci_high"))


BLOCKS = {
    "headline_speeds": b_headline_speeds,
    "speeds_routes": b_speeds_routes,
    "calibration_routes": b_calibration_routes,
    "admissibility": b_admissibility,
    "predictions": b_predictions,
    "cycle_convention": b_cycle_convention,
    "effective_medium": b_effective_medium,
    "effective_medium_fit": b_effective_medium_fit,
    "dispersion": b_dispersion,
    "size_convergence": b_size_convergence,
    "alpha_scan": b_alpha_scan,
    "sensitivity": b_sensitivity,
    "stopping_coverage": b_stopping_coverage,
    "assembly_statistics": b_assembly_statistics,
    "comparison": b_comparison,
}

VALUES = {
    "estimator": headline_estimator,
    "predictions.count": v_predictions_count,
    "ratio.c12_c11": v_ratio,
    "cycle.2Lc.density": lambda R: grouped(_cycle(R, "2L/c", "density")),
    "cycle.4Lc.density": lambda R: grouped(_cycle(R, "4L/c", "density")),
    "cycle.2Lc.pulse": lambda R: f"{_cycle(R, '2L/c', 'pulse'):.1f} ± {_cycle(R, '2L/c', 'pulse_sd'):.1f} µs",
    "cycle.4Lc.pulse": lambda R: f"{_cycle(R, '4L/c', 'pulse'):.1f} ± {_cycle(R, '4L/c', 'pulse_sd'):.1f} µs",
    "cycle.2Lc.extremum": lambda R: f"{_cycle(R, '2L/c', 'extremum'):.1f} ± {_cycle(R, '2L/c', 'extremum_sd'):.1f} µs",
    "cycle.4Lc.extremum": lambda R: f"{_cycle(R, '4L/c', 'extremum'):.1f} ± {_cycle(R, '4L/c', 'extremum_sd'):.1f} µs",
    "cycle.2Lc.vs_paper": lambda R: pct(_cycle(R, "2L/c", "vs_paper"), 0),
    "cycle.4Lc.vs_paper": lambda R: pct(_cycle(R, "4L/c", "vs_paper"), 0),
    "emt.zc.C22": lambda R: _zc(R, "C22/E"),
    "emt.zc.G": lambda R: _zc(R, "G/E"),
    "emt.zc.C22.z": lambda R: _zc(R, "C22/E", "z"),
    "emt.zc.G.z": lambda R: _zc(R, "G/E", "z"),
    "emt.ratio.R4": lambda R: _emt_ratio(R, 0.25),
    "emt.ratio.R2": lambda R: _emt_ratio(R, 0.5),
}
def v_rho_interval(route):
    """ρ with its bootstrap interval (from the calibration rows of wave_speeds.csv)."""
    def value(R):
        t = R.table(WAVE)
        r = speed_row(R, 8, route, headline_estimator(R), "calibration")
        return interval(num(R.key("paper/calibration.json", route, "density")), t.get(r, "density_ci_low"),
                        t.get(r, "density_ci_high"), fmt=grouped)
    return value


def v_rel(figure, route):
    def value(R):
        return pct(R.table(WAVE).get(speed_row(R, figure, route, headline_estimator(R)), "rel_error"), 0)
    return value


def v_bonds(key):
    return lambda R: f"{int(num(R.key('paper/topology.json', key, 'n_bonds')))}"


for _r in ROUTES:
    VALUES[f"alpha.{_r}"] = v_alpha(_r)
    VALUES[f"rho.{_r}"] = v_rho(_r)
    VALUES[f"rho.{_r}.interval"] = v_rho_interval(_r)
    for _f in (8, 10, 11, 12):
        VALUES[f"rel.fig{_f}.{_r}"] = v_rel(_f, _r)
for _f in (8, 10, 11, 12):
    VALUES[f"speed.fig{_f}"] = v_speed(_f)
def v_overlap(route):
    def value(R):
        ov = R.key("paper/calibration.json", route, "overlap_fraction")
        vals = [num(v) for v in (ov.values() if isinstance(ov, dict) else [ov])]
        return span([100 * v for v in vals], fmt=lambda v: f"{v:.0f}") + " %"
    return value


def v_alpha_max(network):
    def value(R):
        spread = R.key("paper/calibration.json", "admissibility", "spread")
        key = next((k for k in spread if k.startswith(network)), None)
        if key is None:
            raise ResultsError(f"calibration.json: no admissibility spread of {network} (has: {', '.join(spread)})")
        return f"{fixed(num(spread[key]['min']), 3)}–{fixed(num(spread[key]['max']), 3)}"
    return value


def v_modal_rel(figure):
    return lambda R: pct(R.table(WAVE).get(speed_row(R, figure, ROUTES[0], "modal"), "rel_error"), 1)


def v_contacts(quantity):
    """Relative change of a signal estimator's Fig. 8 speed with contacts on against off."""
    def value(R):
        t = R.table(SENSITIVITY)
        on, off = (t.get(t.one(choice="contacts_fig08", quantity=quantity, value=v), "mean") for v in (1, 0))
        return pct(on / off - 1, 0)
    return value


def _emt_effect(R, key):
    """C22 (relaxed or affine) at R/2 over R/4, intact fraction 1 (seed means)."""
    t = R.table(EMT)
    col = "C22" if key == "relaxed" else "C22_affine"
    top = max(num(r["intact_fraction"]) for r in t.rows)
    a, b = (t.get(t.one(cutoff_R=c, intact_fraction=top), col) for c in (0.25, 0.5))
    return b / a


def _disp_fundamental(R, figures):
    vals = np.concatenate([_fundamental_ratio(R, f) for f in figures])
    return span(vals, fmt=lambda v: fixed(v, 2))


def _disp_scatter(R, figures, direction="y"):
    ds = R.dataset(DISP)
    out = []
    for f in figures:
        k0 = ds.speed_k0.sel(figure=f, branch="P", direction=direction)
        out.append(100 * float(k0.std("seed", ddof=1) / k0.mean("seed")))
    return span(out, fmt=lambda v: f"{v:.0f}") + " %"


def _disp_figures(R, r_over):
    """The dispersion figures with the R/4 (Fig. 8) or the R/2 (Figs. 11, 12) network."""
    figs = [int(f) for f in np.asarray(R.dataset(DISP).figure.values)]
    return [f for f in figs if (f <= 10) == (r_over == 4)]


VALUES.update({
    "alpha_max.R4": v_alpha_max("R/4"),
    "alpha_max.R2": v_alpha_max("R/2"),
    "rel.fig11.modal": v_modal_rel(11),
    "rel.fig12.modal": v_modal_rel(12),
    "contacts.cycle_count": v_contacts("c_cycle_count"),
    "cycle.2Lc.share": lambda R: f"{_cycle(R, '2L/c', 'share'):.2f}",
    "cycle.4Lc.share": lambda R: f"{_cycle(R, '4L/c', 'share'):.2f}",
    "emt.r2.C22": lambda R: fixed(num(emt_fit(R, "C22/E")["r2"]), 2),
    "emt.effect.relaxed": lambda R: f"× {_emt_effect(R, 'relaxed'):.2f}",
    "emt.effect.affine": lambda R: f"× {_emt_effect(R, 'affine'):.2f}",
    "emt.effect.speed_relaxed": lambda R: f"× {math.sqrt(_emt_effect(R, 'relaxed')):.2f}",
    "emt.effect.speed_affine": lambda R: f"× {math.sqrt(_emt_effect(R, 'affine')):.2f}",
    "dispersion.oracle": lambda R: round_off_bound(float(np.nanmax(np.abs(R.var(DISP, 'oracle_rel_error').values)))),
    "dispersion.fundamental.R4": lambda R: _disp_fundamental(R, _disp_figures(R, 4)),
    "dispersion.fundamental.R2": lambda R: _disp_fundamental(R, _disp_figures(R, 2)),
    "dispersion.scatter.R4": lambda R: _disp_scatter(R, _disp_figures(R, 4)),
    "dispersion.scatter.R2": lambda R: _disp_scatter(R, _disp_figures(R, 2)),
    "assembly.bonds.R4": lambda R: span(assembly_stats(R)[0.25]["bonds"], fmt=lambda v: f"{v:.0f}"),
    "assembly.bonds.R2": lambda R: span(assembly_stats(R)[0.5]["bonds"], fmt=lambda v: f"{v:.0f}"),
})
for _r in ROUTES:
    VALUES[f"overlap.{_r}"] = v_overlap(_r)
VALUES["bonds.R4"] = v_bonds("fig02")       # the default seed's network at R/4 (Trent's Fig. 2)
VALUES["bonds.R2"] = v_bonds("fig03")       # ... and at R/2 (Fig. 3)


# --- the material speed (docs/material_speed.md) ---------------------------------------------
# the small ladder of `make run` (results/paper/) and the full one recorded in docs/data/material_full/
MAT_SMALL = "paper/material_speed.csv"
COL_SMALL = "paper/column_check.csv"
MAT_FULL = "material_full/material_speed.csv"
COL_FULL = "material_full/column_check.csv"
SEAM_FULL = "material_full/seam_check.csv"
PROV_FULL = "material_full/provenance.json"
PAPER_RESULTS = "config/paper_results.csv"
MAT_COLUMNS = ("figure", "cell_size_m", "n_discs_mean", "n_seeds", "c_P_m_s", "c_P_low_m_s", "c_P_high_m_s",
               "c_S_m_s", "c_S_low_m_s", "c_S_high_m_s", "c_P_x_m_s", "C11_Pa", "C22_Pa",
               "wrapping_probability", "c_P_change_per_doubling", "c_P_half_width_rel", "seam_excess_mean",
               "seam_excess_low", "seam_excess_high", "l_rve_m")


def mm(x: float) -> str:
    return "n/a" if not math.isfinite(x) else f"{1e3 * x:g}"


def _ladder(R: Results, full: bool) -> Table:
    t = R.recorded.table(MAT_FULL) if full else R.table(MAT_SMALL)
    t.need(*MAT_COLUMNS)
    return t


def _columns(R: Results, full: bool) -> Table:
    t = R.recorded.table(COL_FULL) if full else R.table(COL_SMALL)
    t.need("figure", "length_m", "width_factor", "n_seeds", "c_static_m_s", "c_static_low_m_s",
           "c_static_high_m_s", "cell_size_m", "static_over_cell", "static_over_cell_low",
           "static_over_cell_high", "meets", "c_cell_same_width_m_s", "static_over_same_width",
           "static_over_same_width_low", "static_over_same_width_high", "excess_length_m")
    return t


def _figures(t: Table) -> list[int]:
    return sorted({int(num(r["figure"])) for r in t.rows})


def _shown_figures(t: Table) -> list[int]:
    """Fig. 10 is Fig. 8 × 1/√2 exactly (same packing, half the modulus): not repeated in the long tables."""
    figs = _figures(t)
    return [f for f in figs if not (f == 10 and 8 in figs)]


def _sizes(t: Table, figure: int) -> list[dict]:
    return sorted(t.where(figure=figure), key=lambda r: num(r["cell_size_m"]))


def material_value(t: Table, figure: int) -> tuple[dict, bool]:
    """The row the material speed stands on: the one at ℓ_RVE, else the largest size (not converged)."""
    rows = _sizes(t, figure)
    if not rows:
        raise ResultsError(f"{t.path}: no rows of figure {figure}")
    l_rve = num(rows[0]["l_rve_m"])
    if math.isfinite(l_rve):
        at = [r for r in rows if _same(r["cell_size_m"], l_rve)]
        if len(at) != 1:
            raise ResultsError(f"{t.path}: figure {figure}: l_rve_m {l_rve} is not one of the sizes")
        return at[0], True
    return rows[-1], False


def _cp(t: Table, r: dict) -> str:
    return interval(t.get(r, "c_P_m_s"), t.get(r, "c_P_low_m_s"), t.get(r, "c_P_high_m_s"))


def _material_cell(t: Table, figure: int) -> str:
    r, conv = material_value(t, figure)
    return _cp(t, r) if conv else f"≤ {_cp(t, r)}"


def _l_rve_cell(t: Table, figure: int) -> str:
    r, conv = material_value(t, figure)
    return f"{mm(t.get(r, 'l_rve_m'))} mm" if conv else f"not converged at {mm(t.get(r, 'cell_size_m'))} mm"


def _rel_ci(t: Table, r: dict, m: str, lo: str, hi: str) -> str:
    a, b, c = (t.get(r, k) for k in (m, lo, hi))
    if not math.isfinite(a):
        return "n/a"
    if not (math.isfinite(b) and math.isfinite(c)):
        return pct(a)
    return f"{pct(a)} [{pct(b).replace(' %', '')}, {pct(c).replace(' %', '')}]"


def _ladder_note(R: Results, full: bool) -> str:
    t = _ladder(R, full)
    f0 = _figures(t)[0]
    rows = _sizes(t, f0)
    sizes = ", ".join(mm(t.get(r, "cell_size_m")) for r in rows)
    seeds = ", ".join(f"{t.get(r, 'n_seeds'):.0f}" for r in rows)
    if full:
        prov = R.recorded.json(PROV_FULL)
        a, rho = (R.recorded.key(PROV_FULL, k) for k in ("alpha", "density_kg_m3"))
        return (f"Full ladder recorded in `docs/data/material_full/` (`make material-full`; made "
                f"{str(R.recorded.key(PROV_FULL, 'made_utc'))[:10]}, code {prov.get('code_version', 'unknown')}): "
                f"cells of {sizes} mm, {seeds} seeds; α = {fixed(num(a), 3)}, ρ = {grouped(num(rho))} kg/m³ "
                f"({prov.get('alpha_density_source', 'unknown')}).")
    return f"Small ladder of `make run` (`results/{MAT_SMALL}`): cells of {sizes} mm, {seeds} seeds."


def _b_ladder(full: bool):
    def block(R: Results) -> str:
        t = _ladder(R, full)
        rows = []
        for f in _shown_figures(t):
            for r in _sizes(t, f):
                cs = interval(t.get(r, "c_S_m_s"), t.get(r, "c_S_low_m_s"), t.get(r, "c_S_high_m_s"))
                ch = t.get(r, "c_P_change_per_doubling")
                rows.append([f, mm(t.get(r, "cell_size_m")), f"{t.get(r, 'n_discs_mean'):.0f}",
                             f"{t.get(r, 'n_seeds'):.0f}", _cp(t, r), pct(ch) if math.isfinite(ch) else "–",
                             f"±{100 * t.get(r, 'c_P_half_width_rel'):.1f} %", cs, sig(t.get(r, "c_P_x_m_s")),
                             fixed(t.get(r, "C22_Pa") / t.get(r, "C11_Pa"), 2),
                             _rel_ci(t, r, "seam_excess_mean", "seam_excess_low", "seam_excess_high")])
        return (_ladder_note(R, full) + "\n\n" + md_table(
            ["Fig.", "S (mm)", "discs", "seeds", "c_P (m/s) [95 %]", "change per doubling", "half-width",
             "c_S (m/s) [95 %]", "c_P,x (m/s)", "C₂₂/C₁₁", "seam excess [95 %]"], rows))
    block.__doc__ = (f"The {'full (recorded)' if full else 'make-run'} ladder: c_P, c_S, c_P,x, "
                     "anisotropy, seam excess per size and figure.")
    return block


def _paper_speed(R: Results, figure: int) -> float:
    t = Results(R.repo, R.repo, hint="the paper's reported values").table(PAPER_RESULTS)
    return t.get(t.one(figure=figure), "wave_speed_m_s")


def _b_material_speed(full: bool):
    def block(R: Results) -> str:
        t = _ladder(R, full)
        rows = []
        for f in _figures(t):
            r, conv = material_value(t, f)
            cs = interval(t.get(r, "c_S_m_s"), t.get(r, "c_S_low_m_s"), t.get(r, "c_S_high_m_s"))
            paper = _paper_speed(R, f)
            ratio = paper / t.get(r, "c_P_m_s")
            rows.append([f"Fig. {f}", _material_cell(t, f), _l_rve_cell(t, f), cs, sig(paper),
                         f"{'' if conv else '≥ '}{ratio:.2f}"])
        return (_ladder_note(R, full) + " The material speed stands on ℓ_RVE where the ladder converges, "
                "else on its largest size (an upper bound, ≤). Trent's 32 mm specimen: his reported speed "
                f"(`{PAPER_RESULTS}`) over the material speed.\n\n"
                + md_table(["figure", "material c_P (m/s) [95 %]", "ℓ_RVE", "c_S (m/s) [95 %]",
                            "Trent, 32 mm (m/s)", "32 mm / material"], rows))
    block.__doc__ = (f"Per figure, from the {'full (recorded)' if full else 'make-run'} ladder: the material "
                     "P speed at ℓ_RVE (or ≤ at the largest size), ℓ_RVE, c_S, Trent's 32 mm against it.")
    return block


def _b_columns(full: bool):
    def block(R: Results) -> str:
        t = _columns(R, full)
        rows = []
        for f in _shown_figures(t):
            sub = sorted(t.where(figure=f), key=lambda r: (num(r["width_factor"]), num(r["length_m"])))
            for r in sub:
                rows.append([f, f"{t.get(r, 'width_factor'):g} ×", mm(t.get(r, "length_m")),
                             f"{t.get(r, 'n_seeds'):.0f}",
                             interval(t.get(r, "c_static_m_s"), t.get(r, "c_static_low_m_s"), t.get(r, "c_static_high_m_s")),
                             sig(t.get(r, "c_cell_same_width_m_s")),
                             interval(t.get(r, "static_over_same_width"), t.get(r, "static_over_same_width_low"),
                                      t.get(r, "static_over_same_width_high"), fmt=lambda v: fixed(v, 3)),
                             f"{1e3 * t.get(r, 'excess_length_m'):.1f}".replace("-", "−"),
                             f"{mm(t.get(r, 'cell_size_m'))} mm: " + interval(
                                 t.get(r, "static_over_cell"), t.get(r, "static_over_cell_low"),
                                 t.get(r, "static_over_cell_high"), fmt=lambda v: fixed(v, 3)),
                             "yes" if t.get(r, "meets") else "no"])
        src = "`docs/data/material_full/column_check.csv`" if full else f"`results/{COL_SMALL}`"
        return (f"{src}; the cell of the column's own width, and the cell the material speed stands on.\n\n"
                + md_table(["Fig.", "W", "L (mm)", "columns", "c_static (m/s) [95 %]", "same-width cell (m/s)",
                            "static / same-width", "excess length (mm)", "static / material cell", "meets"], rows))
    block.__doc__ = f"The static column check ({'full, recorded' if full else 'make run'}): c_static against the cells."
    return block


def b_seam_full(R: Results) -> str:
    """The seam check of the full run: c_P(S × S) / c_P(S × 2S) from the same deposits."""
    t = R.recorded.table(SEAM_FULL)
    t.need("figure", "cell_size_m", "n_seeds", "ratio", "ratio_low", "ratio_high", "seam_excess_short",
           "seam_excess_tall", "agrees")
    rows = []
    for f in _shown_figures(t):
        r = t.one(figure=f)
        rows.append([f, mm(t.get(r, "cell_size_m")), f"{t.get(r, 'n_seeds'):.0f}",
                     interval(t.get(r, "ratio"), t.get(r, "ratio_low"), t.get(r, "ratio_high"),
                              fmt=lambda v: fixed(v, 3)),
                     pct(t.get(r, "seam_excess_short")), pct(t.get(r, "seam_excess_tall")),
                     "yes" if t.get(r, "agrees") else "no"])
    return ("`docs/data/material_full/seam_check.csv`.\n\n"
            + md_table(["Fig.", "S (mm)", "deposits", "c_P(S × S) / c_P(S × 2S) [95 %]", "seam excess, S × S",
                        "S × 2S", "1 inside"], rows))


def b_material_ladders(R: Results) -> str:
    """The two ladders: sizes, discs per cell, seeds per size and where they are."""
    out = []
    for full, name, where in ((False, "`make run` (schema defaults)", "results/paper/material_speed.{csv,md,nc}"),
                              (True, "`make material-full` (config/material_full.yaml)",
                               "docs/data/material_full/ (recorded; results/material_full/)")):
        t = _ladder(R, full)
        rows = _sizes(t, _figures(t)[0])
        out.append([name, ", ".join(mm(t.get(r, "cell_size_m")) for r in rows),
                    ", ".join(grouped(t.get(r, "n_discs_mean"), 50 if t.get(r, "n_discs_mean") > 1000 else 10)
                              for r in rows),
                    ", ".join(f"{t.get(r, 'n_seeds'):.0f}" for r in rows), where])
    return md_table(["ladder", "sizes (mm)", "discs per cell (≈)", "seeds per size", "where"], out)


def _all_rows(t: Table, figures=None) -> list[dict]:
    return [r for r in t.rows if figures is None or int(num(r["figure"])) in figures]


def v_anisotropy(R: Results) -> str:
    t = _ladder(R, True)
    return span([t.get(r, "C22_Pa") / t.get(r, "C11_Pa") for r in t.rows], fmt=lambda v: fixed(v, 1))


def v_anisotropy_growth(figure):
    def value(R):
        t = _ladder(R, True)
        rows = _sizes(t, figure)
        a = [t.get(r, "C22_Pa") / t.get(r, "C11_Pa") for r in (rows[0], rows[-1])]
        return f"{fixed(a[0], 2)} → {fixed(a[1], 2)} from {mm(t.get(rows[0], 'cell_size_m'))} to {mm(t.get(rows[-1], 'cell_size_m'))} mm"
    return value


def v_changes(figure):
    def value(R):
        t = _ladder(R, True)
        return ", ".join(pct(t.get(r, "c_P_change_per_doubling")) for r in _sizes(t, figure)
                         if math.isfinite(t.get(r, "c_P_change_per_doubling")))
    return value


def v_wrapping(R: Results) -> str:
    t = _ladder(R, True)
    return fixed(min(t.get(r, "wrapping_probability") for r in t.rows), 2)


def v_small_half_width(R: Results) -> str:
    t = _ladder(R, False)
    top = max(num(r["cell_size_m"]) for r in t.rows)
    return span([100 * t.get(r, "c_P_half_width_rel") for r in t.where(cell_size_m=top)],
                fmt=lambda v: f"{v:.0f}") + f" % at {mm(top)} mm"


def v_material(figure):
    return lambda R: _material_cell(_ladder(R, True), figure) + " m/s"


def v_l_rve(figure):
    return lambda R: _l_rve_cell(_ladder(R, True), figure)


def v_specimen_ratio(figure):
    def value(R):
        t = _ladder(R, True)
        r, conv = material_value(t, figure)
        return f"{'' if conv else '≥ '}{_paper_speed(R, figure) / t.get(r, 'c_P_m_s'):.2f}"
    return value


def v_column_same_width(which):
    """static / same-width cell at the longest columns (span of means), or the excess length below it."""
    def value(R):
        t = _columns(R, True)
        top = max(num(r["length_m"]) for r in t.rows)
        if which == "longest":
            return span([t.get(r, "static_over_same_width") for r in t.where(length_m=top)],
                        fmt=lambda v: fixed(v, 2)) + f" at L = {mm(top)} mm"
        rows = [r for r in t.rows if num(r["length_m"]) < top]
        return span([1e3 * t.get(r, "excess_length_m") for r in rows], fmt=lambda v: f"{v:.0f}") + \
            f" mm at L < {mm(top)} mm"
    return value


def v_columns_meet(R: Results) -> str:
    """How many of the longest columns meet the material cell, per figure."""
    t = _columns(R, True)
    top = max(num(r["length_m"]) for r in t.rows)
    parts = []
    for f in _shown_figures(t):
        rows = t.where(length_m=top, figure=f)
        parts.append(f"Fig. {f} {sum(bool(t.get(r, 'meets')) for r in rows)} of {len(rows)}")
    return ", ".join(parts) + f" (L = {mm(top)} mm)"


def v_seam_ratio(R: Results) -> str:
    t = R.recorded.table(SEAM_FULL)
    t.need("ratio", "figure")
    return span([t.get(r, "ratio") for r in t.rows], fmt=lambda v: fixed(v, 2))


def v_seam_excess_large(R: Results) -> str:
    """The seam excess of the full ladder's two largest sizes (means, every figure)."""
    t = _ladder(R, True)
    sizes = sorted({num(r["cell_size_m"]) for r in t.rows})[-2:]
    vals = [100 * t.get(r, "seam_excess_mean") for r in t.rows if num(r["cell_size_m"]) in sizes]
    f = lambda v: f"{v:+.1f}".replace("-", "−")
    return f"{f(min(vals))} to {f(max(vals))} % at {' and '.join(mm(s) for s in sizes)} mm"


BLOCKS.update({
    "material_headline": _b_material_speed(True),
    "material_speed_small": _b_material_speed(False),
    "material_ladders": b_material_ladders,
    "material_ladder_full": _b_ladder(True),
    "material_ladder_small": _b_ladder(False),
    "material_columns_full": _b_columns(True),
    "material_columns_small": _b_columns(False),
    "material_seam_full": b_seam_full,
})
VALUES.update({
    "material.anisotropy": v_anisotropy,
    "material.wrapping": v_wrapping,
    "material.small.half_width": v_small_half_width,
    "material.columns.longest": v_column_same_width("longest"),
    "material.columns.excess_length": v_column_same_width("excess"),
    "material.columns.meet": v_columns_meet,
    "material.seam.ratio": v_seam_ratio,
    "material.seam.excess_large": v_seam_excess_large,
})
for _f in (8, 10, 11, 12):
    VALUES[f"material.fig{_f}"] = v_material(_f)
    VALUES[f"material.fig{_f}.l_rve"] = v_l_rve(_f)
    VALUES[f"material.fig{_f}.specimen_ratio"] = v_specimen_ratio(_f)
    VALUES[f"material.fig{_f}.changes"] = v_changes(_f)
    VALUES[f"material.fig{_f}.anisotropy"] = v_anisotropy_growth(_f)


def describe() -> str:
    lines = ["blocks (on lines of their own):"]
    lines += [f"  {k:24s} {(f.__doc__ or '').strip().splitlines()[0]}" for k, f in BLOCKS.items()]
    lines += ["values (inline):"] + [f"  {k}" for k in VALUES]
    return "\n".join(lines)


# --- the generated page and the marked blocks -----------------------------------------------
def results_page(R: Results) -> str:
    """docs/results.md: the study's headline tables, every number from results/."""
    est = headline_estimator(R)

    def section(title, name, note=""):
        return [f"## {title}", ""] + ([note, ""] if note else []) + [BLOCKS[name](R), ""]

    out = ["# Results of the default study", "",
           "<!-- Generated by `python -m tools.docs_numbers` from results/ (written by `make run`); "
           "do not edit: `python -m tools.docs_numbers --check` fails when this page differs. -->", "",
           f"Calibration seeds {seed_list(R.key('paper/calibration.json', 'calibration_seeds'))}, the "
           f"validation seeds of `config/config.yaml`, headline estimator "
           f"`{est}`, headline route `{ROUTES[0]}`. Means with bootstrap 95 % intervals. What each "
           "number means: [calibration.md](calibration.md).", ""]
    out += section("Wave speeds against the paper", "headline_speeds", f"`results/{WAVE}`.")
    out += section("Every route", "speeds_routes", "Validation-seed means; the side routes as errors against the paper.")
    out += section("Calibration routes", "calibration_routes", "`results/paper/calibration.json`.")
    out += section("Cement admissibility on the calibration seeds", "admissibility")
    out += section("Checks that could have failed", "predictions",
                   f"{v_predictions_count(R)} (`results/{PRED}`).")
    out += section("Cycle convention", "cycle_convention", f"`results/{CYCLE}`.")
    for title, name, rel in (("The unstated choices (sensitivity sweeps)", "sensitivity", SENSITIVITY),
                             ("The α scan", "alpha_scan", ALPHA_SCAN),
                             ("Assemblies", "assembly_statistics", "assemblies"),
                             ("DEM against its continuum twin", "comparison", COMPARISON),
                             ("Moduli against coordination", "effective_medium", EMT),
                             ("Rigidity threshold", "effective_medium_fit", EMT_FIT),
                             ("Dispersion of periodic cells", "dispersion", DISP),
                             ("Size convergence (the small study of make run)", "size_convergence", SIZE)):
        try:
            out += section(title, name)
        except ResultsError as e:
            if (R.root / rel).exists():
                raise
            out += [f"## {title}", "", f"Not in this results folder ({e}).", ""]
    return "\n".join(out).rstrip() + "\n"


def seed_list(seeds) -> str:
    """0–9 for a run of consecutive seeds, else the list."""
    seeds = sorted(int(x) for x in seeds)
    if seeds and seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 2:
        return f"{seeds[0]}–{seeds[-1]}"
    return ", ".join(map(str, seeds))


def fill(text: str, R: Results, where: str = "page") -> str:
    """``text`` with every marked block regenerated; an unknown name is an error."""
    def sub(m):
        name, body = m.group("name"), m.group("body")
        if name in BLOCKS:
            return f"<!-- results:{name} -->\n{BLOCKS[name](R).strip()}\n<!-- /results -->"
        if name in VALUES:
            if "\n" in body:
                raise ResultsError(f"{where}: the value marker {name!r} spans lines; values are inline")
            return f"<!-- results:{name} -->{VALUES[name](R)}<!-- /results -->"
        raise ResultsError(f"{where}: unknown results marker {name!r} (known: {', '.join([*BLOCKS, *VALUES])})")
    opened = text.count("<!-- results:")
    if opened != len(MARKER.findall(text)) or text.count("<!-- /results -->") != opened:
        raise ResultsError(f"{where}: a results marker is not closed by <!-- /results --> (or is nested)")
    return MARKER.sub(sub, text)


def pages(root: Path = ROOT) -> list[Path]:
    return [p for p in [root / "README.md", *sorted((root / "docs").glob("*.md"))]
            if p.exists() and p.relative_to(root).as_posix() != RESULTS_PAGE]


def generate(R: Results, root: Path = ROOT) -> dict[Path, tuple[str, str]]:
    """{page: (committed text, generated text)} for every page with markers, and docs/results.md."""
    out = {}
    for p in pages(root):
        old = p.read_text()
        if "<!-- results:" in old:
            out[p] = (old, fill(old, R, p.relative_to(root).as_posix()))
    rp = root / RESULTS_PAGE
    out[rp] = (rp.read_text() if rp.exists() else "", results_page(R))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.docs_numbers", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", type=Path, default=ROOT / "results", help="results folder (default %(default)s)")
    ap.add_argument("--root", type=Path, default=ROOT, help=argparse.SUPPRESS)
    ap.add_argument("--check", action="store_true", help="write nothing; exit 1 with a diff when a page differs")
    ap.add_argument("--list", action="store_true", help="print the marker names")
    args = ap.parse_args(argv)
    if args.list:
        print(describe())
        return 0
    try:
        gen = generate(Results(args.results, args.root), args.root)
    except ResultsError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    stale = 0
    for path, (old, new) in gen.items():
        if old == new:
            continue
        rel = path.relative_to(args.root).as_posix()
        if args.check:
            stale += 1
            sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), new.splitlines(True),
                                                       f"{rel} (committed)", f"{rel} (from {args.results})"))
        else:
            path.write_text(new)
            print(f"updated {rel}")
    if args.check:
        if stale:
            print(f"error: {stale} page(s) differ from what results/ gives; run `python -m tools.docs_numbers` "
                  "after `make run` and commit them", file=sys.stderr)
            return 1
        print(f"docs_numbers: {len(gen)} page(s) agree with {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
