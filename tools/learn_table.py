"""Print the learning figures of `make bench-learn` as the Markdown table of docs/learning.md.

    python tools/learn_table.py build/learn/*.json
    python tools/learn_table.py --compare learned best build/learn/*.json

With `--compare A B`, one row per game and condition instead: A's and B's turns,
coverage, precision and full knowledge side by side, and a verdict: `better` (no less
knowledge in fewer turns, or more knowledge in no more), `same`, or `worse`; then, seed
by seed (the two met the same teacher on each), on how many seeds A ended knowing less
than B and on how many more (coverage, precision or full knowledge, by the true rules):
a row's means can hide a trade of a few seeds each way. Beside the counts, the two-sided
sign test's p: how likely a split at least this uneven is if neither policy tends to
know more (a verdict of the means on one sample can flip on the next, and p says when
it would be no surprise).

Each file is the JSON list of one `showme eval ... --json` run; rows come out by game,
then condition (sim, sim with noise 0.1 and 0.2, yes), then policy. A row from before
`decide_ms_median` was reported leaves that cell empty.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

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


KNOWLEDGE = ("coverage_mean", "precision_mean", "full_knowledge_rate")
EPSILON = 1e-9


def verdict(a: dict[str, Any], b: dict[str, Any]) -> str:
    """How A's row stands against B's, knowledge first, then turns."""
    more = any(a[k] > b[k] + EPSILON for k in KNOWLEDGE)
    less = any(a[k] < b[k] - EPSILON for k in KNOWLEDGE)
    fewer = a["turns_mean"] < b["turns_mean"] - EPSILON
    longer = a["turns_mean"] > b["turns_mean"] + EPSILON
    if not less and (fewer or (more and not longer)):
        return "better"
    if not less and not more and not longer:
        return "same"
    if more and not less:
        return "more knowledge, more turns"
    return "worse"


def _knowledge(episode: dict[str, float]) -> tuple[float, float, float]:
    return episode["coverage"], episode["precision"], float(episode["full_knowledge"])


def sign_test(less: int, more: int) -> float:
    """The two-sided exact sign test of `less` against `more` (ties left out): the chance
    of a split at least as uneven when each seed is a fair coin."""
    n, k = less + more, min(less, more)
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2**n
    return min(1.0, 2 * tail)


def seed_by_seed(a: dict[str, Any], b: dict[str, Any]) -> str:
    """ "less / more": A's seeds that end knowing less than B's on the same seed, and more
    (more in one measure and less in none); empty for rows written before `per_episode`."""
    if "per_episode" not in a or "per_episode" not in b:
        return ""
    theirs = {e["seed"]: _knowledge(e) for e in b["per_episode"]}
    less = more = 0
    for episode in a["per_episode"]:
        if episode["seed"] not in theirs:
            continue
        pairs = list(zip(_knowledge(episode), theirs[episode["seed"]], strict=True))
        lower = any(x < y - EPSILON for x, y in pairs)
        less += lower
        more += not lower and any(x > y + EPSILON for x, y in pairs)
    if less + more == 0:
        return "0 / 0"
    return f"{less} / {more} (p {sign_test(less, more):.2g})"


def compare(first: str, second: str, paths: list[str]) -> None:
    rows = [row for path in paths for row in json.loads(Path(path).read_text())]
    by_key = {(r["game"], r["teacher"], r["noise"], r["policy"]): r for r in rows}
    header = ["game", "teacher", "noise", "turns", "coverage", "precision", "full", "verdict"]
    header.append("seeds knowing less / more (sign test)")
    print("| " + " | ".join(header) + f" |\n|{'---|' * len(header)}")
    print(f"<!-- each cell: {first} / {second} -->")
    for game, teacher, noise, policy in by_key:
        if policy != first or (game, teacher, noise, second) not in by_key:
            continue
        a, b = by_key[(game, teacher, noise, first)], by_key[(game, teacher, noise, second)]
        pairs = [
            f"{cell(a[c])} / {cell(b[c])}"
            for c in ("turns_mean", "coverage_mean", "precision_mean", "full_knowledge_rate")
        ]
        cells = [game, teacher, cell(noise), *pairs, verdict(a, b), seed_by_seed(a, b)]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if sys.argv[1:2] == ["--compare"]:
        compare(sys.argv[2], sys.argv[3], sys.argv[4:])
    else:
        main(sys.argv[1:])
