"""The time step of a run: the critical step of the central-difference scheme, and the dt used.

The explicit leapfrog (dem.integrate) is stable for dt below dt_c = 2 / w_max, w_max^2 the
largest eigenvalue of M^-1 K, K the linear stiffness of the bond network at its bonded state
(dem.system.linear_stiffness; above EXACT_EIGEN_MAX_DISCS discs its Gershgorin bound, never
below the exact value), plus a bound on the contacts' share when contacts are on. Stiffness-
proportional damping lowers dt_c (dem.system.critical_dt). The run's dt is the config's
``time.dt`` if given (refused above dt_c), else ``time.safety`` x dt_c.

``time_step`` is the one function that decides it; ``dem.simulate.build`` calls it once.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from common.errors import ConfigError

from . import system as _sys
from .model import ContactLaw, Damping


class TimeStep(NamedTuple):
    dt: float            # s: the run's step
    dt_critical: float   # s: the stability limit (inf if nothing is stiff)
    method: str          # how dt_critical was found: "exact" eigenvalue or "gershgorin" bound


def time_step(pos, width, table: _sys.BondTable, mass, inertia, damping: Damping,
              law: ContactLaw, cfg: dict) -> TimeStep:
    """The run's time step from its bond table (at the reference state ``pos``, periodic
    ``width``), masses and inertias, damping, contact law and resolved config (its ``time``
    and ``damping`` sections name the refusals). Raises ConfigError where no usable step
    exists: a dt above the critical one, nothing stiff and no dt given, damping that leaves
    no positive step or makes the mass-proportional term unstable."""
    lam, method = _sys.critical_eigenvalue(pos, width, table, mass, inertia)
    if law.on:
        lam += _sys.contact_eigen_bound(mass, law.kn, law.ks)
    beta_k, alpha_m = damping.beta_k, damping.alpha_m
    with np.errstate(over="ignore", invalid="ignore"):     # the damping check below names it
        dt_crit = _sys.critical_dt(lam, beta_k)
    if lam > 0 and beta_k > 0 and not (np.isfinite(dt_crit) and dt_crit > 0):
        raise ConfigError("damping.frequency", cfg["damping"]["frequency"],
                          f"high enough for a usable time step: the stiffness-proportional Rayleigh "
                          f"term beta_k = {beta_k:.3g} s leaves no positive critical step (undamped: "
                          f"{2.0 / math.sqrt(lam):.3g} s); raise damping.frequency or lower damping.ratio")
    user_dt = cfg["time"]["dt"]
    if user_dt is not None:
        if user_dt > dt_crit:
            raise ConfigError(f"config field time.dt = {user_dt:.4g} s exceeds the critical time step "
                              f"{dt_crit:.4g} s of this assembly (choose dt <= {dt_crit:.4g} s)")
        dt = float(user_dt)
    elif np.isfinite(dt_crit):
        dt = cfg["time"]["safety"] * dt_crit
    else:
        raise ConfigError("config field time.dt = null: nothing is stiff (no bonds, no contacts), "
                          "so no critical step exists; give time.dt explicitly")
    if alpha_m * dt >= 2.0:
        raise ConfigError(f"config field damping: mass-proportional coefficient {alpha_m:.3g} 1/s "
                          f"makes alpha_m*dt = {alpha_m * dt:.3g} >= 2 (unstable)")
    return TimeStep(dt, dt_crit, method)
