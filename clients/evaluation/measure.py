"""Score what a learner knows against the true rules (docs/design.md section 3,
"Measuring knowledge").

coverage: true minimal win patterns the robot recognises / all of them; precision:
recognised patterns that are truly wins / all recognised (1.0 when it recognises nothing:
it has made no false claim); and each property (order, quantity, other player, and a
longer line where a line can be longer) right or wrong, where the truth is a fact of the
true rules on positions and play sequences (`facts`), never the robot's own denotation.
"""

from __future__ import annotations

from typing import Any

from showme.clients.simulated.facts import true_properties
from showme.clients.simulated.rules import (
    NOT,
    coverage_counts,
    true_patterns,
)
from showme.service.knowledge.beliefs import believed, resolved
from showme.service.knowledge.learner import LearnerState

PROPERTIES: dict[str, tuple[str, str]] = {
    "order": ("permute", "any_order"),
    "quantity": ("property", "quantity"),
    "other_player": ("other_player", "no_effect"),
    "longer": ("property", "longer"),
}


def property_report(state: LearnerState, player: int) -> dict[str, dict[str, Any]]:
    report: dict[str, dict[str, Any]] = {}
    facts = true_properties(state.spec, player)
    for name, (component, position) in PROPERTIES.items():
        truth = facts[name]
        if truth is None:
            continue  # nothing to know: no line of this game can be made longer
        rule = state.game_belief_rule(component, position)
        value = rule.belief(component, position) if rule else None
        believed_value = believed(value) if resolved(value) else None
        report[name] = {
            "believed": believed_value,
            "truth": truth,
            "right": believed_value == truth,
        }
    return report


def knowledge_report(state: LearnerState, player: int = 1) -> dict[str, Any]:
    spec = state.spec
    recognised = sorted(state.recognised())
    truths = true_patterns(spec, player)
    covered, true_claims = coverage_counts(spec, player, frozenset(recognised))
    properties = property_report(state, player)
    coverage = covered / len(truths)
    precision = true_claims / len(recognised) if recognised else 1.0
    win_lines = sorted(
        {tuple(sorted(c for c, k in r if not k.startswith(NOT))) for r in recognised}
    )
    return {
        "win_lines": [list(line) for line in win_lines],
        "recognised_patterns": len(recognised),
        "true_patterns": len(truths),
        "coverage": coverage,
        "precision": precision,
        "properties": properties,
        "full_knowledge": coverage == 1.0
        and precision == 1.0
        and all(p["right"] for p in properties.values()),
    }
