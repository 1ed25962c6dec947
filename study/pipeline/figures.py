"""Figures of a sweep (matplotlib object API, headless), laid out from the sweep's own dimensions.

:func:`view` reads a sweep Dataset into a :class:`SweepView`: the x axis is the mechanical
coordination z_mech when the bond cut-off is swept (it sets the coordination; the seed mean of
z_mech per point), else the first swept parameter; the next swept parameter is the colour (one
colour per level, the same in every panel), the next ones the panels (small multiples); swept
parameters with one value are named in the title. Every figure names the estimator, the
statistic and its interval (study.pipeline.sweep_table.INTERVAL: geometric mean over the valid seeds with its
95 % log-t interval as error bars, none below study.tools.tables.MIN_SEEDS seeds: a hollow marker),
and the runs that are not drawn (invalid networks, estimator without a speed).

Figures: the speed against x; the speed per sqrt(E / rho) (with E swept the collapse of the E
levels is exact by construction, the model being linear in E: checked and said, and the levels
drawn once); the FEM twin, Eq. 3 and the quasi-static speed over the DEM speed, with the DEM-FEM
misfit; the P-wave modulus with its affine bound.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import NullFormatter

SIZE = (4.6, 3.2)
# dimension -> (label, scale, unit) for the shipped sweeps' parameters; any other is named by its
# config path and its units attribute
LABELS = {"modulus": ("E", 1e-9, "GPa"), "cutoff_gap": ("cut-off", 1e3, "mm"),
          "intact_fraction": ("intact fraction", 1.0, "")}
MARKERS = "osD^vP*X"
DODGE = 0.012          # x offset per colour level, as a share of the x range (said on the figure)


@dataclass
class Dim:
    name: str                   # the Dataset's dimension / coordinate
    path: str                   # its config path
    levels: list
    label: str
    scale: float = 1.0
    unit: str = ""
    cats: list = None           # non-numeric values (damping.type): levels are their indices

    def text(self, v) -> str:
        """One level as text: 'E 10 GPa', 'bonds.poisson 0.3', 'damping.type rayleigh'."""
        if self.cats:
            return f"{self.label} {self.cats[int(v)]}"
        return f"{self.label} {float(v) * self.scale:g}" + (f" {self.unit}" if self.unit else "")

    def named(self) -> str:
        """The label with its config path: 'E [bonds.modulus]', 'bonds.poisson'."""
        return self.label + (f" [{self.path}]" if self.label != self.path else "")

    def axis(self) -> str:
        return self.label + (f" ({self.unit})" if self.unit else "") + (
            f" [{self.path}]" if self.label != self.path else "")


@dataclass
class SweepView:
    frame: object               # per-run pandas frame of the headline estimator (sweep_table.sweep_frame)
    estimator: str
    x: Dim                      # the swept parameter along x, or the cut-off (x = z_mech)
    x_is_zmech: bool
    colour: Dim | None
    facets: list = field(default_factory=list)     # Dims whose level combinations are the panels
    fixed: list = field(default_factory=list)      # swept with a single value
    invalid: str = ""                              # the runs not drawn, as text
    name: str = "sweep"
    warning: str = ""

    @property
    def dims(self):
        return [self.x] + ([self.colour] if self.colour else []) + self.facets

    def panels(self):
        """[(title, frame)] over the level combinations of the facet dimensions."""
        import itertools
        if not self.facets:
            return [("", self.frame)]
        out = []
        for combo in itertools.product(*[d.levels for d in self.facets]):
            sel = np.ones(len(self.frame), bool)
            for d, v in zip(self.facets, combo):
                sel &= np.isclose(self.frame[d.name].to_numpy(float), float(v))
            out.append((", ".join(d.text(v) for d, v in zip(self.facets, combo)), self.frame[sel]))
        return out


def _dim(ds, name) -> Dim:
    path = ds[name].attrs.get("config_path", name)
    raw = np.asarray(ds[name].values).ravel()
    if raw.dtype.kind not in "fiub":
        cats = sorted({str(v) for v in raw})
        return Dim(name, path, [float(k) for k in range(len(cats))], path, cats=cats)
    levels = sorted({float(v) for v in raw})
    if name in LABELS:
        lab, sc, unit = LABELS[name]
    else:
        u = str(ds[name].attrs.get("units", "1"))
        lab, sc, unit = path, 1.0, ("" if u == "1" else u)
    return Dim(name, path, levels, lab, sc, unit)


def _invalid_text(ds, frame, x: Dim) -> str:
    """The runs a figure does not draw: invalid networks (with their reason) and valid runs
    whose estimator gave no speed, counted per level of the x parameter."""
    parts = []
    bad = frame[frame["valid"] != 1]
    for v in x.levels:
        at = np.isclose(frame[x.name].to_numpy(float), v)
        nb = int((at & (frame["valid"] != 1).to_numpy()).sum())
        if nb:
            parts.append(f"{x.text(v)}: {nb} of {int(at.sum())}")
    out = []
    if parts:
        why = ""
        if "invalid_reason" in ds and len(bad):
            flat = [str(r).split(":")[0] for r, ok in zip(np.asarray(ds["invalid_reason"].values).ravel(),
                                                           np.asarray(ds["valid"].values).ravel()) if ok != 1 and str(r)]
            why = " (" + "; ".join(sorted(set(flat))) + ")" if flat else ""
        out.append(f"not drawn, network not rigid{why}: " + ", ".join(parts) + " runs")
    nospeed = int(((frame["valid"] == 1) & ~np.isfinite(frame["wave_speed"].to_numpy(float))).sum())
    if nospeed:
        out.append(f"{nospeed} valid run(s) without a speed from the estimator (estimator_errors in sweep.nc)")
    return "; ".join(out)


def view(ds, estimator=None) -> SweepView:
    """The layout of a sweep's figures from its dimensions (module docstring)."""
    from .sweep_table import headline, sweep_frame, swept
    estimator = estimator or headline(ds)
    frame = sweep_frame(ds, estimator)
    dims = [_dim(ds, n) for n in swept(ds)]
    for d in dims:
        if d.cats:                       # text values: their index, the Dim names them
            frame[d.name] = frame[d.name].astype(str).map({c: float(k) for k, c in enumerate(d.cats)})
    multi = [d for d in dims if len(d.levels) > 1]
    fixed = [d for d in dims if len(d.levels) <= 1]
    cut = [d for d in multi if d.name == "cutoff_gap"]
    if cut:
        x, rest, zm = cut[0], [d for d in multi if d.name != "cutoff_gap"], True
    elif multi:
        x, rest, zm = multi[0], multi[1:], False
    else:                        # nothing varies but the seed: one point per figure
        x, rest, zm = (dims[0] if dims else Dim("seed", "seed", [0.0], "seed")), [], False
        fixed = [d for d in fixed if d is not x]
    name = str(ds.attrs.get("title", "sweep")).replace("bondwave sweep ", "")
    return SweepView(frame, estimator, x, zm, rest[0] if rest else None, rest[1:], fixed,
                     _invalid_text(ds, frame, x), name, str(ds.attrs.get("alpha_rho_warning", "")))


# --- drawing -------------------------------------------------------------------------------------
def _colours(v: SweepView) -> dict:
    """level -> colour of the colour dimension, the same in every panel."""
    if v.colour is None:
        return {None: "C0"}
    return {lev: f"C{k % 10}" for k, lev in enumerate(v.colour.levels)}


def _series(v: SweepView, frame, quantity):
    """{colour level: [(x, mean, low, high, n)]} over the x levels: ``quantity(frame) -> array``
    per run (NaN where none); the valid runs' seed statistics (study.pipeline.sweep_table._stat)."""
    from .sweep_table import _stat
    out = {}
    levels = v.colour.levels if v.colour else [None]
    ok = frame[frame["valid"] == 1]
    for lev in levels:
        sub = ok if lev is None else ok[np.isclose(ok[v.colour.name].to_numpy(float), lev)]
        pts = []
        for xv in v.x.levels:
            g = sub[np.isclose(sub[v.x.name].to_numpy(float), xv)]
            if not len(g):
                continue
            q = np.asarray(quantity(g), float)
            q = q[np.isfinite(q)]
            if not q.size:
                continue
            m, lo, hi, n = _stat(q, positive=bool((q > 0).all()))
            x = float(g["mechanical_coordination"].mean()) if v.x_is_zmech else xv * v.x.scale
            pts.append((x, m, lo, hi, n))
        out[lev] = sorted(pts)
    return out


