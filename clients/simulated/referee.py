"""Robot against opponent, refereed by the true rules.

The referee keeps the board as the teacher sees it (a `schema` Board), checks every move
with `legality` (code independent of the players) and decides the game with the true
rules: the mover wins when a true pattern of theirs shows; no legal move left is a draw;
an illegal move loses the game for whoever made it. The players only ever see their own
`Position` and their own predicates.

When the robot's own predicate says it has just won, it claims the win, and the referee
confirms or denies it; a true win of the opponent that the robot's predicate does not see
is noted too. These are what learning from play starts from.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Literal

from showme.clients.simulated.legality import can_move, give_problem, move_problem
from showme.clients.simulated.rules import is_win
from showme.schema.board import Board
from showme.schema.game import GameSpec
from showme.service.knowledge.draws import SeededDraws
from showme.service.play.players import Player
from showme.service.play.position import NO_PIECE, Move, MoveRules
from showme.service.play.predicate import WinPredicate

Result = Literal["robot", "opponent", "draw"]


@dataclass
class GameRecord:
    robot_first: bool
    moves: list[Any] = field(default_factory=list)
    result: Result = "draw"
    robot_move_ms: list[float] = field(default_factory=list)
    #: Who made an illegal move, which ended the game against them (None: nobody did).
    illegal: Literal["robot", "opponent"] | None = None
    #: The robot's claims of a win, each with whether the true rules agree.
    claims: list[bool] = field(default_factory=list)
    #: The opponent truly won and the robot's predicate did not see it.
    unseen_loss: bool = False

    def as_json(self) -> dict[str, Any]:
        return {"robot_first": self.robot_first, "moves": self.moves, "result": self.result}


def _piece(rules: MoveRules, index: int) -> str | None:
    return None if index == NO_PIECE else rules.pieces[index]


def _problem(
    spec: GameSpec, rules: MoveRules, board: Board, player: int, move: Move, given: str | None
) -> str | None:
    """Why the move may not be played on the referee's board (None: it may)."""
    cell, piece, give = move
    if cell == NO_PIECE:
        if board.piece_count() or given is not None:
            return "a piece must be placed"
        return give_problem(spec, board, _piece(rules, give))
    code = _piece(rules, piece)
    if code is None:
        return "no piece placed"
    problem = move_problem(spec, board, player, cell, code, given)
    if problem:
        return problem
    return give_problem(spec, board.place(cell, code), _piece(rules, give))


def _goes_on(spec: GameSpec, board: Board, player: int, given: str | None) -> bool:
    """Quarto opens by handing a piece over; otherwise the mover needs a legal placement."""
    if spec.owner_feature is None and given is None and not board.piece_count():
        return True
    return can_move(spec, board, player, given)


def play_game(
    spec: GameSpec,
    robot: Player,
    opponent: Player,
    *,
    robot_first: bool,
    robot_predicate: WinPredicate | None,
    seed: int,
    index: int,
) -> GameRecord:
    """One game to its end; choices are seeded by `seed` and the game's `index`."""
    rules = MoveRules(spec)
    record = GameRecord(robot_first=robot_first)
    first, second = rules.player_ids
    robot_id = first if robot_first else second
    choosers = {
        robot_id: SeededDraws("play", "robot", seed, index),
        rules.other(robot_id): SeededDraws("play", "opponent", seed, index),
    }
    pos, board, given = rules.initial(), Board.empty(spec), None
    while _goes_on(spec, board, pos.to_move, given):
        mover = pos.to_move
        player = robot if mover == robot_id else opponent
        started = time.perf_counter()
        move = player.move(pos, choosers[mover])
        if mover == robot_id:
            record.robot_move_ms.append((time.perf_counter() - started) * 1e3)
        record.moves.append(rules.label(move))
        if _problem(spec, rules, board, mover, move, given) is not None:
            record.illegal = "robot" if mover == robot_id else "opponent"
            record.result = "opponent" if mover == robot_id else "robot"
            return record
        cell, piece, give = move
        if cell != NO_PIECE:
            board = board.place(cell, rules.pieces[piece])
        given = _piece(rules, give)
        pos = rules.play(pos, move)
        truly = is_win(spec, board, mover)
        if robot_predicate is not None:
            seen = robot_predicate.winner_after(pos, mover, cell)
            if mover == robot_id and seen == robot_id:
                record.claims.append(truly)
            if truly and mover != robot_id and seen != mover:
                record.unseen_loss = True
        if truly:
            record.result = "robot" if mover == robot_id else "opponent"
            return record
    record.result = "draw"
    return record
