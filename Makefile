# Each target sets itself up: a .venv from PyPI, rebuilt when pyproject.toml changes.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo check test lint bench-learn clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/showme demo

# The fast tier, for the edit-test loop: every test not marked slow (docs/performance.md).
check: $(STAMP)
	$(BIN)/python -m pytest -q -n 2 -m "not slow"

# The whole suite on every core; tests of one xdist_group share a worker (loadgroup).
test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadgroup

# mypy cannot follow setuptools' editable mapping, so it reads a tree of links that
# mirrors the installed layout (showme/schema -> ../schema, ...).
TYPECHECK := .typecheck
lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	rm -rf $(TYPECHECK) && mkdir -p $(TYPECHECK)/showme
	cp showme/*.py showme/py.typed $(TYPECHECK)/showme/
	for d in schema service clients robotd migrations games; do [ -d $$d ] && ln -s ../../$$d $(TYPECHECK)/showme/$$d || true; done
	cd $(TYPECHECK) && ../$(BIN)/mypy --config-file ../pyproject.toml -p showme

# The learning figures of the README: every game and variant, every policy, with the
# simulated teacher, with it at noise 0.1 and 0.2, and with the yes-sayer. A larger
# paired sample of two policies (the README's "Larger samples"):
#   make bench-learn LEARN_POLICIES=best,learned LEARN_EPISODES=300 LEARN_LARGE_EPISODES=100 \
#     LEARN_SEED=30001 LEARN=build/learn-large
SMALL_GAMES := connect4 tictactoe gobblet connect4-straight tictactoe-4x4 tictactoe-4x4-straight connect5
LARGE_GAMES := quarto quarto-squares gomoku
LEARN ?= build/learn
LEARN_POLICIES ?= all
LEARN_EPISODES ?= 20
LEARN_LARGE_EPISODES ?= 10
LEARN_SEED ?= 1
bench-learn: $(STAMP)
	rm -rf $(LEARN) && mkdir -p $(LEARN)
	for game in $(SMALL_GAMES) $(LARGE_GAMES); do \
	  n=$(LEARN_EPISODES); case " $(LARGE_GAMES) " in *" $$game "*) n=$(LEARN_LARGE_EPISODES);; esac; \
	  run="$(BIN)/showme eval --game $$game --policy $(LEARN_POLICIES) --episodes $$n --seed $(LEARN_SEED) --json"; \
	  $$run > $(LEARN)/$$game-1-sim.json; \
	  $$run --noise 0.1 > $(LEARN)/$$game-2-noise.json; \
	  $$run --noise 0.2 > $(LEARN)/$$game-3-noise.json; \
	  $$run --teacher yes > $(LEARN)/$$game-4-yes.json; \
	done
	$(BIN)/python tools/learn_table.py $$(ls $(LEARN)/*.json)

clean:
	rm -rf $(VENV) build *.egg-info
