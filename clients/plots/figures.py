"""The paper's figures as matplotlib figures: belief vectors (Figure 3), the learned tree
(Figure 4) and learning curves.

matplotlib, not hand-written SVG, because the files must be PNG as well as SVG (and the
curves need axes, ticks and a legend): one drawing saves to any of its formats. Figures
are built with `matplotlib.figure.Figure`, never pyplot, so nothing global (no backend,
no open windows) is touched and a figure is just a value to save.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyBboxPatch

from showme.clients.evaluation.curves import Curve
from showme.schema.game import GameSpec

COMPONENT_COLOURS = {
    "property": "#7c3aed",
    "permute": "#0891b2",
    "translate": "#2563eb",
    "rotate": "#16a34a",
    "other_player": "#ea580c",
    "coordinate": "#64748b",
}
COLOUR_WORDS = {"yellow": "#facc15", "red": "#dc2626", "blue": "#2563eb", "orange": "#f97316"}
POLICY_STYLES = {
    "best": "#2563eb",
    "semi-random": "#ea580c",
    "visual": "#16a34a",
    "learned": "#7c3aed",
}


def piece_colour(spec: GameSpec) -> str:
    """The first player's colour when the game names one, else a neutral teal."""
    owns = spec.players[0].owns
    if owns is None or spec.owner_feature is None:
        return "#0891b2"
    word = spec.feature(spec.owner_feature).word(owns)
    return COLOUR_WORDS.get(word, "#0891b2")


def beliefs_figure(rules: Sequence[dict[str, Any]], title: str) -> Figure:
    """One panel per rule: every position of every component as a bar, `None` in grey."""
    rows = [sum(len(v) for v in rule["vectors"].values()) for rule in rules] or [1]
    figure = Figure(figsize=(7.5, 0.26 * sum(rows) + 1.1 * len(rows) + 0.6), layout="constrained")
    figure.suptitle(title, fontsize=12)
    if not rules:
        axes = figure.subplots()
        axes.axis("off")
        axes.text(0.5, 0.5, "no rule yet: every vector has its mass on None", ha="center")
        return figure
    panels = figure.subplots(len(rules), 1, squeeze=False, height_ratios=rows)[:, 0]
    for axes, rule in zip(panels, rules, strict=True):
        labels, values, colours = [], [], []
        for component, vector in rule["vectors"].items():
            for position, p in sorted(vector.items(), key=lambda kv: kv[0] == "None"):
                labels.append(f"{component}: {position}")
                values.append(p)
                colours.append("#cbd5e1" if position == "None" else COMPONENT_COLOURS[component])
        ys = list(range(len(labels)))[::-1]
        axes.barh(ys, values, color=colours, height=0.7)
        axes.set_yticks(ys, labels, fontsize=8)
        axes.set_xlim(0, 1)
        axes.tick_params(axis="x", labelsize=8)
        for y, p in zip(ys, values, strict=True):
            axes.text(min(p, 0.9) + 0.01, y, f"{p:.2f}", va="center", fontsize=7)
        cells = " ".join(f"{cell}:{piece}" for cell, piece in rule["pattern"])
        axes.set_title(f"rule {rule['rule']}: pattern {cells}, pivot {rule['pivot']}", fontsize=9)
        axes.grid(axis="x", alpha=0.3)
    panels[-1].set_xlabel("belief (probability)", fontsize=9)
    return figure


def _board(axes: Any, spec: GameSpec, x: float, y: float, path: list[Any], edge: str) -> None:
    """A small board at (x, y) (bottom left), the path's cells filled and numbered."""
    cells = [step for step in path if isinstance(step, int)]
    frame = FancyBboxPatch(
        (x, y), spec.cols, spec.rows, boxstyle="round,pad=0.15", fc="#1e3a8a", ec=edge, lw=2
    )
    axes.add_patch(frame)
    for cell in range(spec.cells):
        row, col = divmod(cell, spec.cols)
        centre = (x + col + 0.5, y + row + 0.5)
        filled = cell in cells
        axes.add_patch(Circle(centre, 0.38, fc=piece_colour(spec) if filled else "#e5e7eb"))
        if filled:
            axes.text(*centre, str(cells.index(cell) + 1), ha="center", va="center", fontsize=6)


