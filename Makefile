# Every target creates and fills .venv on first use; nothing but Python 3.11 and a C and C++17
# compiler is needed.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# One BLAS thread: the controllers' matrices are small and a tick must run on one core.
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1

.PHONY: demo test lint bench clean

# The build requirements go into the venv itself (pyproject.toml's, then CMake and Ninja if
# the machine lacks them, as the build backend says), so that the editable install rebuilds
# footfall._core on import after its C++ changed.
PIP := $(BIN)/python -m pip install --quiet --disable-pip-version-check
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PIP) $$($(BIN)/python -c "import tomllib; \
	  print(' '.join(tomllib.load(open('pyproject.toml', 'rb'))['build-system']['requires']))")
	$(PIP) pip $$($(BIN)/python -c "import scikit_build_core.build as backend; \
	  print(' '.join(backend.get_requires_for_build_editable()))")
	$(PIP) --no-build-isolation --config-settings=editable.rebuild=true -e '.[dev,video,sweep]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/footfall demo --out out/demo

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

test: lint
	$(BIN)/pytest

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_math.py
	bash benchmarks/peers/setup.sh  # TSID and PlaCo in their own venvs (once: ~7 min)
	$(BIN)/python benchmarks/bench_wbc.py
	$(BIN)/python benchmarks/bench_point_mass.py

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache
