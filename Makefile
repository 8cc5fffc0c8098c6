# Set-up and the two entry points: `make figures` (the main job; BUDGET=smoke|default|paper)
# and `make test` (what CI runs); `make slurm` (CI, after the suite) runs the cluster path's
# tests in a one-node SLURM of tools/slurm-local.sh (root; its packages where missing).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
CORES  ?= 2
BUDGET ?= default
STAMP  := $(VENV)/.installed

.PHONY: setup figures test test-packaging slurm benchmark

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[workflow,test]'
	touch $(STAMP)

figures: $(STAMP)
	$(BIN)/snakemake figures --cores $(CORES) --config budget=$(BUDGET)

test: $(STAMP)
	$(BIN)/pytest -q -n $(CORES) --dist loadgroup -m "not packaging"

# The built wheel in a fresh venv (downloads Mitsuba and Dr.Jit): CI runs it after the suite
test-packaging: $(STAMP)
	$(BIN)/pytest -q -m packaging

# the SLURM's folder is kept where the tests fail (its logs), removed where they pass
slurm: $(STAMP)
	d=$$(mktemp -d) && tools/slurm-local.sh run $$d $(BIN)/pytest -q tests/workflow/cluster_slurm.py && rm -rf $$d

benchmark: $(STAMP)
	$(BIN)/python benchmarks/throughput.py
