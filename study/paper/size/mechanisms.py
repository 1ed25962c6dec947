"""Mechanisms of the size effect: the clamped, roller and affine speeds of a column, the energy
share near the driven layer and the Bloch dispersion at the column's fundamental, per figure, L
and seed (``size_mechanisms.{nc,md}``)."""
from __future__ import annotations

import math
from functools import partial

import numpy as np

from study.tools.tables import mean_interval

from .cells import raw_bonds
from .columns import column_config, column_modes


def _lowest_modes(K, m, keep, ry, k=40):
    """Lowest modes (w2, mass-normalised phi) of the free dofs ``keep`` (shift-invert Lanczos,
    a shift just below 0 so that floating clusters do no harm), enough to hold every mode up
    to 1.5 x the frequency of the mode of largest effective vertical mass (weights ``ry``)."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import eigsh
    Kf = K[keep][:, keep].tocsc()
    mf = m[keep]
    n = Kf.shape[0]
    sigma = -1e-6 * float(np.mean(Kf.diagonal() / mf))
    while True:
        k = min(k, n - 2)
        w2, phi = eigsh(Kf, k=k, M=sp.diags(mf).tocsc(), sigma=sigma, which="LM",
                        v0=np.ones(n), tol=0.0)
        o = np.argsort(w2)
        w2, phi = w2[o], phi[:, o] / np.sqrt(np.einsum("ik,i,ik->k", phi[:, o], mf, phi[:, o]))
        j = int(np.argmax((phi.T @ (mf * ry[keep])) ** 2))
        if k >= n - 2 or w2[-1] > 2.25 * w2[j]:
            return w2, phi, j
        k *= 2


def column_mechanics(model, state, band=4e-3):
    """Diagnostics of the size effect for one built column (speeds 4 L f, L = sample span):

    * ``clamp``: the mode of largest effective vertical mass, driven layer held in x, y and
      rotation (as in every run and in ``study.tools.modal``);
    * ``roller``: the same with the driven layer held vertically only (free to slide and
      rotate): no lateral clamp, so no boundary layer of suppressed non-affine relaxation;
    * ``affine``: the Rayleigh quotient of the affine fixed-free shape
      u_y = sin(pi s / 2 L_a), u_x = theta = 0 (s: height above the driven line, L_a the
      acoustic length) -- an upper bound, the speed without any non-affine relaxation;
    * ``acoustic_over_span``: L_a / L, the length-convention factor;
    * ``base_energy_ratio``: the clamped mode's share of strain energy in the ``band`` above
      the driven line over the continuum's share (energy density ~ cos^2(pi s / 2 L_a)).
    """
    from dem import system as _sys
    pos = state.pos
    L = _sys.span(pos[:, 1], model.radius)
    driven = model.driven >= 0
    y_d = float(pos[driven, 1].mean())
    La = float((pos[:, 1] + model.radius).max() - y_d)
    K = _sys.linear_stiffness(pos, model.width, model.bonds)
    m = np.column_stack([model.mass, model.mass, model.inertia]).ravel()
    ry = np.tile([0.0, 1.0, 0.0], model.radius.size)
    live = K.diagonal() > 0
    out = {"acoustic_over_span": La / L}
    for name, held in (("clamp", np.repeat(driven, 3)),
                       ("roller", np.repeat(driven, 3) & (ry > 0))):
        keep = ~held & live
        w2, phi, j = _lowest_modes(K, m, keep, ry)
        out[name] = 4 * L * math.sqrt(max(w2[j], 0.0)) / (2 * math.pi)
        if name == "clamp":
            u = np.zeros(m.size)
            u[keep] = phi[:, j]
            i, jj, _, B, D = _sys.bond_matrices(pos, model.width, model.bonds)
            ue = u[_sys.bond_dofs(i, jj)]
            e = 0.5 * np.einsum("bk,bkl,bl->b", np.einsum("bki,bi->bk", B, ue), D,
                                np.einsum("bki,bi->bk", B, ue))
            s_mid = 0.5 * (pos[i, 1] + pos[jj, 1]) - y_d
            share = float(e[s_mid <= band].sum() / e.sum())
            cont = (band / 2 + La / (2 * math.pi) * math.sin(math.pi * band / La)) / (La / 2)
            out["base_energy_ratio"] = share / cont
    s_h = np.clip(pos[:, 1] - y_d, 0.0, None)
    phi_a = np.zeros(m.size)
    keep = ~np.repeat(driven, 3) & live
    phi_a[1::3] = np.sin(math.pi * s_h / (2 * La))
    phi_a[~keep] = 0.0
    w2a = float(phi_a @ (K @ phi_a)) / float(phi_a @ (m * phi_a))
    out["affine"] = 4 * L * math.sqrt(w2a) / (2 * math.pi)
    return out


def dispersion_ratios(bonds_cfg, rho, lengths, cell):
    """Bloch P phase speed along y at the column fundamental's wavenumber k = 2 pi / 4 L for
    each L, over the k -> 0 speed, on a periodic cell (``dem.bloch.plane_wave_branch``)."""
    from dem import bloch

    from ..dispersion import cell_case
    sub, sb, rec = cell_case(cell, bonds_cfg)
    if not (rec["wraps_x"] and rec["wraps_y"]):
        return [math.nan] * len(lengths)
    c0, _ = bloch.acoustic_speeds(sub, sb, rho, (0.0, 1.0), 1e-4 * 2 * math.pi / min(sub.size))
    k = np.array([2 * math.pi / (4 * L) for L in lengths])
    res = bloch.plane_wave_branch(sub, sb, rho, (0.0, 1.0), k, polarisation="P", max_speed=2 * c0)
    return list(res["omega"] / k / c0)


MECHANISM_KEYS = ("clamp", "roller", "affine", "acoustic_over_span", "base_energy_ratio",
                  "dispersion_ratio", "line_modes")


def mechanism_study(raws, lengths, seeds, alpha, rho, cell_height=32e-3, log=partial(print, flush=True)):
    """Per figure, L and seed the diagnostics of :func:`column_mechanics`, the line speed and
    the Bloch dispersion ratio at k = 2 pi / 4 L (cell of ``cell_height`` of the same seed).
    Returns {figure: {key: array (n_lengths, n_seeds)}}."""
    from dem import bloch
    from dem.assembly import default_width
    from dem.simulate import build, make_assembly
    out = {f: {k: np.full((len(lengths), len(seeds)), np.nan) for k in MECHANISM_KEYS} for f in raws}
    for b, seed in enumerate(seeds):
        cell, _ = bloch.deposit_cell(height=cell_height, width=default_width(), seed=seed)
        for f, raw in raws.items():
            ratio = dispersion_ratios(raw_bonds(raw, alpha), rho, lengths, cell)
            for a, L in enumerate(lengths):
                cfg = column_config(raw, L, 1, seed, alpha, rho)
                model, state = build(cfg, make_assembly(cfg))
                res = column_mechanics(model, state)
                res["line_modes"] = column_modes(model, state)["line_modes"]
                res["dispersion_ratio"] = ratio[a]
                for k in MECHANISM_KEYS:
                    out[f][k][a, b] = res[k]
                log(f"mechanisms fig {f} L = {1e3 * L:.0f} mm seed {seed}: " +
                    ", ".join(f"{k} {res[k]:.4g}" for k in MECHANISM_KEYS))
    return out


MECHANISM_META = {
    "clamp": ("m s-1", "4 L f, mode of largest effective mass, driven layer held in x, y, rotation"),
    "roller": ("m s-1", "4 L f, mode of largest effective mass, driven layer held in y only"),
    "affine": ("m s-1", "4 L f of the Rayleigh quotient of the affine fixed-free shape"),
    "acoustic_over_span": ("1", "acoustic length (free top to driven line) over sample span"),
    "base_energy_ratio": ("1", "share of the mode's strain energy within 4 mm of the driven line "
                               "over the continuum's share"),
    "dispersion_ratio": ("1", "Bloch P phase speed at k = 2 pi / 4 L over the k -> 0 speed (32 mm cell)"),
    "line_modes": ("m s-1", "line speed from the modes (study.tools.modal.line_speed)"),
}


def mechanism_dataset(mech, lengths, seeds, spec):
    """The mechanism diagnostics as a Dataset (figure x length x seed)."""
    import xarray as xr

    from common import provenance
    figs = sorted(mech)
    data = {k: (("figure", "length", "seed"), np.stack([mech[f][k] for f in figs]),
                {"units": u, "long_name": ln}) for k, (u, ln) in MECHANISM_META.items()}
    ds = xr.Dataset(data, coords={
        "figure": ("figure", figs, {"units": "1", "long_name": "Trent (1989) figure"}),
        "length": ("length", list(lengths), {"units": "m", "long_name": "column length L"}),
        "seed": ("seed", list(seeds), {"units": "1", "long_name": "assembly seed"})})
    ds.attrs.update(provenance.attrs({"size_convergence": spec},
                                     method="size-effect mechanisms (study.paper.size.mechanisms.mechanism_study)"))
    return ds


def mechanism_markdown(mech, lengths, level=0.95):
    """Seed means (95 % t-interval half-widths) of the mechanism diagnostics."""
    out = []
    for f, d in mech.items():
        out += [f"### Fig. {f}", "", "| L (mm) | " + " | ".join(MECHANISM_KEYS) + " |",
                "|---|" + "---|" * len(MECHANISM_KEYS)]
        for a, L in enumerate(lengths):
            cells = []
            for k in MECHANISM_KEYS:
                m, lo, hi, n = mean_interval(d[k][a], level)
                d_ = 4 if abs(m) < 10 else 0
                cells.append(f"{m:.{d_}f} ± {0.5 * (hi - lo):.{d_}f}" if n > 1 else f"{m:.{d_}f}")
            out.append(f"| {1e3 * L:.0f} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out) + "\n"
