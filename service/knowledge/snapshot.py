"""A learner state as plain JSON and back: what a snapshot stores.

The store keeps a snapshot every N events so that resuming a long-lived learner reads one
row and a few events instead of its whole history; a snapshot plus the events after it
must fold to exactly the state of the full log (tested).
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from showme.schema.events import BeliefValue, Lesson, MovePlayed
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.learner import GameInPlay, LearnerState
from showme.service.knowledge.rules import Rule

SNAPSHOT_VERSION = 2  # 2: a rule's beliefs in the order first heard


def _rule_to_json(rule: Rule) -> dict[str, Any]:
    return {
        "id": rule.id,
        "player": rule.player,
        "pivot": rule.base.pivot,
        "pieces": sorted([cell, piece] for cell, piece in rule.base.pieces),
        "beliefs": [
            [component, position, value.model_dump()]
            for (component, position), value in rule.beliefs.items()  # as first heard
        ],
    }


def _rule_from_json(data: dict[str, Any]) -> Rule:
    return Rule(
        id=data["id"],
        player=data["player"],
        base=Pattern(pivot=data["pivot"], pieces=frozenset((c, p) for c, p in data["pieces"])),
        beliefs={(c, p): BeliefValue(**v) for c, p, v in data["beliefs"]},
    )


def _game_to_json(game: GameInPlay | None) -> dict[str, Any] | None:
    if game is None:
        return None
    fields = asdict(game)
    fields["moves"] = [m.model_dump() for m in game.moves]
    return fields


def _game_from_json(data: dict[str, Any] | None) -> GameInPlay | None:
    if data is None:
        return None
    moves = tuple(MovePlayed.model_validate(m) for m in data["moves"])
    return GameInPlay(**{**data, "moves": moves})


def state_to_json(state: LearnerState) -> dict[str, Any]:
    return {
        "snapshot_version": SNAPSHOT_VERSION,
        "learner": state.learner,
        "owner": state.owner,
        "game": state.game,
        "session_id": state.session_id,
        "policy": state.policy,
        "seed": state.seed,
        "params": dict(state.params),
        "rules": [_rule_to_json(r) for r in state.rules],
        "turn": state.turn,
        "sessions": state.sessions,
        "asked": sorted([rule, formal] for rule, formal in state.asked),
        "no_more_rules": state.no_more_rules,
        "doubted_no_more": state.doubted_no_more,
        "status": state.status,
        "paused_by": state.paused_by,
        "games_played": state.games_played,
        "game_in_play": _game_to_json(state.game_in_play),
        "lesson": state.lesson.model_dump() if state.lesson else None,
        "version": state.version,
    }


def state_from_json(data: dict[str, Any]) -> LearnerState:
    if data.get("snapshot_version") != SNAPSHOT_VERSION:
        raise ValueError(
            f"snapshot version {data.get('snapshot_version')!r} is not {SNAPSHOT_VERSION}"
        )
    return LearnerState(
        learner=data["learner"],
        owner=data["owner"],
        game=data["game"],
        session_id=data["session_id"],
        policy=data["policy"],
        seed=data["seed"],
        params=dict(data["params"]),
        rules=tuple(_rule_from_json(r) for r in data["rules"]),
        turn=data["turn"],
        sessions=data["sessions"],
        asked=frozenset((rule, formal) for rule, formal in data["asked"]),
        no_more_rules=data["no_more_rules"],
        doubted_no_more=data.get("doubted_no_more", False),
        status=data["status"],
        paused_by=data.get("paused_by"),  # absent from snapshots written before pause causes
        # absent from snapshots written before games were played:
        games_played=data.get("games_played", 0),
        game_in_play=_game_from_json(data.get("game_in_play")),
        lesson=Lesson.model_validate(data["lesson"]) if data.get("lesson") else None,
        version=data["version"],
    )
