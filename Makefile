# irrt — every target sets itself up on a fresh machine (Debian, Rust, Python 3.11).
#   make demo    set up, then the interactive session on the labyrinth (prints the viewer's URL)
#   make test    set up, then the gates (make check), cargo test + pytest
#   make check   set up, then rustfmt, clippy, ruff, mypy, the stub check and a smoke run of the examples
#   make bench   set up, then the benchmarks against OMPL + FCL (when built)
#   make peer    build the OMPL + FCL peer (Debian packages; scripts/build_peer.sh) to /tmp/ompl_fcl
#   make fuzz    set up, then coverage-guided fuzzing of every parser (fuzz/README.md; not part of make test)

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip
STAMP := $(VENV)/.deps-stamp
EXT_STAMP := $(VENV)/.ext-stamp
RUST_SOURCES := $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.toml Cargo.lock
# Every Python package of `make setup` (the test and cad extras and maturin, all transitive) at one pinned
# version, so CI installs the same tree on every run. After changing the dependencies in
# pyproject.toml or requirements/build.in, refresh it with `make lock` and commit the result.
LOCK := requirements/test.lock
PY_DIRS := python tests benchmarks examples scripts fuzz

.PHONY: setup lock demo check test test-rust test-python bench peer fuzz clean stubs stubs-check

setup: $(EXT_STAMP)

$(STAMP): pyproject.toml $(LOCK)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q -r $(LOCK)
	touch $@

# Re-resolves the newest versions the declared ranges allow, for Python 3.11 on x86-64 Linux (uv,
# unpinned, is only the resolver here: the lock it writes is what gets installed).
LOCK_TOOL := $(VENV)/lock-tool
lock:
	test -x $(LOCK_TOOL)/bin/uv || { $(PYTHON) -m venv $(LOCK_TOOL) && $(LOCK_TOOL)/bin/pip install -q uv; }
	$(LOCK_TOOL)/bin/uv pip compile pyproject.toml requirements/build.in --extra test --extra cad \
		--python-version 3.11 --python-platform x86_64-unknown-linux-gnu \
		--no-header --annotation-style line -o $(LOCK)

# The tests inject faults into the planner thread (irrt-py's feature fault-injection,
# crates/irrt-py/Cargo.toml): this development build has it, a wheel does not. Features
# given here replace pyproject.toml's, hence pyo3/extension-module again. VIRTUAL_ENV is set
# because maturin installs into an activated venv first: another checkout's must not get this one.
$(EXT_STAMP): $(STAMP) $(RUST_SOURCES)
	VIRTUAL_ENV=$(abspath $(VENV)) $(VENV)/bin/maturin develop --release -q --features pyo3/extension-module,fault-injection
	touch $@

# The paper's Fig. 1 loop, live: I-RRT on the labyrinth guided by a simulated user; open the printed URL.
# The autopilot walks the 93-long user path in about 20 s and the planner is capped at 1000 iterations/s,
# so the tree follows the user past the dead-end rooms R1 and R2 (the paper's Fig. 6 a; uncapped, the
# planner solves the labyrinth alone in about a second, before the user has moved).
DEMO_PORT ?= 8080
demo: setup
	$(VENV)/bin/irrt interact labyrinth --device autopilot --autopilot-speed 4.7 --planner-rate 1000 --port $(DEMO_PORT)

test: setup check test-rust test-python

# The gates: formatting, lints, types, the native module's stub against the built module, and every
# example run end to end on a small budget (IRRT_EXAMPLE_BUDGET=smoke; tests/test_examples.py; the
# screenshots, which need minutes of browser, run with the browser tests in test-python).
check: setup
	cargo fmt --all --check
	cargo clippy --workspace --all-targets -q -- -D warnings
	$(VENV)/bin/ruff check $(PY_DIRS)
	$(VENV)/bin/ruff format --check $(PY_DIRS)
	$(PY) -m mypy
	$(PY) -m mypy.stubtest irrt._core
	$(MAKE) -s stubs-check
	$(PY) -m pytest tests/test_examples.py

test-rust:
	cargo test --release --workspace --exclude irrt-py -q

test-python: setup
	$(PY) -m pytest --ignore=tests/test_examples.py  # make check runs that one

# python/irrt/_core.pyi is generated from crates/irrt-py (pyo3-stub-gen): `make stubs` writes it,
# `make stubs-check` fails when the committed one is not the generated one.
STUB_GEN := PYO3_PYTHON=$(abspath $(PY)) LD_LIBRARY_PATH=$$($(PY) -c 'import sysconfig; print(sysconfig.get_config_var("LIBDIR"))') \
	cargo run --release -q -p irrt-py --features stub-gen --bin stub_gen --
stubs: setup
	$(STUB_GEN)

stubs-check: setup
	$(STUB_GEN) --check

bench: setup
	$(PY) benchmarks/collision_throughput.py
	$(PY) benchmarks/planners.py

peer:
	bash scripts/build_peer.sh

FUZZ_SECONDS ?= 180
FUZZ_TARGETS ?= cfg scene pathfile mesh_stl mesh_obj mesh_ply mesh_glb mesh_dae udp
fuzz: setup
	$(PY) scripts/deps.py fuzz > $(VENV)/requirements-fuzz.txt
	$(PIP) install -q -r $(VENV)/requirements-fuzz.txt
	for t in $(FUZZ_TARGETS); do $(PY) fuzz/run.py $$t --seconds $(FUZZ_SECONDS) || exit 1; done

clean:
	rm -rf $(VENV) target
