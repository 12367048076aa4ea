"""The suite's dev tools (`tools/`: the regression recorder) are not installed: put them on
the path for the tests that use them.

Two tiers (docs/performance.md): `make check` runs the tests not marked `slow`, `make
test` runs every test. Everything under `tests/e2e` starts real processes, so it is slow
by its folder; a slow test elsewhere says so with `@pytest.mark.slow`.
"""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))

E2E = Path(__file__).resolve().parent / "e2e"


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if E2E in item.path.parents:
            item.add_marker(pytest.mark.slow)
