"""The paper study: Trent's (1989) facts, the calibration of what he does not state, the
predictions checked against him, and the studies of his microstructures (dispersion, effective
medium, size convergence). Imports ``study.tools``, never ``study.pipeline``. Module map:
``study/__init__.py``.
"""
