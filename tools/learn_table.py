"""Print the learning figures of `make bench-learn` as the README's Markdown table.

    python tools/learn_table.py build/learn/*.json

Each file is the JSON list of one `showme eval ... --json` run; rows come out by game,
then condition (sim, sim with noise 0.1 and 0.2, yes), then policy. A row from before
`decide_ms_median` was reported leaves that cell empty.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

COLUMNS = (
    "game",
    "teacher",
    "noise",
    "policy",
    "episodes",
    "turns_mean",
    "turns_max",
    "coverage_mean",
    "precision_mean",
    "full_knowledge_rate",
    "sessions_per_s",
    "decide_ms_median",
)


def cell(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.3f}" if value < 10 else f"{value:.1f}"
    return str(value)


def main(paths: list[str]) -> None:
    rows = [row for path in paths for row in json.loads(Path(path).read_text())]
    print("| " + " | ".join(COLUMNS) + " |")
    print("|" + "---|" * len(COLUMNS))
    for row in rows:
        print("| " + " | ".join(cell(row.get(c, "")) for c in COLUMNS) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
