# irrt — every target sets itself up on a fresh machine (Debian, Rust, Python 3.11).
#   make demo    set up, then the interactive session on the labyrinth (prints the viewer's URL)
#   make test    set up, then cargo test + pytest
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

.PHONY: setup demo test test-rust test-python bench peer fuzz clean stubs stubs-check

setup: $(EXT_STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q "maturin>=1.5,<2"
	$(PY) scripts/deps.py test > $(VENV)/requirements.txt
	$(PIP) install -q -r $(VENV)/requirements.txt
	touch $@

# The tests inject faults into the planner thread (irrt-py's feature fault-injection,
# crates/irrt-py/Cargo.toml): this development build has it, a wheel does not. Features
# given here replace pyproject.toml's, hence pyo3/extension-module again.
$(EXT_STAMP): $(STAMP) $(RUST_SOURCES)
	$(VENV)/bin/maturin develop --release -q --features pyo3/extension-module,fault-injection
	touch $@

# The paper's Fig. 1 loop, live: I-RRT on the labyrinth guided by a simulated user; open the printed URL.
# The autopilot walks the 93-long user path in about 20 s and the planner is capped at 1000 iterations/s,
# so the tree follows the user past the dead-end rooms R1 and R2 (the paper's Fig. 6 a; uncapped, the
# planner solves the labyrinth alone in about a second, before the user has moved).
DEMO_PORT ?= 8080
demo: setup
	$(VENV)/bin/irrt interact labyrinth --device autopilot --autopilot-speed 4.7 --planner-rate 1000 --port $(DEMO_PORT)

test: setup test-rust test-python

test-rust:
	cargo test --release --workspace --exclude irrt-py -q

test-python: setup
	$(PY) -m pytest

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
