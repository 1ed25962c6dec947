"""Figures of the size study: speed against L, and the seed spread against the number of discs."""
from __future__ import annotations

import numpy as np

from study.tools.tables import mean_interval

from .columns import column_discs
from .dataset import CELL_ESTIMATOR, extrapolations


def plot_speed_vs_length(ds, path, level=0.95):
    """Speed against L per estimator (seed means with 95 % intervals), one panel per figure,
    with the c_inf band of the largest periodic cell (c_inf itself falls with the cell size),
    each cell size's mean (crosses, at its height) and the line's 1/L extrapolation."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figs = list(ds["figure"].values)
    fig, axes = plt.subplots(1, len(figs), figsize=(5.2 * len(figs), 4.2), squeeze=False)
    marks = {"line_modes": "o", "modal": "s", "tof_threshold": "^", "tof_xcorr": "v"}
    for ax, f in zip(axes[0], figs):
        cell = ds["cell_speed"].sel(figure=f)
        Hb, wb = ds["cell_height"].values[-1], ds["cell_width_factor"].values[-1]
        cm, clo, chi, cn = mean_interval(cell.sel(cell_height=Hb, cell_width_factor=wb).values, level)
        if cn > 1:
            ax.axhspan(clo, chi, color="0.85",
                       label=f"c_inf, {1e3 * Hb:.0f} mm x {wb:g}W cells (n = {cn})")
            ax.axhline(cm, color="0.5", lw=1)
        for r in extrapolations(ds.sel(figure=[f]), level):
            if r["estimator"] == "line_modes" and np.isfinite(r["c_inf"]):
                x = 1e3 * float(ds["length"].values[-1]) * 1.6 * (1 + 0.05 * r["width_factor"])
                ax.errorbar([x], [r["c_inf"]], [[r["c_inf"] - r["c_inf_low"]],
                                                [r["c_inf_high"] - r["c_inf"]]],
                            fmt="*", ms=9, capsize=3, color="k" if r["width_factor"] > 1 else "0.4",
                            label=f"line_modes: c_inf + a/L fit, W = {r['width_factor']:g}x (at right)")
        for H in ds["cell_height"].values:
            for wf in ds["cell_width_factor"].values:
                m, lo, hi, n = mean_interval(cell.sel(cell_height=H, cell_width_factor=wf).values, level)
                if n > 1:
                    ax.errorbar([H * 1e3], [m], [[m - lo], [hi - m]], fmt="x", color="k", ms=5,
                                alpha=0.6)
        for k, wf in enumerate(ds["width_factor"].values):
            for e in ds["estimator"].values:
                sub = ds["speed"].sel(figure=f, width_factor=wf, estimator=e)
                stats_ = [mean_interval(sub.sel(length=L).values, level) for L in ds["length"].values]
                L = np.array([1e3 * L for L, s in zip(ds["length"].values, stats_) if s[3] > 0])
                if not L.size:
                    continue
                m = np.array([s[0] for s in stats_ if s[3] > 0])
                lo = np.array([s[1] for s in stats_ if s[3] > 0])
                hi = np.array([s[2] for s in stats_ if s[3] > 0])
                ax.errorbar(L * (1 + 0.03 * k), m, [m - lo, hi - m], marker=marks[str(e)],
                            ls="-" if k == 0 else "--", capsize=3,
                            label=f"{e}, W = {wf:g}x")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("column length L (mm); cells: height")
        ax.set_ylabel("speed (m/s)")
        ax.set_title(f"Fig. {int(f)} microstructure")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_seed_spread(ds, path):
    """Seed-to-seed standard deviation (relative) against the number of discs, per estimator
    and width (solid: paper width, dashed: 2x; cells: squares), with the 1/sqrt(N) line of
    independent sub-volumes through the smallest column."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import ScalarFormatter
    figs = list(ds["figure"].values)
    fig, axes = plt.subplots(1, len(figs), figsize=(5.2 * len(figs), 4.2), squeeze=False)
    colours = dict(zip(list(ds["estimator"].values) + [CELL_ESTIMATOR], plt.rcParams["axes.prop_cycle"].by_key()["color"]))

    def spread(x):
        x = x[np.isfinite(x)]
        return x.std(ddof=1) / x.mean() if x.size > 1 else np.nan

    for ax, f in zip(axes[0], figs):
        for k, wf in enumerate(ds["width_factor"].values):
            for e in ds["estimator"].values:
                N = [column_discs(L, wf) for L in ds["length"].values]
                s = [spread(ds["speed"].sel(figure=f, length=L, width_factor=wf, estimator=e).values)
                     for L in ds["length"].values]
                ax.plot(N, 100 * np.array(s), "o" + ("-" if k == 0 else "--"), color=colours[str(e)],
                        label=f"{e}, W = {wf:g}x")
        for k, wf in enumerate(ds["cell_width_factor"].values):
            N = [column_discs(H, wf) for H in ds["cell_height"].values]
            s = [spread(ds["cell_speed"].sel(figure=f, cell_height=H, cell_width_factor=wf).values)
                 for H in ds["cell_height"].values]
            ax.plot(N, 100 * np.array(s), "s" + ("-" if k == 0 else "--"),
                    color=colours[CELL_ESTIMATOR], label=f"c_inf cells, W = {wf:g}x")
        Nmin = column_discs(float(ds["length"].values[0]), float(ds["width_factor"].values[0]))
        s0 = spread(ds["speed"].sel(figure=f, estimator="line_modes").isel(length=0, width_factor=0).values)
        if np.isfinite(s0):
            NN = np.geomspace(Nmin, 16 * Nmin, 10)
            ax.plot(NN, 100 * s0 * np.sqrt(Nmin / NN), "k:", label="1/sqrt(N) through line_modes, smallest")
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_formatter(ScalarFormatter())
            axis.set_minor_formatter(ScalarFormatter())
        ax.tick_params(which="minor", labelsize=6)
        ax.set_xlabel("discs N (column, or cell of the same size)")
        ax.set_ylabel("seed spread, std / mean (%)")
        ax.set_title(f"Fig. {int(f)} microstructure")
        ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
