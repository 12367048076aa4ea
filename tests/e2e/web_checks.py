"""What the browser tests check on every screen of the page: axe-core's accessibility
rules (through `axe-playwright-python`, no serious or critical violation), and the
screenshots a person looks at, saved to `$SHOWME_WEB_FIGURES` (docs/figures) when set."""

from __future__ import annotations

import os
from collections import Counter
from pathlib import Path
from typing import Any

IMPACTS = ("minor", "moderate", "serious", "critical")
AUDITED: dict[str, Counter[str]] = {}
"""Violations by impact for each screen audited in this run (docs/web.md's table)."""


def audit(page: Any, screen: str) -> Counter[str]:
    """axe-core on the page as it is now; fails on a serious or critical violation."""
    from axe_playwright_python.sync_playwright import Axe

    violations = Axe().run(page).response["violations"]
    counts: Counter[str] = Counter()
    for violation in violations:
        counts[violation["impact"] or "minor"] += len(violation["nodes"])
    AUDITED[screen] = counts
    bad = [
        (v["id"], v["impact"], [n["target"] for n in v["nodes"]][:3], v["help"])
        for v in violations
        if v["impact"] in ("serious", "critical")
    ]
    assert not bad, f"{screen}: {bad}"
    return counts


def table() -> str:
    """The audited screens as a Markdown table of violations (nodes) by impact."""
    lines = ["| screen | " + " | ".join(IMPACTS) + " |", "|---" * (len(IMPACTS) + 1) + "|"]
    for screen, counts in AUDITED.items():
        lines.append(f"| {screen} | " + " | ".join(str(counts[i]) for i in IMPACTS) + " |")
    return "\n".join(lines)


def shoot(page: Any, name: str, fallback: Path) -> Path:
    """A screenshot of the viewport, kept in $SHOWME_WEB_FIGURES when that is set."""
    folder = Path(os.environ.get("SHOWME_WEB_FIGURES") or fallback)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.png"
    page.screenshot(path=str(path))
    return path
