# One-command set-up: `make bench`, `make test` and `make drive` create .venv, install slamgym
# with its dependencies, and install (as root, with apt-get) or check the system libraries first.
PYTHON ?= python3
VENV ?= .venv
CONSTRAINTS ?= constraints.txt
BIN := $(VENV)/bin
STAMP := $(VENV)/.slamgym-installed
SCENARIO ?= all
LAPS ?=
export MUJOCO_GL ?= egl

.PHONY: setup system-deps test lint bench drive bench-sim clean

setup: $(STAMP)

# open3d needs libusb; MuJoCo offscreen rendering needs EGL (or OSMesa).
SYSTEM_LIBS := libusb-1.0.so.0 libEGL.so.1 libOSMesa.so
DEBIAN_PKGS := libusb-1.0-0 libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri libosmesa6
system-deps:
	@missing=""; for lib in $(SYSTEM_LIBS); do ldconfig -p | grep -q "$$lib" || missing="$$missing $$lib"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "installing system libraries for:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(DEBIAN_PKGS) >/dev/null; \
	  else \
	    echo "missing system libraries:$$missing"; \
	    echo "install them with: sudo apt-get install $(DEBIAN_PKGS)"; exit 1; \
	  fi; \
	fi

$(STAMP): pyproject.toml $(CONSTRAINTS) | system-deps
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q $(if $(CONSTRAINTS),-c $(CONSTRAINTS)) -e ".[dev]"
	touch $(STAMP)

# lint-imports checks the layers contract in pyproject, on the package laid out as installed
# (tests/lint_imports.py says why it cannot run on the source tree as it is)
lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/python tests/lint_imports.py

test: setup
	$(BIN)/python -m pytest -q

# the main job: the eight benchmark systems on the six scenarios, Tables 4.1 / 4.2, files in
# bench_results/. One lap by default (1.5–2 h on 2 cores, docs/performance.md); LAPS=2 is the
# seed's protocol.
bench: setup
	$(BIN)/slamgym bench --laps $(or $(LAPS),1) --out bench_results --force

drive: setup
	$(BIN)/slamgym drive $(SCENARIO) --laps $(or $(LAPS),2)

bench-sim: setup
	$(BIN)/slamgym bench-sim

clean:
	rm -rf $(VENV) build *.egg-info
