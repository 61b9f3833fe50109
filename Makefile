# make demo : install what is missing, then plan the notes' containers example
# make test : install what is missing, then run the whole test suite
# make bench, bench-rae, bench-ipc, bench-gtpyhop, bench-asp: benchmarks (not tests)

PY      ?= $(shell command -v python3.11 || command -v python3)
SUDO    := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.PHONY: setup demo test bench bench-rae bench-ipc bench-gtpyhop bench-asp clean

setup: $(STAMP) logic/api.qlf

# SWI-Prolog comes from Debian (no Python wheel bundles it).
/usr/bin/swipl:
	@command -v swipl >/dev/null 2>&1 || { \
	  $(SUDO) apt-get update -qq && \
	  $(SUDO) apt-get install -y -qq --no-install-recommends swi-prolog-nox >/dev/null; }

$(STAMP): pyproject.toml | /usr/bin/swipl
	@# Debian's Python needs python3-venv for venvs; install it when missing
	@test -x $(BIN)/python || $(PY) -m venv $(VENV) 2>/dev/null || { \
	  rm -rf $(VENV); \
	  $(SUDO) apt-get update -qq && \
	  $(SUDO) apt-get install -y -qq --no-install-recommends python3-venv >/dev/null && \
	  $(PY) -m venv $(VENV); }
	@$(BIN)/pip install -q --upgrade pip >/dev/null
	@$(BIN)/pip install -q -e '.[test]'
	@touch $(STAMP)

# The engine's modules as quick-load files: a process starts the engine in
# half the time (0.45 -> 0.25 s). A .qlf older than its .pl is ignored, so
# an edited module is read from its source until the next `make`; one that
# does not compile is left to the source too.
logic/api.qlf: $(wildcard logic/*.pl) | /usr/bin/swipl
	@cd logic && swipl -q -g "set_prolog_flag(optimise, true), expand_file_name('*.pl', Fs), \
	  forall(member(F, Fs), qcompile(F)), halt" -t 'halt(1)' || \
	  { rm -f *.qlf; echo "note: the engine's modules will be read from source"; }

demo: setup
	$(BIN)/rae check domains/containers.pl
	$(BIN)/rae plan domains/containers.pl --task 'put_in_pile(c1,p2)'

test: setup
	$(BIN)/python -m pytest -q

bench: setup
	$(BIN)/python bench/scaling.py

bench-asp: setup
	$(BIN)/python bench/asp.py

bench-rae: setup
	$(BIN)/python bench/rae_steps.py

bench-ipc: setup
	$(BIN)/rae bench ipc ../shared/benchmarks/ipc2020-total-order --time-limit 30 --out results-ipc.csv

bench-gtpyhop: setup
	$(BIN)/pip install -q gtpyhop
	$(BIN)/python bench/vs_gtpyhop.py

clean:
	rm -rf $(VENV) *.egg-info .pytest_cache logic/*.qlf
