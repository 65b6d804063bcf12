# Two commands do everything on a fresh machine with Python 3.11 and make:
#   make demo   create .venv if missing, install geardyn, run the seed study, write demo-output/
#   make test   the same set-up, then the whole test suite
# and, for contributors (CI runs all three of test, typecheck, docs):
#   make typecheck   mypy on src/ (configured in pyproject.toml)
#   make docs        the documentation site into docs/_build/html (warnings are errors)
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
DOCS_STAMP := $(VENV)/.installed-docs-stamp
OUT    ?= demo-output

.PHONY: demo test bench lint typecheck docs clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

$(DOCS_STAMP): pyproject.toml $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[dev,docs]"
	touch $(DOCS_STAMP)

demo: $(STAMP)
	MPLBACKEND=Agg $(BIN)/geardyn demo --out $(OUT)

test: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest

bench: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python benchmarks/run_all.py

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples

typecheck: $(STAMP)
	$(BIN)/python -m mypy

# -W --keep-going: every warning (a broken cross-reference, a docstring numpydoc cannot parse,
# a gallery script that fails) fails the build, and all of them are listed at once.
# The API pages and the gallery are generated anew each time: stubs left from an older tree
# (a module added or renamed since) made autosummary fail with "stub file not found".
docs: $(DOCS_STAMP)
	rm -rf docs/_build docs/api docs/auto_examples docs/sg_execution_times.rst
	MPLBACKEND=Agg $(BIN)/sphinx-build -b html -W --keep-going -q docs docs/_build/html
	@echo "docs: open docs/_build/html/index.html"

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache docs/_build docs/api docs/auto_examples
