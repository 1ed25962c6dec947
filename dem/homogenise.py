"""Quasi-static effective moduli of a bonded assembly (2D plane strain, per unit depth).

Method (direct linear solve of the bond network, no dynamics):

1. Impose a small homogeneous macroscopic strain E on the cell. Every bond's
   relative displacement is E . d_b + (u~_j - u~_i), with d_b the minimum-image
   branch vector (so bonds across the periodic sides see the cell's strain) and u~
   the non-affine fluctuation, periodic in x.
2. Particles in the bottom and top boundary layers (within ``layer`` of the sample's
   ends) follow the affine field exactly (u~ = 0); all other translations and every
   rotation relax: K_ff u~_f = -f_f(E). Rotations are pure fluctuations.
3. The Love-Weber average stress over the cell area A = W x H:
   sigma = (1/A) sum_b f_b (x) d_b, with f_b the force on disc j of bond b.

Three strain states (exx, eyy, and shear exy = eyx) give the 2D stiffness matrix in
Voigt form [sxx, syy, sxy] = C [exx, eyy, 2 exy]. Its isotropic fit gives the Lame
constants lambda = C12 and mu = C33 (or (C11 - C12)/2), the P-wave modulus along the
column M = C22, and c_static = sqrt(M / rho_eff) with rho_eff = particle mass / A.
For plane strain these lambda, mu are the 3D Lame constants, so E = mu (3 lambda +
2 mu) / (lambda + mu), nu = lambda / (2 (lambda + mu)) and Eq. 3 with them gives
sqrt(M / rho) exactly (see docs/homogenisation.md).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import xarray as xr

from common import provenance

from . import system as _sys

STRAINS = ("exx", "eyy", "exy")


def solve_strain(pos, radius, width, table, strain, layer=None, boundary=None, window=None,
                 hold_rotation=True):
    """Relax the network under macroscopic ``strain`` (2x2); returns (stress 2x2, u~, theta).

    ``boundary``: boolean mask of particles held affine; default: the bottom and top
    layers of thickness ``layer`` (default 2 radii) — the sample's free ends.
    ``window``: (y_lo, y_hi) of the averaging window; the stress is the sum over bonds
    whose midpoint lies in it, divided by W (y_hi - y_lo). Default: the sample minus
    the boundary layers, so the affine ends and the free surfaces do not bias it;
    ``"all"``: every bond over W x H (``cell_area``).
    ``hold_rotation``: boundary discs also take the macroscopic rotation (default);
    if False their rotations relax, every disc is then in moment equilibrium and the
    all-bond average stress is exactly symmetric.
    """
    n = pos.shape[0]
    strain = np.asarray(strain, dtype=float)
    i, j, d, B, D = _sys.bond_matrices(pos, width, table)
    layer = 2.0 * radius.max() if layer is None else layer
    y = pos[:, 1]
    if boundary is None:
        boundary = (y < y.min() + layer) | (y > y.max() - layer)
    if window is None:
        window = (y.min() + layer, y.max() - layer)
    elif isinstance(window, str) and window == "all":
        window = ((y - radius).min(), (y + radius).max())
    # affine relative displacement of each bond, as generalised strains q_aff = B_du . (E d)
    du_aff = d @ strain.T
    q_aff = np.einsum("bkl,bl->bk", B[:, :, 3:5], du_aff)
    dofs = _sys.bond_dofs(i, j)
    K = _sys.assemble_stiffness(n, i, j, B, D)
    fe = np.einsum("bki,bkl,bl->bi", B, D, q_aff)       # generalised force of the affine field
    f = np.zeros(3 * n)
    np.add.at(f, dofs.ravel(), fe.ravel())
    # boundary discs are fully affine: no fluctuation, rotation = the macroscopic rotation
    b_idx = np.flatnonzero(boundary)
    fixed = np.zeros(3 * n, bool)
    fixed[3 * b_idx] = fixed[3 * b_idx + 1] = True
    u = np.zeros(3 * n)
    if hold_rotation:
        fixed[3 * b_idx + 2] = True
        u[3 * b_idx + 2] = 0.5 * (strain[1, 0] - strain[0, 1])
    # a disc with no bonds has no stiffness: hold it (it carries no stress either)
    fixed |= K.diagonal() <= 0
    free = ~fixed
    if free.any():
        Kff = K[free][:, free]
        rhs = -f[free] - K[free][:, fixed] @ u[fixed]
        # Detached clusters and mechanisms make K singular; a relative 1e-10 on the diagonal
        # (per dof, so rotations and translations are treated alike) fixes their zero modes
        # without touching the stiff part of the answer.
        reg = sp.diags(1e-10 * Kff.diagonal())
        u[free] = spla.spsolve((Kff + reg).tocsc(), rhs)
    uu = u.reshape(n, 3)
    # bond forces from total generalised strains q = q_aff + B u~
    ue = uu[np.column_stack([i, i, i, j, j, j]), np.tile([0, 1, 2], (1, 2))]
    q = q_aff + np.einsum("bki,bi->bk", B, ue)
    g = np.einsum("bkl,bl->bk", D, q)                    # (F_n, M_r, g_i, g_j)
    L = np.hypot(d[:, 0], d[:, 1])
    nvec = d / L[:, None]
    tvec = np.column_stack([-nvec[:, 1], nvec[:, 0]])
    f_j = -g[:, 0:1] * nvec + ((g[:, 2] + g[:, 3]) / L)[:, None] * tvec   # force on disc j
    # Love-Weber: the force the bond transmits is -f_j on j (tension positive); sigma = sum t (x) d / A
    traction = -f_j
    mid = pos[i, 1] + 0.5 * d[:, 1]
    inside = (mid >= window[0]) & (mid < window[1])
    area = width * (window[1] - window[0])
    stress = np.einsum("ka,kb->ab", traction[inside], d[inside]) / area
    return stress, uu[:, :2], uu[:, 2]


def cell_area(pos, radius, width):
    """W x H with H from the lowest disc's bottom to the highest disc's top."""
    return float(width * _sys.span(pos[:, 1], radius))


def stiffness_matrix(pos, radius, width, table, eps=1e-6, **kw):
    """2D Voigt stiffness C (3x3) from three strain states; also the raw stresses."""
    cases = {"exx": [[eps, 0], [0, 0]], "eyy": [[0, 0], [0, eps]],
             "exy": [[0, eps / 2], [eps / 2, 0]]}
    C = np.zeros((3, 3))
    stresses = {}
    for col, (name, e) in enumerate(cases.items()):
        s, _, _ = solve_strain(pos, radius, width, table, e, **kw)
        stresses[name] = s
        C[:, col] = [s[0, 0] / eps, s[1, 1] / eps, 0.5 * (s[0, 1] + s[1, 0]) / eps]
    return C, stresses


def isotropic_fit(C):
    """(lambda, mu, anisotropy): least-squares isotropic fit to the Voigt matrix.

    Rows: C11 = C22 = lambda + 2 mu, C12 = C21 = lambda, C33 = mu; anisotropy is
    |C - C_iso| / |C| (0 for an isotropic network).
    """
    A = np.array([[1, 2], [1, 2], [1, 0], [1, 0], [0, 1]], dtype=float)
    b = np.array([C[0, 0], C[1, 1], C[0, 1], C[1, 0], C[2, 2]])
    lam, mu = np.linalg.lstsq(A, b, rcond=None)[0]
    iso = np.array([[lam + 2 * mu, lam, 0], [lam, lam + 2 * mu, 0], [0, 0, mu]])
    aniso = float(np.linalg.norm(C - iso) / np.linalg.norm(C))
    return float(lam), float(mu), aniso


def effective_moduli(pos, radius, width, table, mass, **kw) -> dict:
    C, stresses = stiffness_matrix(pos, radius, width, table, **kw)
    lam, mu, aniso = isotropic_fit(C)
    area = cell_area(pos, radius, width)
    rho_eff = float(mass.sum() / area)
    M = float(C[1, 1])
    E = mu * (3 * lam + 2 * mu) / (lam + mu) if lam + mu != 0 else np.nan
    nu = lam / (2 * (lam + mu)) if lam + mu != 0 else np.nan
    asym = max(abs(s[0, 1] - s[1, 0]) / max(np.abs(s).max(), 1e-300) for s in stresses.values())
    return {"C": C, "lambda": lam, "mu": mu, "M": M, "M_iso": lam + 2 * mu, "E": E, "nu": nu,
            "rho_eff": rho_eff, "area": area, "anisotropy": aniso, "stress_asymmetry": asym,
            "c_static": float(np.sqrt(M / rho_eff)) if M > 0 else np.nan}


def dynamic_modulus(c, rho_eff):
    """M = rho_eff c^2 from a measured wave speed."""
    return rho_eff * c ** 2


def to_dataset(res: dict, cfg: dict | None = None) -> xr.Dataset:
    v = lambda x, u, ln: ((), float(x), {"units": u, "long_name": ln})
    ds = xr.Dataset({
        "C": (("voigt_row", "voigt_col"), res["C"],
              {"units": "Pa", "long_name": "2D plane-strain stiffness [sxx, syy, sxy] = C [exx, eyy, 2exy]"}),
        "lambda_": v(res["lambda"], "Pa", "isotropic fit: Lame lambda (plane strain)"),
        "mu": v(res["mu"], "Pa", "isotropic fit: shear modulus mu"),
        "M": v(res["M"], "Pa", "P-wave modulus along the column, C22"),
        "M_iso": v(res["M_iso"], "Pa", "isotropic-fit P-wave modulus lambda + 2 mu"),
        "E": v(res["E"], "Pa", "Young's modulus from (lambda, mu), 3D relations (plane strain)"),
        "nu": v(res["nu"], "1", "Poisson's ratio from (lambda, mu)"),
        "rho_eff": v(res["rho_eff"], "kg m-3", "particle mass per sample area (per unit depth)"),
        "area": v(res["area"], "m2", "cell area W x H used for averaging"),
        "anisotropy": v(res["anisotropy"], "1", "|C - C_iso| / |C|"),
        "stress_asymmetry": v(res["stress_asymmetry"], "1", "max |s_xy - s_yx| / max |s|"),
        "c_static": v(res["c_static"], "m s-1", "quasi-static P-wave speed sqrt(M / rho_eff)"),
    }, coords={"voigt_row": ("voigt_row", ["xx", "yy", "xy"], {"units": "1", "long_name": "stress component"}),
               "voigt_col": ("voigt_col", ["xx", "yy", "2xy"], {"units": "1", "long_name": "strain component"})})
    ds.attrs.update(provenance.attrs(cfg or {}, method="direct linear solve, affine boundary layers, Love-Weber"))
    return ds


def homogenise_config(cfg: dict) -> xr.Dataset:
    """Build the assembly and bonds of a run config and return its effective moduli."""
    from .simulate import build
    model, state = build(cfg)
    res = effective_moduli(state.pos, model.radius, model.width, model.bonds, model.mass)
    return to_dataset(res, model.cfg)


# --- relaxed moduli of a doubly periodic cell with a choice of sparse solver (issue 26) -------
PERIODIC_SOLVERS = ("superlu", "cholmod", "amg")


def _periodic_system(cell, bonds):
    """(K_ff CSC, free mask, Ke, d, B, D, dofs) of a doubly periodic cell: K(0) with disc 0's
    translation pinned against the rigid translation (the backbone must wrap the cell)."""
    from .bloch import _element_matrices
    Ke, d, B, D = _element_matrices(cell, bonds)
    n = cell.n
    dofs = np.column_stack([3 * bonds.i[:, None] + np.arange(3), 3 * bonds.j[:, None] + np.arange(3)])
    rows = np.repeat(dofs, 6, axis=1).ravel()
    cols = np.tile(dofs, (1, 6)).ravel()
    K = sp.coo_matrix((Ke.ravel(), (rows, cols)), shape=(3 * n, 3 * n)).tocsr()
    free = np.ones(3 * n, bool)
    free[:2] = False
    idx = np.flatnonzero(free)
    return K[idx][:, idx].tocsc(), free, Ke, d, B, D, dofs


def periodic_solver(Kff, solver="superlu", rtol=1e-10):
    """A function rhs (m, k) -> K_ff^-1 rhs for the SPD periodic stiffness.

    ``superlu``: scipy's SuperLU with the symmetric minimum-degree ordering (MMD on A^T + A);
    ``cholmod``: scikit-sparse's supernodal Cholesky (if installed); ``amg``: conjugate
    gradients preconditioned by pyamg's smoothed aggregation (3 dofs per disc, rigid-body near
    null space), symmetrically Jacobi-scaled, to relative residual ``rtol``."""
    if solver not in PERIODIC_SOLVERS:
        raise ValueError(f"relaxed moduli solver = {solver!r}: must be one of {PERIODIC_SOLVERS}")
    if solver == "superlu":
        lu = spla.splu(Kff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        return lambda rhs: lu.solve(rhs)
    if solver == "cholmod":
        try:
            from sksparse.cholmod import cholesky
        except ImportError as exc:   # pragma: no cover - depends on the environment
            raise ValueError("relaxed moduli solver = 'cholmod' needs scikit-sparse "
                             "(SuiteSparse CHOLMOD); allowed here: 'superlu'") from exc
        factor = cholesky(Kff)
        return lambda rhs: factor(rhs)
    try:
        import pyamg
    except ImportError as exc:       # pragma: no cover
        raise ValueError("relaxed moduli solver = 'amg' needs pyamg; allowed here: 'superlu'") from exc
    s = 1.0 / np.sqrt(Kff.diagonal())
    S = sp.diags(s) @ Kff @ sp.diags(s)
    S = S.tocsr()
    ml = pyamg.smoothed_aggregation_solver(S, symmetry="hermitian", max_coarse=500)
    M = ml.aspreconditioner(cycle="V")

    def solve(rhs):
        rhs = np.asarray(rhs, float)
        cols = rhs.reshape(rhs.shape[0], -1)
        out = np.empty_like(cols)
        for c in range(cols.shape[1]):
            b = s * cols[:, c]
            x, info = spla.cg(S, b, rtol=rtol, M=M, maxiter=2000)
            if info != 0:
                raise RuntimeError(f"amg: conjugate gradients did not reach rtol = {rtol} ({info})")
            out[:, c] = s * x
        return out.reshape(rhs.shape)
    return solve


def relaxed_periodic_moduli(cell, bonds, solver="superlu", eps=1e-6, rtol=1e-10, timing=None,
                            fluctuations=None):
    """Relaxed (non-affine) Voigt stiffness C (3 x 3, Pa) of a doubly periodic cell
    (``dem.bloch.Cell``, ``CellBonds`` of its wrapping backbone), as
    ``dem.bloch.periodic_moduli`` but with a choice of sparse solver (:func:`periodic_solver`)
    and the three strain states solved with one factorisation. ``timing``: a dict that receives
    the wall times (s) of the assembly, the factorisation and the solves; ``fluctuations``: a
    dict that receives the relaxed fluctuations (3N, 3) (dofs x, y, theta per disc; columns
    exx, eyy, 2exy at strain ``eps``) and the strain ``eps``."""
    import time
    t0 = time.perf_counter()
    Kff, free, Ke, d, B, D, dofs = _periodic_system(cell, bonds)
    t1 = time.perf_counter()
    solve = periodic_solver(Kff, solver, rtol)
    t2 = time.perf_counter()
    n = cell.n
    cases = [[[eps, 0], [0, 0]], [[0, 0], [0, eps]], [[0, eps / 2], [eps / 2, 0]]]
    F = np.zeros((3 * n, 3))
    ue_affs = []
    for col, strain in enumerate(cases):
        ue_aff = np.zeros((d.shape[0], 6))
        ue_aff[:, 3:5] = d @ np.asarray(strain, float).T
        f = np.zeros(3 * n)
        np.add.at(f, dofs.ravel(), np.einsum("bij,bj->bi", Ke, ue_aff).ravel())
        F[:, col] = f
        ue_affs.append(ue_aff)
    U = np.zeros((3 * n, 3))
    U[free] = solve(-F[free])
    t3 = time.perf_counter()
    L = np.hypot(d[:, 0], d[:, 1])
    nvec = d / L[:, None]
    tvec = np.column_stack([-nvec[:, 1], nvec[:, 0]])
    C = np.zeros((3, 3))
    for col in range(3):
        ue = U[:, col][dofs] + ue_affs[col]
        g = np.einsum("bkl,bli,bi->bk", D, B, ue)
        f_j = -g[:, 0:1] * nvec + ((g[:, 2] + g[:, 3]) / L)[:, None] * tvec
        stress = np.einsum("ka,kb->ab", -f_j, d) / cell.area
        C[:, col] = [stress[0, 0] / eps, stress[1, 1] / eps, 0.5 * (stress[0, 1] + stress[1, 0]) / eps]
    if fluctuations is not None:
        fluctuations.update(u=U, eps=eps)
    if timing is not None:
        timing.update(assemble_s=t1 - t0, factor_s=t2 - t1, solve_s=t3 - t2,
                      total_s=time.perf_counter() - t0, dofs=int(Kff.shape[0]))
    return C


def tile_cell(cell, nx=2, ny=2):
    """The doubly periodic cell repeated nx x ny times (a larger cell of the same medium: its
    relaxed moduli are the cell's exactly)."""
    from .bloch import Cell
    Lx, Ly = cell.size
    pos = np.vstack([cell.pos + [a * Lx, b * Ly] for b in range(ny) for a in range(nx)])
    rad = np.tile(cell.radius, nx * ny)
    return Cell(pos, rad, (nx * Lx, ny * Ly))
