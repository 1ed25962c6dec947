"""bondwave's shared base: what both ``dem`` and ``continuum`` need, and neither owns.

``errors`` (ConfigError and the output errors), ``config`` (YAML loading, schema defaults
and validation, dotted overrides), ``io`` (atomic netCDF), ``provenance`` (code version,
parameter records), ``history`` (prescribed velocity histories), ``regions`` (probe
bands), ``exact`` (the d'Alembert solution), ``warn`` (recorded input warnings) and ``cli`` (the
one error path of every command line). ``common`` imports neither ``dem`` nor ``continuum``.
"""
