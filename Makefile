# bondwave: the two commands a newcomer needs are `make run` and `make test`.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
CORES   ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: run test test-long test-slurm venv bench clean-results sweep report size stop

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

run: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --configfile config/config.yaml

SWEEP   ?= config/sweeps/microstructure.yaml
SWEEPS  ?=

# One sweep file (config/sweeps/*.yaml): results/<name>/sweep.nc, tables and figures.
sweep: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) sweeps --configfile config/config.yaml --config 'paper_sweeps=[]' 'sweeps=["$(SWEEP)"]'

# The self-contained HTML report of the paper study (and of the sweeps in SWEEPS, e.g.
# make report SWEEPS=config/sweeps/microstructure.yaml): runs what is missing first.
report: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --configfile config/config.yaml $(if $(SWEEPS),--config 'sweeps=[$(foreach s,$(SWEEPS),"$(s)",)]')
	$(BIN)/snakemake --cores $(CORES) --configfile config/config.yaml $(if $(SWEEPS),--config 'sweeps=[$(foreach s,$(SWEEPS),"$(s)",)]') --report results/report.html

# Stop the workflow running in this folder (or STOP_DIR=folder it was started from) as Ctrl-C
# would: SIGINT to snakemake and its jobs (Snakemake ignores SIGTERM). Rerun to resume.
STOP_DIR ?= .
stop:
	$(BIN)/python -m study stop $(STOP_DIR)

test: $(STAMP)
	$(BIN)/python -m pytest -q -m "not long"

# Tests that run the workflow several times (interrupt/resume, HTML report in a headless browser).
test-long: $(STAMP)
	$(BIN)/python -m pytest -q -m long

bench: $(STAMP)
	$(BIN)/python -m benchmarks.run_all

# The workflow through snakemake-executor-plugin-slurm on a one-node SLURM cluster that it starts
# on localhost, checked against a local run (root; installs slurm-wlm + munge if missing; ~3 min).
test-slurm: $(STAMP)
	bash tools/slurm_local.sh

# The full size-convergence study (config/size_full.yaml): results/size_full/ (~ see BENCHMARKS.md).
size: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) size_convergence_full size_mechanisms --configfile config/config.yaml