def _dodge(v: SweepView, k) -> float:
    """x offset of the k-th colour level (DODGE of the x range per level, centred), so that equal
    values of two levels (the E levels of a linear model) do not hide each other."""
    if v.colour is None or len(v.colour.levels) < 2:
        return 0.0
    if v.x_is_zmech:
        z = v.frame.loc[v.frame["valid"] == 1, "mechanical_coordination"].to_numpy(float)
        z = z[np.isfinite(z)]
        span = max(float(z.max() - z.min()), 0.1 * float(abs(z.mean()))) if z.size else 0.0
    else:
        span = (max(v.x.levels) - min(v.x.levels)) * v.x.scale
    return (k - (len(v.colour.levels) - 1) / 2) * DODGE * span


def _draw(ax, pts, colour, marker, ls="-", dx=0.0):
    """Means joined by a line; 95 % intervals as error bars (filled marker); a mean of fewer
    than MIN_SEEDS seeds as a hollow marker without a bar."""
    from study.tools.tables import MIN_SEEDS
    if not pts:
        return
    x = np.array([p[0] for p in pts]) + dx
    m = np.array([p[1] for p in pts])
    ax.plot(x, m, ls=ls, color=colour, lw=0.9)
    full = np.array([p[4] >= MIN_SEEDS and math.isfinite(p[2]) for p in pts])
    if full.any():
        lo = np.array([p[2] for p in pts])[full]
        hi = np.array([p[3] for p in pts])[full]
        ax.errorbar(x[full], m[full], yerr=[m[full] - lo, hi - m[full]], fmt=marker, color=colour,
                    ms=3.5, elinewidth=0.9, capsize=2.5, ls="none")
    if (~full).any():
        ax.plot(x[~full], m[~full], marker, mfc="white", mec=colour, ms=3.5, ls="none")


def _xticks(axes, v: SweepView):
    """Text values along x: one tick per value, named."""
    if v.x.cats and not v.x_is_zmech:
        for ax in np.ravel(axes):
            ax.set_xticks(v.x.levels, v.x.cats)


def _xlim_floor(axes):
    """An x range of at least 10 % of its centre (one x level, or seeds of equal z_mech, would
    otherwise zoom into the dodge offsets)."""
    for ax in np.ravel(axes):
        lo, hi = ax.get_xlim()
        c = 0.5 * (lo + hi)
        if hi - lo < 0.1 * abs(c):
            ax.set_xlim(c - 0.05 * abs(c), c + 0.05 * abs(c))


def _grid(v: SweepView, ncols_q=1, width=4.4, height=2.9):
    """Figure with one row of quantity panels per facet combination (or one panel per facet
    combination when ``ncols_q`` is 1, wrapped in rows of 3)."""
    panels = v.panels()
    if ncols_q == 1:
        nc = min(3, len(panels))
        nr = math.ceil(len(panels) / nc)
    else:
        nc, nr = ncols_q, len(panels)
    fig = Figure(figsize=(width * nc ** 0.8 + 1.6, height * nr ** 0.9 + 0.9), layout="constrained")
    axes = np.atleast_2d(fig.subplots(nr, nc, squeeze=False, sharex=True))
    for ax in axes.ravel():
        ax.tick_params(labelsize=6)
    return fig, axes, panels


def _xlabel(v: SweepView) -> str:
    if v.x_is_zmech:
        return f"mechanical coordination z_mech (seed mean; set by {v.x.label} [{v.x.path}])"
    return v.x.axis()


