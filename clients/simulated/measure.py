"""Score what a learner knows against the true rules (DESIGN section 3, "Measuring").

coverage: true minimal win patterns the robot recognises / all of them; precision:
recognised patterns that are truly wins / all recognised (1.0 when it recognises nothing:
it has made no false claim); and each property (order, quantity, other player) right or
wrong, where the truth is what a perfect teacher says about the first rule.
"""

from __future__ import annotations

from typing import Any

from showme.clients.simulated.rules import (
    by_cells,
    claim_holds,
    covered_by,
    is_true_win,
    true_patterns,
)
from showme.schema.acts import RequestInfo, RequestOtherPlayer, RobotAct
from showme.schema.functions import Permute, WinProperty
from showme.service.knowledge.beliefs import believed, resolved
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.learner import LearnerState

PROPERTIES: dict[str, tuple[str, str]] = {
    "order": ("permute", "any_order"),
    "quantity": ("property", "quantity"),
    "other_player": ("other_player", "no_effect"),
}


def _property_question(name: str, rule: int, player: int) -> RobotAct:
    if name == "order":
        return RequestInfo(player=player, rule=rule, functions=(Permute(),))
    if name == "quantity":
        return RequestInfo(player=player, rule=rule, functions=(WinProperty(feature="quantity"),))
    return RequestOtherPlayer(player=player, rule=rule)


def property_report(state: LearnerState, player: int) -> dict[str, dict[str, Any]]:
    report: dict[str, dict[str, Any]] = {}
    for name, (component, position) in PROPERTIES.items():
        rule = state.game_belief_rule(component, position)
        value = rule.belief(component, position) if rule else None
        believed_value = believed(value) if resolved(value) else None
        truth = None
        if state.rules:
            boards, claim = denote(state, _property_question(name, 1, player))
            truth = claim_holds(state.spec, boards, claim, player)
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
    known = by_cells(recognised)
    covered = sum(covered_by(t, known) for t in truths)
    truth_index = by_cells(truths)
    true_claims = sum(is_true_win(r, truth_index) for r in recognised)
    properties = property_report(state, player)
    coverage = covered / len(truths)
    precision = true_claims / len(recognised) if recognised else 1.0
    win_lines = sorted({tuple(sorted(c for c, _ in r)) for r in recognised})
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
