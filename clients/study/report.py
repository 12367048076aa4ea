"""A study's figures by condition: from the sessions table rows (`clients.study.tables`).

Pure arithmetic over rows; the command gathers the rows from the event store. Knowledge
means are over the sessions whose game is known here (the others have no knowledge
values); a condition of the study file with no session yet still has its row, of zeros.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from statistics import mean
from typing import TYPE_CHECKING, Any

from showme.clients.study.study_file import StudyFile
from showme.clients.study.tables import Row

if TYPE_CHECKING:
    from matplotlib.figure import Figure

FIGURES = (
    "participants", "sessions", "finished", "turns_mean", "coverage_mean", "precision_mean",
    "full_knowledge_rate", "duration_s_mean",
)  # fmt: skip


def study_sessions(study: StudyFile, sessions: Iterable[Row]) -> list[Row]:
    return [row for row in sessions if row["study"] == study.name]


def condition_figures(
    study: StudyFile, sessions: Sequence[Row], *, by_game: bool = False
) -> list[Row]:
    """One row per condition (and game, `by_game`), the study file's conditions first in
    their order, then any recorded condition it does not name (marked `in_study_file`)."""
    named = [c.name for c in study.conditions]
    recorded = sorted({str(r["condition"]) for r in sessions} - set(named))
    figures = []
    for condition in (*named, *recorded):
        rows = [r for r in sessions if r["condition"] == condition]
        games = sorted({str(r["game"]) for r in rows}) if by_game else [None]
        for game in games:
            mine = [r for r in rows if game is None or r["game"] == game]
            policy = study.condition(condition).policy if condition in named else None
            head: Row = {"condition": condition, "policy": policy}
            if by_game:
                head["game"] = game
            figures.append({**head, **_figures(mine), "in_study_file": condition in named})
    return figures


def _figures(rows: Sequence[Row]) -> Row:
    known = [r for r in rows if r["coverage"] is not None]
    return {
        "participants": len({r["participant"] for r in rows}),
        "sessions": len(rows),
        "finished": sum(r["status"] == "finished" for r in rows),
        "turns_mean": _mean(r["turns"] for r in rows),
        "coverage_mean": _mean(r["coverage"] for r in known),
        "precision_mean": _mean(r["precision"] for r in known),
        "full_knowledge_rate": _mean(float(bool(r["full_knowledge"])) for r in known),
        "duration_s_mean": _mean(r["duration_s"] for r in rows),
    }


def _mean(values: Iterable[float]) -> float | None:
    listed = list(values)
    return mean(listed) if listed else None


def figures_plot(study: StudyFile, figures: Sequence[Row]) -> Figure:
    """Three panels by condition: mean question turns, mean coverage, full-knowledge rate."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(10, 3.6), layout="constrained")
    panels = figure.subplots(1, 3)
    labels = [
        "\n".join([str(r["condition"]), *([str(r["game"])] if "game" in r else [])])
        + f"\nn={r['sessions']}"
        for r in figures
    ]
    for axes, (key, name) in zip(
        panels,
        (
            ("turns_mean", "question turns (mean)"),
            ("coverage_mean", "coverage (mean)"),
            ("full_knowledge_rate", "full knowledge (share of sessions)"),
        ),
        strict=True,
    ):
        values: list[Any] = [r[key] or 0.0 for r in figures]
        axes.bar(range(len(values)), values, color="#4878a8")
        axes.set_xticks(range(len(values)), labels, fontsize=8)
        axes.set_title(name, fontsize=10)
        if key != "turns_mean":
            axes.set_ylim(0, 1)
    figure.suptitle(study.title or f"study {study.name}", fontsize=11)
    return figure
