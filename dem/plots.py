"""Figures of assemblies in the style of Trent (1989), Figs. 2-3.

Discs are outlined, bonds are straight lines between centres, the six velocity
probe regions (:func:`common.regions.default_bands` over the sample height, as the
simulation uses them) are shaded and numbered 1..6 from the bottom, and a header
reads "N BALLS, C CONTACTS, B BONDS" (contacts = touching or overlapping pairs).
Axes are in mm. The default size suits a journal column (3.5 in wide).

Bonds across the periodic side boundaries (Trent omits them) are drawn by default
as two half-bonds, one leaving each side of the frame (``periodic_bonds="split"``);
``"omit"`` leaves them out and says how many in a note under the frame.

Matplotlib's object API is used (no pyplot), so this works headless and does not
touch global state.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from common import regions

from .assembly import Assembly, branch_vector, crosses_boundary, find_pairs

MM = 1e3          # plotted unit: mm
COLUMN_WIDTH = 3.5  # in


def header(assembly: Assembly, n_bonds: int) -> str:
    """Trent's figure header: 'N BALLS, C CONTACTS, B BONDS'."""
    tiny = 1e-9 * float(assembly.radius.min()) if assembly.n else 0.0
    contacts = find_pairs(assembly, tiny)[0].size if assembly.n > 1 else 0
    return f"{assembly.n} BALLS, {contacts} CONTACTS, {int(n_bonds)} BONDS"


