# Set-up and the two entry points: `make figures` (the main job; BUDGET=smoke|default|paper)
# and `make test` (what CI runs).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
CORES  ?= 2
BUDGET ?= default
STAMP  := $(VENV)/.installed

.PHONY: setup figures test benchmark

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[workflow,test]'
	touch $(STAMP)

figures: $(STAMP)
	$(BIN)/snakemake figures --cores $(CORES) --config budget=$(BUDGET)

test: $(STAMP)
	$(BIN)/pytest -q -n $(CORES) --dist loadgroup

benchmark: $(STAMP)
	$(BIN)/python benchmarks/throughput.py
