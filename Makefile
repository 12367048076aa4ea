# Each target sets itself up: a .venv from PyPI, rebuilt when pyproject.toml changes.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench-learn clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/showme demo

test: $(STAMP)
	$(BIN)/python -m pytest -q

# mypy cannot follow setuptools' editable mapping, so it reads a tree of links that
# mirrors the installed layout (showme/schema -> ../schema, ...).
TYPECHECK := .typecheck
lint: $(STAMP)
	$(BIN)/ruff check .
	rm -rf $(TYPECHECK) && mkdir -p $(TYPECHECK)/showme
	cp showme/*.py showme/py.typed $(TYPECHECK)/showme/
	for d in schema service clients robotd migrations games; do [ -d $$d ] && ln -s ../../$$d $(TYPECHECK)/showme/$$d || true; done
	cd $(TYPECHECK) && ../$(BIN)/mypy --config-file ../pyproject.toml -p showme

# The learning figures of the README: every game, every policy, with and without noise.
bench-learn: $(STAMP)
	for game in connect4 tictactoe gobblet; do \
	  $(BIN)/showme eval --game $$game --policy all --episodes 100 --seed 1; \
	  $(BIN)/showme eval --game $$game --policy all --episodes 100 --seed 1 --noise 0.1; \
	done
	$(BIN)/showme eval --game quarto --policy all --episodes 20 --seed 1
	$(BIN)/showme eval --game quarto --policy all --episodes 20 --seed 1 --noise 0.1

clean:
	rm -rf $(VENV) build *.egg-info