def tree_figure(spec: GameSpec, tree: dict[str, Any], title: str) -> Figure:
    """Figure 4: the root (the player to move) and one branch per path set or path."""
    branches = tree["root"]["branches"]
    gap = 1.6
    width = max(1, len(branches)) * (spec.cols + gap) + gap
    height = spec.rows + 6.5
    figure = Figure(figsize=(max(4.0, width * 0.42), height * 0.42), layout="constrained")
    axes = figure.subplots()
    axes.set_xlim(0, width)
    axes.set_ylim(-3.2, height - 0.5)
    axes.set_aspect("equal")
    axes.axis("off")
    axes.set_title(title, fontsize=11)
    root = (width / 2, height - 1.6)
    axes.add_patch(Circle(root, 0.7, fc="#f59e0b"))
    axes.text(root[0], root[1] - 1.3, f"{tree['root']['to_move']} to move", ha="center", fontsize=9)
    for index, branch in enumerate(branches):
        x = gap + index * (spec.cols + gap)
        colour = "#3b82f6" if branch["kind"] == "abstract" else "#16a34a"
        axes.plot([root[0], x + spec.cols / 2], [root[1] - 1.8, spec.rows + 0.4], color=colour)
        abstract = branch["kind"] == "abstract"
        _board(axes, spec, x, 0, branch["example"] if abstract else branch["path"], colour)
        label = f"all {branch['paths']}: {branch['shape']}" if abstract else branch["shape"]
        axes.text(x + spec.cols / 2, -1.0, label, ha="center", fontsize=8)
        detail = f"rule {branch['rule']}, order: {branch['order']}"
        axes.text(x + spec.cols / 2, -2.0, detail, ha="center", fontsize=7, color="#555")
    if not branches:
        axes.text(root[0], spec.rows / 2, "nothing learned yet", ha="center", fontsize=9)
    return figure


def learning_figure(curves: Sequence[Curve], title: str) -> Figure:
    """Coverage and the share of learners in full knowledge, by question exchange."""
    figure = Figure(figsize=(7.5, 5.5), layout="constrained")
    top, bottom = figure.subplots(2, 1, sharex=True)
    figure.suptitle(title, fontsize=12)
    for curve in curves:
        colour = POLICY_STYLES.get(curve.policy)
        exchanges = range(len(curve.coverage))
        top.plot(exchanges, curve.coverage, marker=".", label=curve.policy, color=colour)
        bottom.plot(exchanges, curve.full_knowledge, marker=".", label=curve.policy, color=colour)
    top.set_ylabel("coverage (mean)")
    bottom.set_ylabel("full knowledge (share)")
    bottom.set_xlabel("question exchanges")
    for axes in (top, bottom):
        axes.set_ylim(-0.03, 1.03)
        axes.grid(alpha=0.3)
    top.legend(loc="lower right")
    return figure


def training_figure(
    curve: Sequence[float],
    history: Sequence[dict[str, Any]],
    validation: dict[str, Any],
    title: str,
    grouping: dict[str, float] | None = None,
) -> Figure:
    """A training run of the learned policy: the return of each episode the search's mean
    played (dots) and its moving mean, and by round the mean's return against `best`'s on
    the same episodes (common random numbers) and the score the search ranked it by (a
    loss against `best` weighing ten times a gain), with the final validation returns;
    with `grouping` (files whose search chose a grouping limit), the score of each grouping limit on
    the grid the search's result was tried with, where a cliff shows the rare losses."""
    rows = 3 if grouping else 2
    figure = Figure(figsize=(7.5, 5.5 if rows == 2 else 8.0), layout="constrained")
    top, bottom, *rest = figure.subplots(rows, 1)
    figure.suptitle(title, fontsize=12)
    episodes = range(1, len(curve) + 1)
    top.plot(episodes, curve, ".", markersize=2, alpha=0.3, color="#64748b", label="episode")
    window = max(1, len(curve) // 30)
    if len(curve) >= window:
        kernel = [1.0 / window] * window
        smooth = np.convolve(np.asarray(curve, dtype=float), kernel, mode="valid")
        top.plot(range(window, len(curve) + 1), smooth, color="#2563eb", label="moving mean")
    top.set_xlabel("training episode (the search's mean policy)")
    top.set_ylabel("return")
    top.grid(alpha=0.3)
    top.legend(loc="lower right")
    rounds = [h["round"] for h in history]
    gain = [h["mean_return"] - h["best_return"] for h in history]
    bottom.plot(rounds, gain, marker="o", color="#2563eb", label="learned (mean) - best, batch")
    scores = [h["mean_score"] for h in history if "mean_score" in h]
    if len(scores) == len(history):  # files from before the paired score have none
        bottom.plot(rounds, scores, marker="x", color="#9333ea", label="its score (losses x10)")
    bottom.axhline(0.0, color="#ea580c", linestyle="--", label="best")
    final = validation["rounds"][-1] - validation["imitation"]
    bottom.axhline(final, color="#16a34a", linestyle=":", label="learned - best, validation")
    bottom.set_xlabel("round of the search")
    bottom.set_ylabel("return over best's (mean)")
    bottom.grid(alpha=0.3)
    bottom.legend(loc="lower right")
    if grouping and rest:
        limits = sorted((float(k), v) for k, v in grouping.items())
        grid = rest[0]
        grid.plot([g for g, _ in limits], [v for _, v in limits], marker="o", color="#9333ea")
        chosen = float(validation.get("refined", {}).get("group_below", float("nan")))
        grid.axvline(chosen, color="#16a34a", linestyle=":", label=f"kept: {chosen:g}")
        grid.axhline(0.0, color="#ea580c", linestyle="--", label="best")
        grid.set_xlabel("grouping limit (chance that a grouped belief is wrong)")
        grid.set_ylabel("score against best (losses x10)")
        grid.grid(alpha=0.3)
        grid.legend(loc="lower left")
    return figure
