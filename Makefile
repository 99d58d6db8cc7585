# The two set-up commands of the README. Each creates or reuses .venv and installs the project.
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
OUT    ?= demo-out

.PHONY: demo test lint docs references dist-check bench results results-check mutate clean

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p $(OUT)
	$(VENV)/bin/qiskit-astar plan --scenario 30-35 --seed 0 --planner euclidean,influence,qaoa,cqrw \
		--backend aer --plot $(OUT)/plan-30-35.png
	$(VENV)/bin/qiskit-astar reproduce --seeds 1 --backend aer --out $(OUT)/reproduction --overwrite

test: $(STAMP)
	$(PY) -m pytest

lint: $(STAMP)
	$(PY) -m pip install --quiet -e '.[dev]'
	$(VENV)/bin/ruff check qiskit_astar tests benchmarks
	$(VENV)/bin/mypy qiskit_astar
	$(VENV)/bin/lint-imports

# The documentation site, warnings as errors (.ci/run builds it, so a broken reference fails CI).
docs: $(STAMP)
	$(PY) -m pip install --quiet -e '.[docs]'
	rm -rf docs/_build docs/apidocs
	$(PY) -m sphinx -W --keep-going -q -b html docs docs/_build/html
	@echo "docs/_build/html/index.html"

# The committed CLI and parameter references (docs/reference/), from the declarations.
references: $(STAMP)
	$(PY) docs/references.py

# The wheel and the sdist install into a fresh venv (no .venv, no clone on the path) and plan.
DIST_VENV ?= $(or $(TMPDIR),/tmp)/qiskit-astar-dist-check
dist-check: $(STAMP)
	$(PY) -m pip install --quiet build
	rm -rf dist $(DIST_VENV)
	$(PY) -m build --outdir dist .
	python3 -m venv $(DIST_VENV)
	$(DIST_VENV)/bin/python -m pip install --quiet dist/*.whl
	cd $(DIST_VENV) && bin/qiskit-astar --version && bin/qiskit-astar plan --scenario 20-17
	$(DIST_VENV)/bin/python -m pip install --quiet --force-reinstall --no-deps dist/*.tar.gz
	cd $(DIST_VENV) && bin/qiskit-astar plan --scenario 20-17 --planner euclidean,qaoa --backend aer --no-cache
	rm -rf $(DIST_VENV)

# Every table and figure under docs/results, each folder with its RECORD.json (about 1.5 h on
# 2 cores); QUICK=1: a one-seed version into build/results-quick in minutes (CI runs it).
results: $(STAMP)
	$(PY) -m pip install --quiet -e '.[mitigation,bench]'
	$(PY) benchmarks/results.py $(if $(QUICK),--quick)

# Rerun a cheap sample of each published study at this checkout (minutes); exit 1 where a
# published number is one the code no longer gives.
results-check: $(STAMP)
	$(PY) -m pip install --quiet -e '.[mitigation,bench]'
	$(PY) benchmarks/results.py --check

# Mutation testing ([tool.mutmut] in pyproject.toml: the modules and their tests); fails where a
# module scores under 90 % or a survivor is neither killed nor listed in tests/mutation/.
mutate: $(STAMP)
	$(PY) -m pip install --quiet -e '.[mutate]'
	rm -rf mutants
	$(VENV)/bin/mutmut run
	$(PY) tests/mutation/score.py

bench: $(STAMP)
	$(PY) -m pip install --quiet -e '.[bench]'
	$(PY) benchmarks/bench_search.py

clean:
	rm -rf $(OUT) .pytest_cache docs/_build docs/apidocs dist mutants