def _describe(fig, v: SweepView, title, statistic=True, extra=(), markers=MARKERS):
    """Title (with the swept dimensions and their roles), legend outside the axes, footnote
    with the estimator, the statistic and the runs not drawn."""
    from study.tools.tables import INTERVALS, MIN_SEEDS

    from .sweep_table import INTERVAL, estimator_name
    import textwrap
    roles = [f"{v.x.named()}: x" + (" (as z_mech)" if v.x_is_zmech else "")]
    if v.colour:
        roles.append(f"{v.colour.named()}: colour")
    roles += [f"{d.named()}: panels" for d in v.facets]
    roles += [f"{d.text(d.levels[0]) if d.levels else d.label}" + (f" [{d.path}]" if d.label != d.path else "")
              + ": fixed" for d in v.fixed]
    width = int(fig.get_figwidth() * 17)
    head = "\n".join(textwrap.fill(t, width) for t in title.split("\n"))
    fig.suptitle(head + "\n" + textwrap.fill(f"sweep {v.name}; " + "; ".join(roles), width), fontsize=7)
    handles = []
    if v.colour:
        for k, (lev, c) in enumerate(_colours(v).items()):     # the marker each level is drawn with
            handles.append(Line2D([], [], color=c, marker=markers[k % len(markers)] if markers else "o", ms=3.5,
                                  lw=0.9, label=v.colour.text(lev)))
    handles += list(extra)
    if statistic:
        handles.append(Line2D([], [], color="0.3", marker="o", ms=3.5, ls="none",
                              label=f"filled, bar: {MIN_SEEDS}+ seeds, 95 % interval"))
        handles.append(Line2D([], [], color="0.3", marker="o", mfc="white", ms=3.5, ls="none",
                              label=f"hollow: < {MIN_SEEDS} seeds, no interval"))
    if handles:
        fig.legend(handles=handles, loc="outside right center", fontsize=5.5, frameon=False)
    notes = [f"estimator {estimator_name(v.estimator)}"]
    if statistic:
        notes.append(f"points: {INTERVALS[INTERVAL]}")
    if v.colour is not None and len(v.colour.levels) > 1:
        notes.append(f"colour levels offset along x by {100 * DODGE:g} % of its range each, so that equal "
                     "values stay visible")
    if v.invalid:
        notes.append(v.invalid)
    if v.warning:
        notes.append("WARNING AlphaRhoMismatch: " + v.warning)
    lines = [textwrap.fill(n, int(fig.get_figwidth() * 24)) for n in notes]
    fig.supxlabel("\n".join(lines), fontsize=5, x=0.01, ha="left")


def _panel_titles(axes, panels, ncols_q=1, qtitles=()):
    flat = axes.ravel()
    if ncols_q == 1:
        for ax, (t, _) in zip(flat, panels):
            ax.set_title(t, fontsize=7)
        for ax in flat[len(panels):]:
            ax.set_visible(False)
    else:
        for r, (t, _) in enumerate(panels):
            for c in range(ncols_q):
                axes[r, c].set_title(", ".join(s for s in (qtitles[c], t) if s), fontsize=6.5)


def _plot_quantity(v: SweepView, title, ylabel, quantity, extra_notes=(), floor0=True):
    fig, axes, panels = _grid(v)
    cols = _colours(v)
    for ax, (_, frame) in zip(axes.ravel(), panels):
        for k, (lev, pts) in enumerate(_series(v, frame, quantity).items()):
            _draw(ax, pts, cols[lev], MARKERS[k % len(MARKERS)] if v.colour else "o", dx=_dodge(v, k))
        ax.set_ylabel(ylabel, fontsize=6.5)
        ax.set_xlabel(_xlabel(v), fontsize=6.5)
        if floor0:
            ax.set_ylim(bottom=max(0.0, ax.get_ylim()[0]))
    _panel_titles(axes, panels)
    _xlim_floor(axes)
    _xticks(axes, v)
    _describe(fig, v, title)
    for n in extra_notes:
        fig.axes[0].annotate(n, (0.01, 0.01), xycoords="axes fraction", fontsize=5)
    return fig


# --- the figures ---------------------------------------------------------------------------------
def speed_vs_coordination(v: SweepView):
    """The headline DEM speed against x (z_mech or the first swept parameter)."""
    from .sweep_table import estimator_name
    what = "mechanical coordination" if v.x_is_zmech else v.x.label
    return _plot_quantity(v, f"DEM wave speed against {what}",
                          f"c (m/s), {estimator_name(v.estimator).split()[0]}",
                          lambda g: g["wave_speed"].to_numpy(float))


def _spread_over_E(v: SweepView, quantity):
    """Max relative spread of ``quantity`` (per run) across the E levels at fixed other
    parameters and seed (None if E is not swept or no two E levels have a value)."""
    if not any(d.name == "modulus" for d in v.dims):
        return None
    f = v.frame[v.frame["valid"] == 1].copy()
    f["q"] = np.asarray(quantity(f), float)
    keys = [k for k in [d.name for d in v.dims if d.name != "modulus"] + ["seed"] if k in f]
    spread = []
    for _, g in f.groupby(keys):
        q = g["q"].to_numpy(float)
        q = q[np.isfinite(q)]
        if q.size > 1:
            spread.append(float((q.max() - q.min()) / abs(q.mean())))
    return max(spread) if spread else None


