"""Maintainer tools: the lint check, the engine's bit-identity gate (python -m tools.verify_engine), the
SLURM and dataset checks."""
