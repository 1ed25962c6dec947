"""bondwave's shared base: what both ``dem`` and ``continuum`` need, and neither owns.

``errors`` (ConfigError and the output errors), ``config`` (YAML loading, schema defaults
and validation, dotted overrides), ``io`` (atomic netCDF), ``provenance`` (code version,
parameter records), ``history`` (prescribed velocity histories), ``regions`` (probe
bands), ``exact`` (the d'Alembert solution), ``warn`` (recorded input warnings), ``cli`` (the
one error path of every command line) and ``job`` (the same for a workflow rule script: named
errors, memory and full disks reported in one paragraph). ``common`` imports neither ``dem`` nor ``continuum``.
"""
