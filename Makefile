# sph-mpi: `make run` and `make test` are the whole Quick start (README.md).
SHELL := /bin/bash
VENV  := .venv
PY    := $(VENV)/bin/python
# numba compiles each kernel once per machine; every process (tests, ranks) shares this cache.
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache
# Open MPI refuses root and more ranks than cores unless told; CI is root on 2 cores.
export OMPI_ALLOW_RUN_AS_ROOT ?= 1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM ?= 1
export OMPI_MCA_rmaps_base_oversubscribe ?= 1
RANKS ?= 2
RUN_DIR ?= runs/dam_break_2d

.PHONY: env test test-slow run bench clean
env:
	@bash jobs/setup_env.sh

test: env
	$(PY) -m pytest -ra

test-slow: env
	$(PY) -m pytest -ra -m slow

run: env
	mpirun -n $(RANKS) $(VENV)/bin/sph-mpi dam_break_2d --output $(RUN_DIR) --overwrite
	$(VENV)/bin/sph-mpi plot $(RUN_DIR) --field pressure --out $(RUN_DIR)/pressure.png

clean:
	rm -rf build dist *.egg-info .pytest_cache .numba_cache runs