def _merge_E(v: SweepView, quantity, what):
    """(view, title line): with E swept and ``quantity`` the same at every E to round-off (the
    model is linear in E, so a stiffness over E or a speed over sqrt(E) does not move: exact by
    construction), the E levels drawn once, at the lowest E, and a line saying so; else the view
    as it is and the spread found."""
    import dataclasses
    spread = _spread_over_E(v, quantity)
    if spread is None:
        return v, ""
    if spread >= 1e-6:
        return v, f"{what} differs by up to {100 * spread:.2g} % between the E levels"
    E = next(d for d in v.dims if d.name == "modulus")
    keep = np.isclose(v.frame["modulus"].to_numpy(float), E.levels[0])
    rest = [d for d in ([v.colour] if v.colour else []) + v.facets if d.name != "modulus"]
    w = dataclasses.replace(v, frame=v.frame[keep], colour=rest[0] if rest else None, facets=rest[1:])
    levels = ", ".join(f"{e * E.scale:g}" for e in E.levels)
    return w, (f"{E.named()} = {levels} {E.unit} collapse exactly (max relative spread {spread:.1g}): "
               f"the model is linear in E, so by construction; drawn once, at {E.text(E.levels[0])}")


def _c_norm(g):
    return g["wave_speed"] / np.sqrt(g["bond_modulus"] / g["disc_density"])


def collapse(v: SweepView):
    """c / sqrt(E / rho) against x. With E swept the E levels give the same number to round-off
    (the model is linear in E: the collapse is exact by construction); that is checked, said on
    the figure and the levels are drawn once (the lowest E), so the figure shows the speed per
    unit sqrt(E / rho) against the microstructure."""
    w, line = _merge_E(v, _c_norm, "c / sqrt(E / rho)")
    title = "normalised speed c / sqrt(E / rho) (E bond modulus, rho disc density)" + (f"\n{line}" if line else "")
    return _plot_quantity(w, title, "c / sqrt(E / rho)", _c_norm)


RATIOS = (("fem_speed", "FEM twin / DEM", "FEM twin (M = C22, resonance) / DEM"),
          ("eq3_speed_fitted", "Eq. 3 fitted / DEM", "Eq. 3 with the fitted E, nu, rho_eff / DEM"),
          ("static_speed", "quasi-static / DEM", "quasi-static sqrt(C22 / rho_eff) / DEM"))


def dem_fem_eq3(v: SweepView):
    """Per panel row (facet level): the FEM twin's, Eq. 3's and the quasi-static speed over the
    DEM's (both at the acoustic length; 1 = agreement) and the DEM-FEM misfit of the region
    histories, against x, coloured by the colour dimension."""
    qs = [(lambda g, k=k: g[k].to_numpy(float) / g["dem_speed_acoustic"].to_numpy(float), short, long_)
          for k, short, long_ in RATIOS]
    qs.append((lambda g: g["misfit"].to_numpy(float), "DEM-FEM misfit", "normalised RMS misfit"))
    fig, axes, panels = _grid(v, ncols_q=len(qs), width=2.6, height=2.2)
    cols = _colours(v)
    ok = v.frame[v.frame["valid"] == 1]
    med = float(np.nanmedian(ok["misfit"])) if np.isfinite(ok["misfit"]).any() else math.nan
    n_mis = int(np.isfinite(ok["misfit"].to_numpy(float)).sum())
    for r, (_, frame) in enumerate(panels):
        for c, (q, short, long_) in enumerate(qs):
            ax = axes[r, c]
            for k, (lev, pts) in enumerate(_series(v, frame, q).items()):
                _draw(ax, pts, cols[lev], MARKERS[k % len(MARKERS)] if v.colour else "o", dx=_dodge(v, k))
            if c < len(RATIOS):
                ax.axhline(1.0, color="k", lw=0.6, ls=":")
            else:
                ax.axhline(med, color="0.4", lw=0.6, ls="--")
            ax.set_ylabel(long_, fontsize=6)
            ax.set_xlabel("mechanical coordination z_mech" if v.x_is_zmech else v.x.axis(), fontsize=6)
    _panel_titles(axes, panels, len(qs), [q[1] for q in qs])
    _xlim_floor(axes)
    _xticks(axes, v)
    extra = [Line2D([], [], color="k", lw=0.6, ls=":", label="1: continuum = DEM"),
             Line2D([], [], color="0.4", lw=0.6, ls="--",
                    label=f"misfit median {med:.2f} ({n_mis} runs)" if math.isfinite(med) else "no misfit")]
    _describe(fig, v, "continuum against DEM: speed ratios (acoustic length) and the DEM-FEM misfit"
              + (f"; median misfit {med:.2f} over {n_mis} valid runs" if math.isfinite(med) else ""), extra=extra)
    return fig


