"""bondwave continuum twin: plane-strain P1 FEM of the homogeneous column. SI units.

Modules: ``elastic`` (moduli, Eq. 3), ``mesh``, ``forms``, ``drive``,
``solver`` (init/step leapfrog), ``config`` (schema), ``run`` (config -> xarray
-> netCDF; ``from continuum.run import run``), ``output``, ``verify``
(d'Alembert, dispersion, convergence study), ``cli`` (``python -m continuum``).
See docs/continuum.md.
"""
from common.errors import ConfigError

__all__ = ["ConfigError", "convergence_study"]


def __getattr__(name):  # lazy: keep ``import continuum`` light
    if name == "convergence_study":
        from .verify import convergence_study
        return convergence_study
    raise AttributeError(name)
