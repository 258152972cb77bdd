# Subdivision Studio. `make run` opens the studio; `make test` sets up everything and runs the tests.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: run test figures bench bench-certify bench-starts perf-doc sysdeps venv clean lint references dist docs

$(STAMP): setup.cfg pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[app,dev,lint,fast,exact,docs]'
	touch $(STAMP)

venv: $(STAMP)

# Xvfb and Qt's xcb libraries for the window tests (root on Debian, only where missing).
sysdeps:
	@bash .ci/sysdeps.sh

# exit code 3: no display (subdiv has said so in one line and what to do instead)
run: $(STAMP)
	@$(VENV)/bin/subdiv studio; rc=$$?; [ $$rc -eq 3 ] || exit $$rc

# includes tests/app/test_install.py: the built wheel installed into throw-away venvs under build/wheeltest
# (cached; `$(PY) -m pytest -m "not install"` leaves it out for quick runs).  The tests run in one worker
# per core (at most 4, pytest-xdist), a test file's tests in one worker: each worker has its own Xvfb.
test: $(STAMP) sysdeps lint
	$(PY) -m pytest -q -n auto --maxprocesses 4 --dist loadfile

# the static checks (seconds): ruff (pyproject.toml), mypy on the engine and the analysis, import-linter
lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(PY) -m tests.typecheck
	$(PY) -m tests.lint_imports

# the wheel and the sdist, into dist/
dist: $(STAMP)
	$(PY) -m build --outdir dist .

# the documentation site (Sphinx, docs/conf.py) into build/docs; any warning is an error
docs: $(STAMP)
	$(PY) -m sphinx -W --keep-going -E -q -b html docs build/docs

figures: $(STAMP)
	$(VENV)/bin/subdiv figures --out figures

bench: $(STAMP) sysdeps
	xvfb-run -a -s "-screen 0 1600x1000x24" $(PY) -m bench

# certify on python-flint and on Fractions, timed in one run (bench/certify.py; --quick: the short list)
bench-certify: $(STAMP)
	$(PY) -m bench.certify

# studio starts quiet and beside two CPU-bound processes, cold and warm, then 20 beside them, the first
# on an empty kernel cache; each goal of docs/performance.md and whether it is met (bench/starts.py)
bench-starts: $(STAMP) sysdeps
	xvfb-run -a -s "-screen 0 1600x1000x24" $(PY) -m bench.starts 20 2

# the start and command goals measured (bench/starts.py, bench/commands.py: results in build/bench/*.json),
# then docs/performance.md's and the README's numbers written from them (bench/report.py); about 10 minutes
# on a quiet 2-core machine.  `$(PY) -m bench.report` alone rewrites them from the last results.
perf-doc: $(STAMP) sysdeps
	-xvfb-run -a -s "-screen 0 1600x1000x24" $(PY) -m bench.starts 20 2
	$(PY) -m bench.commands
	$(PY) -m bench.report

clean:
	rm -rf $(VENV) figures .pytest_cache build dist *.egg-info

references: $(STAMP) sysdeps
	xvfb-run -a -s "-screen 0 1600x1000x24" $(PY) -m tests.app.make_references

# the long hostile-input run (docs/limits.md): fresh random inputs, many more of them than `make test`; then the
# process-level classes (streams, devices, signals, environment, damaged caches, concurrent studios)
.PHONY: fuzz
fuzz: $(STAMP)
	SUBDIV_FUZZ_EXAMPLES=$${SUBDIV_FUZZ_EXAMPLES:-5000} SUBDIV_FUZZ_RANDOM=1 $(PY) -m pytest -q -x tests/test_fuzz.py
	SUBDIV_FUZZ_PROCESS=$${SUBDIV_FUZZ_PROCESS:-60} SUBDIV_FUZZ_RANDOM=1 $(PY) -m pytest -q -x -n 2 tests/test_fuzz_process.py
