"""General tools of the study layer: measurement, estimators, tables, statistics.

They work on any bonded column or run file, not only Trent's; they import neither
``study.paper`` nor ``study.pipeline``. Module map: ``study/__init__.py``.
"""
