# Each target sets itself up: a .venv with the exact versions of requirements.lock (hashes
# checked), rebuilt when the lock or pyproject.toml changes. `make lock` refreshes the lock;
# docs/development.md says when.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
LOCK := requirements.lock

# pip reads no configuration file: the lock's hashes name PyPI's files, and a machine's own
# constraints file or extra index (there on one machine, missing on the next) would make
# the install differ from a fresh machine's. PIP_INDEX_URL still points pip at a mirror.
PIP := PIP_CONFIG_FILE=/dev/null $(BIN)/python -m pip --disable-pip-version-check

.PHONY: demo check test lint lock upgrade lock-check bench-learn clean

# The lock holds setuptools and wheel too, so the project is built without fetching
# anything unpinned; `pip check` fails here when pyproject.toml needs a package the lock
# lacks (run `make lock`).
$(STAMP): pyproject.toml $(LOCK)
	$(PYTHON) -m venv --clear $(VENV)
	$(PIP) install --quiet --require-hashes -r $(LOCK)
	$(PIP) install --quiet --no-deps --no-build-isolation -e .
	$(PIP) check || { echo "$(LOCK) is out of step with pyproject.toml: run make lock" >&2; exit 1; }
	touch $(STAMP)

# The lock is written by uv (a pinned version, in a venv of its own, so locking never needs
# the project's venv) for every platform and every Python the project supports, one version
# of each package for all of them. `make lock` keeps the versions already locked and
# resolves only what pyproject.toml changed; `make upgrade` takes the newest of everything;
# `make lock-check` fails when locking again would change the file.
UV_VERSION := 0.13.15
UV := build/uv-$(UV_VERSION)/bin/uv
BUILD_REQUIRES := $(PYTHON) -c 'import tomllib; print(*tomllib.load(open("pyproject.toml", "rb"))["build-system"]["requires"], sep="\n")'
COMPILE := $(UV) pip compile --quiet pyproject.toml - --extra dev --universal \
	--fork-strategy fewest --python-version 3.11 --generate-hashes --custom-compile-command 'make lock'

$(UV):
	$(PYTHON) -m venv --clear build/uv-$(UV_VERSION)
	PIP_CONFIG_FILE=/dev/null build/uv-$(UV_VERSION)/bin/python -m pip install --quiet \
	  --disable-pip-version-check uv==$(UV_VERSION)

lock: $(UV)
	$(BUILD_REQUIRES) | $(COMPILE) -o $(LOCK)

upgrade: $(UV)
	$(BUILD_REQUIRES) | $(COMPILE) --upgrade -o $(LOCK)

lock-check: $(UV)
	mkdir -p build && cp $(LOCK) build/lock-check.txt
	$(BUILD_REQUIRES) | $(COMPILE) -o build/lock-check.txt
	diff -u $(LOCK) build/lock-check.txt || { echo "$(LOCK) is out of step with pyproject.toml: run make lock" >&2; exit 1; }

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
	cd $(TYPECHECK) && $(abspath $(BIN))/mypy --config-file ../pyproject.toml -p showme

# The learning figures of the README: every game and variant, every policy, with the
# simulated teacher, with it at noise 0.1 and 0.2, and with the yes-sayer. A larger
# paired sample of two policies (the README's "Larger samples"):
#   make bench-learn LEARN_POLICIES=best,learned LEARN_EPISODES=300 LEARN_LARGE_EPISODES=100 \
#     LEARN_SEED=30001 LEARN=build/learn-large
SMALL_GAMES := connect4 tictactoe gobblet connect4-straight tictactoe-4x4 tictactoe-4x4-straight connect5 \
  connect4-squares connect4-l connect4-s connect4-column corners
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