def modulus_vs_coordination(v: SweepView):
    """C22 / E (relaxed, non-affine: solid) and its affine (Voigt) bound (dashed) against x; with
    E swept and C22 / E the same at every E (linear model), the E levels drawn once (said)."""
    v, line = _merge_E(v, lambda g: g["C22"] / g["bond_modulus"], "C22 / E")
    fig, axes, panels = _grid(v)
    cols = _colours(v)
    for ax, (_, frame) in zip(axes.ravel(), panels):
        for var, ls, mk in (("C22", "-", "o"), ("C22_affine", "--", "^")):
            for k, (lev, pts) in enumerate(_series(v, frame, lambda g, var=var: g[var] / g["bond_modulus"]).items()):
                _draw(ax, pts, cols[lev], mk, ls, dx=_dodge(v, k))
        ax.set_ylabel("C22 / E (E bond modulus)", fontsize=6.5)
        ax.set_xlabel(_xlabel(v), fontsize=6.5)
        ax.set_ylim(bottom=0)
    _panel_titles(axes, panels)
    _xlim_floor(axes)
    _xticks(axes, v)
    what = "mechanical coordination z_mech" if v.x_is_zmech else v.x.label
    extra = [Line2D([], [], color="k", marker="o", ms=3.5, lw=0.9, label="relaxed C22 / E (non-affine)"),
             Line2D([], [], color="k", marker="^", ms=3.5, lw=0.9, ls="--", label="affine (Voigt) bound")]
    _describe(fig, v, f"P-wave modulus C22 / E against {what}, with the affine bound"
              + (f"\n{line}" if line else ""), extra=extra,
              markers="")
    return fig


FIGURES = {"speed_vs_coordination": speed_vs_coordination, "collapse": collapse,
           "dem_fem_eq3": dem_fem_eq3, "modulus_vs_coordination": modulus_vs_coordination}


# --- dispersion (study/paper/dispersion.py) -------------------------------------------------------
def dispersion(ds, figure):
    """Phase speed and omega against k for P and S along y (sample axis) and x, one figure:
    the median over seeds with the seed range as a band, the continuum line omega = c k of the
    Christoffel speeds of the relaxed moduli (seed mean), and the column's fundamental."""
    sub = ds.sel(figure=figure)
    k = ds["k"].values
    k0 = float(sub["fundamental_k"])
    fig = Figure(figsize=(7.0, 5.0), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True)
    colours = {"P": "C0", "S": "C3"}
    for col, d in enumerate(ds["direction"].values):
        for b in ds["branch"].values:
            sel = sub.sel(direction=d, branch=b)
            c_cont = float(np.nanmean(sel["speed_christoffel"].values))
            for row, var in enumerate(("phase_velocity", "omega")):
                ax = axes[row, col]
                v = sel[var].values                               # seed x k
                if not np.isfinite(v).any():
                    continue
                ax.fill_between(k, np.nanmin(v, axis=0), np.nanmax(v, axis=0), color=colours[b],
                                alpha=0.25, lw=0, label=f"{b}: seed range ({v.shape[0]} seeds)")
                med = np.nanmedian(v, axis=0)
                mixed = np.nanmedian(sel["plane_wave_weight"].values, axis=0) < 0.5
                ax.plot(k, med, "-", color=colours[b], lw=1)
                ax.plot(k[~mixed], med[~mixed], "o", color=colours[b], ms=2.5,
                        label=f"{b}: Bloch, median over seeds")
                ax.plot(k[mixed], med[mixed], "o", mfc="none", color=colours[b], ms=2.5,
                        label=f"{b}: plane wave spread over modes (weight < 0.5)")
                cont = np.full_like(k, c_cont) if row == 0 else c_cont * k
                ax.plot(k, cont, "--", color=colours[b], lw=0.8,
                        label=f"{b}: continuum, c = {c_cont:.0f} m/s (relaxed moduli)")
        for row in range(2):
            ax = axes[row, col]
            ax.axvline(k0, color="k", lw=0.6, ls=":", label="column fundamental 2 pi / 4L")
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.tick_params(which="both", labelsize=6)
        axes[1, col].set_yscale("log")
        axes[0, col].set_title(f"Fig. {int(figure)}: waves along {d}"
                               + (" (sample axis)" if d == "y" else " (across)"), fontsize=8)
        axes[1, col].set_xlabel("k (rad/m)", fontsize=7)
    axes[0, 0].set_ylabel("phase speed omega / k (m/s)", fontsize=7)
    axes[1, 0].set_ylabel("omega (rad/s)", fontsize=7)
    axes[0, 0].set_ylim(bottom=0)
    axes[0, 1].set_ylim(bottom=0)
    axes[1, 1].legend(fontsize=5, frameon=False, loc="upper left")
    return fig


