"""Belief vectors as a person reads them (the paper's Figure 3).

Each component of eq. (1) shows its positions and a `None` entry: the mass not yet moved
by any answer. Before any demonstration the coordinate vector is empty and every other
vector has all its mass on `None`.
"""

from __future__ import annotations

from typing import Any

from showme.service.knowledge.beliefs import COMPONENTS, conflicting
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Rule


def empty_vector() -> dict[str, dict[str, float]]:
    return {c: ({} if c == "coordinate" else {"None": 1.0}) for c in COMPONENTS}


def rule_vector(rule: Rule) -> dict[str, Any]:
    vectors = empty_vector()
    conflicts = []

    def order(item: tuple[tuple[str, str], object]) -> tuple[str, int, str]:
        (component, position), _ = item
        return component, int(position) if position.isdigit() else -1, position

    for (component, position), value in sorted(rule.beliefs.items(), key=order):
        # A kind's own component beyond eq. 1's (the mirror image) is shown once heard.
        vector = vectors.setdefault(component, {"None": 1.0})
        vector[position] = round(value.p, 6)
        if component != "coordinate":
            vector["None"] = round(min(vector["None"], 1 - value.confidence), 6)
        if conflicting(value):
            conflicts.append(
                {"component": component, "position": position, "yes": value.yes, "no": value.no}
            )
    return {
        "rule": rule.id,
        "player": rule.player,
        "pattern": [list(p) for p in sorted(rule.base.pieces)],
        "pivot": rule.base.pivot,
        "vectors": vectors,
        "conflicts": conflicts,
    }


def belief_report(state: LearnerState) -> list[dict[str, Any]]:
    return [rule_vector(rule) for rule in state.rules]