def plot_assembly(assembly: Assembly, i, j, bands=None, ax=None, title=None,
                  periodic_bonds: str = "split", values=None, cmap="coolwarm",
                  values_label=None, region_labels: bool = True, vmin=None, vmax=None,
                  colorbar: bool = True, show_header: bool = True):
    """Draw discs, bonds (i, j) and shaded probe regions; returns (fig, ax).

    bands   (n, 2) [y_lo, y_hi] in m; None: regions.default_bands(y_bottom, y_top);
            an empty array: no regions
    ax      an existing Axes to draw into (else a new 3.5 in wide Figure)
    title   optional line above the header
    periodic_bonds  "split" (two half-bonds at the frame's sides) or "omit"
    values  optional (N,) numbers to colour the discs by (e.g. vertical velocity, m/s),
            with a colour bar labelled ``values_label`` (``colorbar=False``: none), on the
            scale [vmin, vmax] when given (so several panels share one scale)
    """
    if periodic_bonds not in ("split", "omit"):
        raise ValueError(f"plot_assembly.periodic_bonds = {periodic_bonds!r}: use 'split' or 'omit'")
    i = np.asarray(i, dtype=np.int64).ravel()
    j = np.asarray(j, dtype=np.int64).ravel()
    pos = assembly.pos * MM
    rad = assembly.radius * MM
    w = assembly.width * MM
    periodic = assembly.width > 0
    y0, y1 = assembly.y_bottom * MM, assembly.y_top * MM
    if periodic:
        x0, x1 = 0.0, w
    else:
        x0, x1 = float((pos[:, 0] - rad).min()), float((pos[:, 0] + rad).max())

    if ax is None:
        aspect = (y1 - y0) / (x1 - x0)
        fig = Figure(figsize=(COLUMN_WIDTH, COLUMN_WIDTH * aspect * 0.86 + 0.95), layout="constrained")
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    fs = 7
    frame = Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor="none", edgecolor="black",
                      linewidth=0.6, zorder=5)
    ax.add_patch(frame)

    # probe regions
    if bands is None:
        bands = regions.default_bands(assembly.y_bottom, assembly.y_top) if assembly.n else np.zeros((0, 2))
    bands = np.asarray(bands, dtype=float).reshape(-1, 2)
    for k, (lo, hi) in enumerate(bands * MM):
        ax.add_patch(Rectangle((x0, lo), x1 - x0, hi - lo, facecolor="0.87", edgecolor="none", zorder=0))
        if region_labels:
            ax.text(x1 + 0.012 * (x1 - x0), 0.5 * (lo + hi), str(k + 1), ha="left", va="center",
                    fontsize=fs, clip_on=False)

    # discs (with their images where they cross a periodic side)
    centres, radii, vals = [pos], [rad], [values]
    if periodic:
        for sgn in (-1.0, 1.0):
            cross = (pos[:, 0] + sgn * rad > w) if sgn > 0 else (pos[:, 0] - rad < 0)
            shifted = pos[cross] - np.array([sgn * w, 0.0])
            centres.append(shifted)
            radii.append(rad[cross])
            vals.append(None if values is None else np.asarray(values)[cross])
    c_all = np.vstack(centres)
    r_all = np.concatenate(radii)
    discs = PatchCollection([Circle(c, r) for c, r in zip(c_all, r_all)], linewidths=0.4,
                            edgecolors="black", zorder=2)
    if values is None:
        discs.set_facecolor("none")
    else:
        discs.set_array(np.concatenate([np.asarray(v, float) for v in vals]))
        discs.set_cmap(cmap)
        discs.set_clim(vmin, vmax)
        discs.set_alpha(0.9)
    ax.add_collection(discs)
    discs.set_clip_path(frame)

    # bonds
    cross = crosses_boundary(assembly, i, j) if i.size else np.zeros(0, bool)
    b = branch_vector(assembly, i, j) * MM if i.size else np.zeros((0, 2))
    segs = [np.stack([pos[i[~cross]], pos[j[~cross]]], axis=1)]
    n_split = int(cross.sum())
    if n_split and periodic_bonds == "split":
        pi_, pj_, bb = pos[i[cross]], pos[j[cross]], b[cross]
        segs.append(np.stack([pi_, pi_ + bb], axis=1))
        segs.append(np.stack([pj_ - bb, pj_], axis=1))
    lines = LineCollection(np.concatenate(segs, axis=0) if segs else np.zeros((0, 2, 2)),
                           colors="black", linewidths=0.7, zorder=3, capstyle="round")
    ax.add_collection(lines)
    lines.set_clip_path(frame)

    if values is not None and colorbar:
        cb = fig.colorbar(discs, ax=ax, shrink=0.8, pad=0.08)
        cb.ax.tick_params(labelsize=fs)
        if values_label:
            cb.set_label(values_label, fontsize=fs)

    text = header(assembly, i.size) if show_header else None
    ax.set_title("\n".join(t for t in (title, text) if t), fontsize=fs + 1)
    if n_split and periodic_bonds == "omit":
        ax.text(0.0, -0.22, f"{n_split} bonds across the periodic sides not drawn",
                transform=ax.transAxes, fontsize=fs - 1, ha="left", va="top")
    pad = 0.01 * (x1 - x0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)", fontsize=fs)
    ax.set_ylabel("y (mm)", fontsize=fs)
    ax.tick_params(labelsize=fs, width=0.5, length=2.5)
    for sp in ax.spines.values():
        sp.set_visible(False)
    return fig, ax


def save(fig, stem) -> list[Path]:
    """Write ``stem``.png (200 dpi) and ``stem``.svg; returns both paths."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext, kw in ((".png", {"dpi": 200}), (".svg", {})):
        p = stem.parent / (stem.name + ext)
        fig.savefig(p, **kw)
        out.append(p)
    return out


# --- run figures (Figs. 4-12 style) ------------------------------------------------------
US = 1e6          # plotted time unit: microseconds


def run_assembly(ds) -> Assembly:
    """The initial assembly of a run Dataset."""
    return Assembly(np.column_stack([ds["x0"].values, ds["y0"].values]), ds["radius"].values,
                    float(ds.attrs["width"]))


def _drive_history(ds, t):
    """The first driven set's prescribed vertical velocity at times t (from the run record)."""
    import json

    from common import history as drive
    cfg = json.loads(ds.attrs["config_json"])
    if not cfg.get("drive"):
        return None
    return drive.from_config(cfg["drive"][0]["history"])(t)[:, 1]


