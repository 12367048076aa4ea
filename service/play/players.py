"""Players the match asks for a move: the searching robot (or reference), and a random one.

A player sees only a `Position` and its own knowledge; who won is for the referee, which
lives with the true rules (`clients/referee/referee.py`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from showme.service.play.position import Move, MoveRules, Position
from showme.service.play.predicate import WinPredicate
from showme.service.play.search import Chooser, Search


class Player(Protocol):
    name: str

    def move(self, pos: Position, chooser: Chooser) -> Move: ...


@dataclass
class SearchPlayer:
    """Plays by alpha-beta over the move rules with its own win predicate."""

    name: str
    search: Search

    @classmethod
    def of(cls, name: str, rules: MoveRules, predicate: WinPredicate, depth: int) -> SearchPlayer:
        return cls(name=name, search=Search(rules, predicate, depth))

    @property
    def predicate(self) -> WinPredicate:
        return self.search.predicate

    def move(self, pos: Position, chooser: Chooser) -> Move:
        return self.search.choose(pos, chooser)


@dataclass
class RandomPlayer:
    """Any legal move, uniformly: the weakest opponent, that still wins against a robot who
    never blocks."""

    name: str
    rules: MoveRules

    def move(self, pos: Position, chooser: Chooser) -> Move:
        moves = self.rules.moves(pos)
        return moves[chooser.below(len(moves))]
