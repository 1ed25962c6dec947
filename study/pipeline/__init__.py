"""The orchestration that the workflow (Snakefile, workflow/rules, workflow/scripts) calls:
sweeps from config files, one sweep point, the collected datasets, the code hashes that decide
reruns. Imports ``study.tools`` and ``study.paper``. Module map: ``study/__init__.py``.
"""
