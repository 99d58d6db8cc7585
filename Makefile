# The two set-up commands of the README. Each creates or reuses .venv and installs the project.
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
OUT    ?= demo-out

.PHONY: demo test lint bench clean

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p $(OUT)
	$(VENV)/bin/qiskit-astar plan --scenario 30-35 --seed 0 --planner euclidean,influence,qaoa,cqrw \
		--backend aer --plot $(OUT)/plan-30-35.png
	$(VENV)/bin/qiskit-astar reproduce --seeds 1 --backend aer --out $(OUT)/reproduction

test: $(STAMP)
	$(PY) -m pytest

lint: $(STAMP)
	$(PY) -m pip install --quiet -e '.[dev]'
	$(VENV)/bin/ruff check qiskit_astar tests benchmarks
	$(VENV)/bin/mypy qiskit_astar
	$(VENV)/bin/lint-imports

bench: $(STAMP)
	$(PY) benchmarks/bench_search.py

clean:
	rm -rf $(OUT) .pytest_cache
