"""docs/study.md names every column of every exported table, and no column that is not."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from showme.clients.study.tables import TABLES

DOC = Path(__file__).parents[2] / "docs" / "study.md"


def _documented(table: str) -> set[str]:
    text = DOC.read_text()
    section = text.split(f"\n### {table}\n", 1)[1].split("\n#", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| `")]
    return {name for row in rows for name in re.findall(r"`([a-z_]+)`", row.split(" | ")[0])}


@pytest.mark.parametrize("table", list(TABLES))
def test_every_column_is_documented(table: str) -> None:
    assert _documented(table) == set(TABLES[table])
