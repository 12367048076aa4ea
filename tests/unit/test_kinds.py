"""One place per question kind: every function of Tables 2-4 is told apart only by its
kind module (`service/kinds/`), so a new kind is one module and its line in the table."""

from __future__ import annotations

import ast
import typing
from collections.abc import Sequence
from pathlib import Path

import pytest

from showme.schema import functions
from showme.schema.acts import RequestInfo
from showme.schema.board import Board
from showme.schema.functions import Function, WinProperty
from showme.schema.game import GameSpec
from showme.service.dialog.actions import verbal_candidates
from showme.service.dialog.nl import Sentence, robot_says
from showme.service.kinds import registry
from showme.service.kinds.base import Group
from showme.service.kinds.win_property import WinPropertyKind
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.geometry import Pattern, Placement, pattern_from, translate
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Rule
from showme.service.knowledge.variations import Denotation, any_other, boards_of, realized

ROOT = Path(__file__).resolve().parents[2]
KIND_NAMES = {
    cls.__name__
    for cls in typing.get_args(typing.get_args(functions.Function)[0])
    if isinstance(cls, type)
}


def _dispatches(path: Path) -> list[str]:
    """Where a file tells function kinds apart: `isinstance(f, Translate)`, or
    `f.kind == "Translate"` (the registry's `KINDS[f.kind]` is the one lookup)."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "isinstance":
            named = {n.id for n in ast.walk(node.args[1]) if isinstance(n, ast.Name)}
            if named & KIND_NAMES:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}")
        if isinstance(node, ast.Compare):
            strings = {c.value for c in ast.walk(node) if isinstance(c, ast.Constant)}
            if strings & KIND_NAMES:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    return found


def test_no_function_kind_is_told_apart_outside_its_module() -> None:
    files = [
        p
        for folder in ("service", "clients", "schema")
        for p in sorted((ROOT / folder).rglob("*.py"))
        if "kinds" not in p.relative_to(ROOT).parts
    ]
    assert len(files) > 50
    found = [where for path in files for where in _dispatches(path)]
    assert not found, found


def test_every_function_of_the_schema_has_its_kind_and_no_other() -> None:
    assert set(registry.KINDS) == KIND_NAMES
    for name, kind in registry.KINDS.items():
        assert kind.name == name


def _moved_right(spec: GameSpec, base: Pattern) -> list[list[Placement]]:
    moved = translate(base, (0, 1), spec.rows, spec.cols)
    return [sorted(moved.pieces)] if moved is not None else []


class _Novelty(WinPropertyKind):
    """A test double: the property kind with one more question, "does it have to be
    new?", with its own boards and words, registered in the table like any kind."""

    def verbal(self, state: LearnerState, rule: Rule, shifts: Sequence[Function]) -> list[Group]:
        novel: tuple[Function, ...] = (WinProperty(feature="novel"),)
        return [*super().verbal(state, rule, shifts), (self.rank, novel)]

    def own_denotation(
        self, f: WinProperty, spec: GameSpec, base: Pattern, free: frozenset[str]
    ) -> Denotation:
        if f.feature != "novel":
            return super().own_denotation(f, spec, base, free)
        return tuple(boards_of(spec, _moved_right(spec, base))), "all"

    def own_shows(
        self,
        f: WinProperty,
        spec: GameSpec,
        base: Pattern,
        free: frozenset[str],
        shown: Board | None,
    ) -> bool:
        if f.feature != "novel":
            return super().own_shows(f, spec, base, free, shown)
        return any_other(realized(spec, _moved_right(spec, base)), shown)

    def sentence(self, spec: GameSpec, f: WinProperty, mine: str, alone: bool) -> Sentence:
        if f.feature != "novel":
            return super().sentence(spec, f, mine, alone)
        return Sentence(f"Do {mine} win only when new?", "Yes.", "No.", yes_means_win=True)


def test_a_kind_registered_in_the_table_is_asked_denoted_and_said(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    row = pattern_from([(0, "Y"), (1, "Y"), (2, "Y"), (3, "Y")])
    state = LearnerState(game="connect4", rules=(Rule(id=1, player=1, base=row),))
    novel = RequestInfo(player=1, rule=1, functions=(WinProperty(feature="novel"),))
    assert novel not in [c.act for c in verbal_candidates(state)]
    monkeypatch.setitem(registry.KINDS, "WinProperty", _Novelty())
    assert novel in [c.act for c in verbal_candidates(state)]
    boards, claim = denote(state, novel)
    assert len(boards) == 1 and claim == "all"
    assert robot_says(state.spec, novel, count=4) == "Do my four discs win only when new?"