def plot_histories(ds, title=None, ax=None):
    """Region-averaged vertical velocity vs time, region 1 (driven bottom) to 6 (free top)."""
    if ax is None:
        fig = Figure(figsize=(COLUMN_WIDTH, 2.6), layout="constrained")
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    t = ds["time"].values
    colors = [f"C{k}" for k in range(ds.sizes["region"])]
    g = _drive_history(ds, t)
    if g is not None:
        ax.plot(t * US, g, color="k", lw=0.8, ls="--", label="input")
    for k, r in enumerate(ds["region"].values):
        ax.plot(t * US, ds["vy"].sel(region=r), color=colors[k], lw=0.7, label=f"region {r}")
    ax.set_xlabel("time (µs)", fontsize=7)
    ax.set_ylabel("vertical velocity (m/s)", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=5, ncol=4, loc="lower right", frameon=False)
    if title:
        ax.set_title(title, fontsize=7)
    return fig


def plot_snapshots(ds, title=None, ncols=3):
    """Vertical velocity of every disc at each snapshot time (Figs. 5a-f, 7a-f)."""
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    a = run_assembly(ds)
    i, j = ds["bond_i"].values, ds["bond_j"].values
    ns = ds.sizes["snapshot"]
    nrows = int(np.ceil(ns / ncols))
    aspect = a.height / a.width if a.width > 0 else 1.0
    fig = Figure(figsize=(2 * COLUMN_WIDTH, nrows * (2 * COLUMN_WIDTH / ncols) * aspect + 0.9),
                 layout="constrained")
    vy = ds["snapshot_vy"].values
    lim = float(np.nanmax(np.abs(vy))) or 1.0
    norm = Normalize(-lim, lim)
    for k in range(ns):
        ax = fig.add_subplot(nrows, ncols, k + 1)
        plot_assembly(a, i, j, bands=np.zeros((0, 2)), ax=ax, values=vy[k], vmin=-lim, vmax=lim,
                      colorbar=False, show_header=False,
                      title=f"({chr(97 + k)}) t = {float(ds['snapshot_time'][k]) * US:.0f} µs")
    fig.colorbar(ScalarMappable(norm=norm, cmap="coolwarm"), ax=fig.axes, shrink=0.6,
                 label="vertical velocity (m/s)")
    fig.suptitle((title + "\n" if title else "") + header(a, i.size), fontsize=8)
    return fig


STORED_TERMS = (("kinetic_translational", "translational KE"), ("strain_tension", "tension"),
                ("strain_rolling", "rolling torsion"), ("strain_shearing", "shearing torsion"),
                ("kinetic_rotational", "rotational KE"), ("strain_contact", "contact springs"))
SPENT_TERMS = (("work_boundary", "work by driven base"), ("dissipated_friction", "friction (contacts)"),
               ("dissipated_damping", "damping"), ("released_fracture", "fracture"))


def plot_energy(ds, title=None):
    """Energy terms per unit depth vs time (Fig. 9): stored terms, the work put in by the
    driven base, what contacts, damping and fracture took out, and the balance."""
    fig = Figure(figsize=(COLUMN_WIDTH, 2.8), layout="constrained")
    ax = fig.add_subplot()
    t = ds["time"].values * US
    for k, (name, label) in enumerate(STORED_TERMS):
        ax.plot(t, ds[f"energy_{name}"], lw=0.8, label=label, color=f"C{k}")
    for k, (name, label) in enumerate(SPENT_TERMS):
        if np.abs(ds[f"energy_{name}"].values).max() > 0:
            ax.plot(t, ds[f"energy_{name}"], lw=0.8, ls="--", label=label, color=f"C{k + 6}")
    stored = sum(ds[f"energy_{n}"] for n, _ in STORED_TERMS)
    ax.plot(t, stored, color="k", lw=1.0, label="total stored")
    ax.plot(t, ds["energy_total"], color="k", lw=0.8, ls=":", label="balance: stored − work + lost")
    ax.set_xlabel("time (µs)", fontsize=7)
    ax.set_ylabel("energy per unit depth (J/m)", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=5, ncol=2, frameon=False)
    if title:
        ax.set_title(title, fontsize=7)
    return fig
