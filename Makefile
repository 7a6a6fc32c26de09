# svph -- front door.  `make help` lists the targets.
#
# Everything goes through CMake in $(BUILD_DIR); this file only sequences
# deps -> configure (once) -> build -> run/test/bench.

PYTHON      ?= /usr/bin/python3
CMAKE       ?= cmake
BUILD_DIR   ?= build
BUILD_TYPE  ?= Release
JOBS        ?= 2
# Compilers used for the (one-time) configure step.  Not CC/CXX: make
# predefines those (CC=cc), so `CC ?= mpicc` would never take effect.
MPICC       ?= mpicc
MPICXX      ?= mpicxx
# Extra cmake -D... options for the configure step (e.g. -DSVPH_WITH_CGAL=OFF);
# only used when $(BUILD_DIR)/CMakeCache.txt is created -> `make reconfigure`.
CMAKE_ARGS  ?=

# `make run`: default scene plus extra/overriding PETSc options (later wins).
OPTS_FILE   ?= options/sod-1d.opts
RUN_OPTS    ?=
# `make run NP=4` runs under $(MPIEXEC) -n 4.
NP          ?=
MPIEXEC     ?= mpiexec
# more ranks than cores (this 2-core machine) needs Open MPI's --oversubscribe
MPIEXEC_ARGS ?= --oversubscribe
# Extra pytest arguments, e.g. PYTEST_ARGS='-k sod -x'.
PYTEST_ARGS ?=

DEPS_LIST   := .ci/debian-packages.txt
DEPS_STAMP  := $(BUILD_DIR)/.deps-stamp
CMAKE_CACHE := $(BUILD_DIR)/CMakeCache.txt

# Open MPI refuses to run as root (CI) without these.
OMPI_ENV    := OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
PYTEST_ENV  := $(OMPI_ENV) PYTHONPATH=$(CURDIR)/python SVPH_BUILD_DIR=$(abspath $(BUILD_DIR))
PYTEST      := $(PYTEST_ENV) $(PYTHON) -m pytest -q tests

RUN_PREFIX  := $(if $(strip $(NP)),$(OMPI_ENV) $(MPIEXEC) -n $(NP) $(MPIEXEC_ARGS))

.DEFAULT_GOAL := build
# Keep the nested (cmake-driven) make output free of "Entering directory" noise.
MAKEFLAGS += --no-print-directory

.PHONY: all help deps build reconfigure run test test-all bench bench-tess bench-2d bench-mpi studies headline clean

all: build

help:
	@echo "targets:"
	@echo "  deps        install missing Debian packages from $(DEPS_LIST) (.ci/install-deps)"
	@echo "  build       configure once into $(BUILD_DIR)/ and build (default)"
	@echo "  reconfigure re-run the cmake configure step (after changing CMAKE_ARGS, compilers)"
	@echo "  run         $(BUILD_DIR)/svph -options_file $(OPTS_FILE) \$$(RUN_OPTS)   [NP=n for mpiexec]"
	@echo "  test        pytest -m 'not slow' (PYTEST_ARGS=... appended)"
	@echo "  test-all    pytest, all tests"
	@echo "  bench       $(PYTHON) tests/bench/bench_sod.py"
	@echo "  bench-tess  $(PYTHON) tests/bench/bench_tess.py"
	@echo "  bench-2d    $(PYTHON) tests/bench/bench_noh2d.py --full (2D Noh: svph/sph/asph rates, shares; BENCH_ARGS=...)"
	@echo "  bench-mpi   $(PYTHON) tests/bench/bench_mpi.py (2D Noh strong scaling 1 -> 2 ranks, svph/sph; BENCH_ARGS=...)"
	@echo "  studies     $(PYTHON) tests/bench/studies.py (the measured studies of docs/studies.md into out/studies, plots to docs/; STUDIES=\"sod-1d gresho-2d\")"
	@echo "  headline    $(PYTHON) tests/bench/headline.py (the runs behind README's headline table; HEADLINE=\"sod-1d gresho-2d\")"
	@echo "  clean       rm -rf $(BUILD_DIR)"
	@echo "variables: PYTHON=$(PYTHON) BUILD_DIR=$(BUILD_DIR) BUILD_TYPE=$(BUILD_TYPE) JOBS=$(JOBS)"
	@echo "           MPICC=$(MPICC) MPICXX=$(MPICXX) CMAKE_ARGS=... OPTS_FILE=... RUN_OPTS=... NP=..."

# --- dependencies ----------------------------------------------------------
# The dpkg check only re-runs when the package list (or the script) changes.
deps: $(DEPS_STAMP)

$(DEPS_STAMP): $(DEPS_LIST) .ci/install-deps
	bash .ci/install-deps $(DEPS_LIST)
	@mkdir -p $(@D)
	@touch $@

# --- configure (once) and build ---------------------------------------------
# Order-only on the stamp: a changed package list must not force a reconfigure.
# Later CMakeLists.txt edits are picked up by `cmake --build` itself.
$(CMAKE_CACHE): | $(DEPS_STAMP)
	CC=$(MPICC) CXX=$(MPICXX) $(CMAKE) -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS)

build: deps $(CMAKE_CACHE)
	$(CMAKE) --build $(BUILD_DIR) -j$(JOBS)

reconfigure: deps
	rm -f $(CMAKE_CACHE)
	$(MAKE) build

# --- use -------------------------------------------------------------------
run: build
	$(RUN_PREFIX) $(BUILD_DIR)/svph -options_file $(OPTS_FILE) $(RUN_OPTS)

test: build
	$(PYTEST) -m "not slow" $(PYTEST_ARGS)

test-all: build
	$(PYTEST) $(PYTEST_ARGS)

bench: build
	$(PYTEST_ENV) $(PYTHON) tests/bench/bench_sod.py

bench-tess: build
	$(PYTEST_ENV) $(PYTHON) tests/bench/bench_tess.py

bench-2d: build
	$(PYTEST_ENV) $(PYTHON) tests/bench/bench_noh2d.py --full $(BENCH_ARGS)

bench-mpi: build
	$(PYTEST_ENV) $(PYTHON) tests/bench/bench_mpi.py $(BENCH_ARGS)

studies: build
	$(PYTEST_ENV) $(PYTHON) tests/bench/studies.py $(STUDIES)

headline: build
	$(PYTEST_ENV) $(PYTHON) tests/bench/headline.py $(HEADLINE)

clean:
	rm -rf $(BUILD_DIR)
