# floerheo: `make demo` runs the small default sweep, `make test` the test suite.
# Both set up everything first: a virtual environment with the pinned packages
# (envs/requirements.txt), the floerheo package, and the LAMMPS plugins.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.floerheo-installed
PLUGIN := floerheo/lammps_plugins/floerheoplugin.so
PLUGIN_SOURCES := $(wildcard lmp_plugins/*.cpp lmp_plugins/*.h) lmp_plugins/CMakeLists.txt
CORES  ?= 2
# the plugin revision bench/throughput/builds_ab.py times the working tree's build against
BUILDS_BASE ?= 8239ab8

.PHONY: all setup plugins demo test fuzz-config sweep-dry-run lint clean bench bench-accuracy bench-stability bench-skip bench-throughput bench-engines bench-shear-modes bench-preparation bench-paper-scale bench-plan crosscheck

all: demo

setup: $(STAMP) $(PLUGIN)

$(STAMP): envs/requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r envs/requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $@

# The plugin is built against the wheel's LAMMPS::lammps target; MPICH's compiler
# wrappers come from the venv, hence the PATH.
plugins: $(PLUGIN)
$(PLUGIN): $(STAMP) $(PLUGIN_SOURCES)
	PATH="$(CURDIR)/$(BIN):$$PATH" cmake -S lmp_plugins -B build/lmp_plugins \
	  -DLAMMPS_WHEEL_DIR="$$($(BIN)/python -c 'import importlib.util as u; print(u.find_spec("lammps").submodule_search_locations[0])')"
	PATH="$(CURDIR)/$(BIN):$$PATH" cmake --build build/lmp_plugins -j $(CORES)
	cmake --install build/lmp_plugins

demo: setup
	$(BIN)/snakemake --profile profiles/local --cores $(CORES)
	$(MAKE) demo-granularisation

# The Snakemake report of a finished sweep: report.html, one self-contained page with every
# figure and table and their captions (report/). CONFIG names another sweep's config.
CONFIG ?= config/config.yaml
.PHONY: report
report: setup
	$(BIN)/snakemake --profile profiles/local --configfile $(CONFIG) --report report.html

# The granularisation experiment (config/granularisation.yaml: ~400 frozen floes, 3 winds, ~1 min).
.PHONY: demo-granularisation bench-granularisation
demo-granularisation: setup
	$(BIN)/snakemake -s rules/granularisation/Snakefile --profile profiles/local --cores $(CORES) \
	  --configfile config/granularisation.yaml

# Full size (config/granularisation_full.yaml, 400 x 400 km) and the confinement sweep; rewrites bench/granularisation/README.md.
bench-granularisation: setup
	$(BIN)/python bench/granularisation/run.py

test: setup
	$(BIN)/python -m pytest -q

# Every config mutation of tests/test_config_fuzz.py (the test suite runs a sample).
fuzz-config: setup
	FLOERHEO_FUZZ=full $(BIN)/python -m pytest -q tests/test_config_fuzz.py

sweep-dry-run: setup
	$(BIN)/snakemake -n --configfile config/herman2022.yaml

lint: setup
	$(BIN)/snakemake --lint

# Benchmarks (long; not part of the tests). Each rewrites bench/<name>/README.md.
bench: bench-throughput bench-skip bench-stability bench-accuracy bench-shear-modes

# The published experiment at its own size, resumable (bench/paper_scale/README.md).
bench-paper-scale: setup
	$(BIN)/python bench/paper_scale/run.py
	$(BIN)/python bench/paper_scale/reference.py
	$(BIN)/python bench/paper_scale/report.py

# floerheo plan against the LAMMPS loops of finished runs: the demo's (make demo first) and bench/paper_scale's.
bench-plan: setup
	$(BIN)/python bench/plan/validate.py

bench-accuracy: setup
	$(BIN)/python bench/accuracy/run.py --replicas 2 --jobs $(CORES)
	$(BIN)/python bench/accuracy/report.py

bench-stability: setup
	$(BIN)/python bench/stability/run.py

bench-skip: setup
	$(BIN)/python bench/skip/run.py

# The 42 published floe sets prepared at the standard level (resumable: finished sets are kept).
bench-preparation: setup
	$(BIN)/python bench/preparation/run.py

bench-throughput: setup
	$(BIN)/python bench/throughput/run.py

# Pair styles (granular, floe2d) and LIGGGHTS 3.8 on the same cell, then what Modify pays for.
bench-engines: setup
	command -v liggghts >/dev/null || (apt-get update -qq && apt-get install -y -qq liggghts)
	$(BIN)/python bench/throughput/engines.py
	$(BIN)/python bench/throughput/modify_costs.py
	$(BIN)/python bench/throughput/builds_ab.py --base $(BUILDS_BASE) --repeats 20

bench-shear-modes: setup
	$(BIN)/python bench/shear_modes/run.py

# Mutation testing of the modules that compute results (bench/mutation/README.md): mutmut,
# one module at a time with one worker, on the fast tests (no LAMMPS), each module's time printed;
# then the score per module. `make mutation MUTATION_MODULES="config preflight"` runs some only
# (the table then shows the others as not run).
MUTATION_MODULES := reduce lees_edwards stress blocking fit fsd contact config preflight windows

.PHONY: mutation
mutation: setup
	rm -rf mutants
	for m in $(MUTATION_MODULES); do start=$$(date +%s); \
	  nice $(BIN)/mutmut run --max-children 1 "floerheo.$$m.*" > /dev/null || exit 1; \
	  echo "$$m: $$(( $$(date +%s) - start )) s"; done
	$(BIN)/python bench/mutation/score.py --readme

.PHONY: bench-replicas
bench-replicas: setup
	nice $(BIN)/python bench/replicas/run.py --kicks 3
	$(BIN)/python bench/replicas/report.py

# Second engine (Debian package liggghts 3.8.0; root installs it if missing). Not in CI.
crosscheck: setup
	command -v liggghts >/dev/null || (apt-get update -qq && apt-get install -y -qq liggghts)
	$(BIN)/python bench/crosscheck/run.py

# A single-node SLURM cluster on this machine (root; installs the Debian packages if
# missing), and the workflow run through profiles/slurm on it. Not in CI (~8 min).
.PHONY: slurm-up slurm-down test-slurm
slurm-up:
	tools/slurm/slurm-up.sh

slurm-down:
	tools/slurm/slurm-down.sh

test-slurm: setup slurm-up
	mkdir -p tests/slurm
	bash -o pipefail -c '$(BIN)/python -m pytest -v -s -rs tests/test_slurm.py 2>&1 | tee tests/slurm/test-slurm.log'

clean:
	rm -rf build floerheo/lammps_plugins .snakemake