# --- effective medium (study/paper/emt.py) ---------------------------------------------------------
def effective_medium(rows, fit_rows, modulus):
    """C22 / E and G / E against z_mech (relaxed: filled, affine: open), the fitted threshold
    law per intact fraction, the relaxed / affine ratio, and the P speed (relaxed and affine)."""
    fig = Figure(figsize=(9.5, 3.0), layout="constrained")
    ax, ax2, ax3 = fig.subplots(1, 3)
    fracs = sorted({r["intact_fraction"] for r in rows}, reverse=True)
    for kd, f in enumerate(fracs):
        sub = [r for r in rows if r["intact_fraction"] == f]
        z = np.array([r["z_mech"] for r in sub])
        for name, mk in (("C22", "o"), ("G", "s")):
            m = np.array([r[name] for r in sub]) / modulus
            a = np.array([r[f"{name}_affine"] for r in sub]) / modulus
            ax.plot(z, m, mk, color=f"C{kd}", ms=2.5, label=f"{name} relaxed, intact {f:g}")
            ax.plot(z, a, mk, mfc="none", color=f"C{kd}", ms=2.5, alpha=0.6,
                    label=f"{name} affine" if kd == 0 else None)
            fit = [q for q in fit_rows if q["intact_fraction"] == f and q["modulus"] == f"{name}/E"
                   and q["coordination"] == "z_mech"]
            if fit and math.isfinite(fit[0]["z_c"]):
                zz = np.linspace(fit[0]["z_c"], np.nanmax(z), 20)
                ax.plot(zz, fit[0]["slope"] * (zz - fit[0]["z_c"]), "-", color=f"C{kd}", lw=0.7)
        ax2.plot(z, [r["ratio_C22"] for r in sub], "o", color=f"C{kd}", ms=2.5, label=f"C22, intact {f:g}")
        ax2.plot(z, [r["ratio_G"] for r in sub], "s", mfc="none", color=f"C{kd}", ms=2.5,
                 label=f"G, intact {f:g}")
        ax3.plot(z, [r["c_P"] for r in sub], "o", color=f"C{kd}", ms=2.5, label=f"relaxed, intact {f:g}")
        ax3.plot(z, [r["c_P_affine"] for r in sub], "^", mfc="none", color=f"C{kd}", ms=2.5,
                 label=f"affine, intact {f:g}")
    for a_, ttl, yl in ((ax, "moduli against coordination (lines: M/E = s (z - z_c))", "modulus / E"),
                        (ax2, "non-affinity: relaxed / affine", "relaxed / affine"),
                        (ax3, "P speed sqrt(C22 / rho_cell)", "c_P (m/s)")):
        a_.axvline(2.0, color="k", ls=":", lw=0.6)
        a_.axvline(4.0, color="k", ls="--", lw=0.6)
        a_.set_title(ttl, fontsize=8)
        a_.set_xlabel("mechanical coordination z_mech (dotted: 2, Maxwell count of the bonds; "
                      "dashed: 4, central forces)", fontsize=6)
        a_.set_ylabel(yl, fontsize=7)
        a_.tick_params(labelsize=6)
    ax.set_ylim(bottom=0)
    ax2.set_ylim(0, 1)
    ax.legend(fontsize=4.5, frameon=False, ncol=2)
    ax2.legend(fontsize=4.5, frameon=False, ncol=2)
    ax3.set_ylim(bottom=0)
    ax3.legend(fontsize=4.5, frameon=False, ncol=2)
    return fig
