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
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

from showme.clients.simulated.legality import can_move, give_problem, move_problem
from showme.clients.simulated.rules import is_win, winning_lines
from showme.schema.board import Board
from showme.schema.events import Lesson
from showme.schema.game import GameSpec
from showme.schema.notation import format_board
from showme.service.play.decide import move_chooser
from showme.service.play.players import Player
from showme.service.play.position import NO_PIECE, Move, MoveRules, Position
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
    #: Whether the robot's predicate saw the opponent's last move as a win.
    seen_loss: bool = False
    reason: str = ""
    #: What the game taught: the first denied claim, or the opponent's unseen win.
    lesson: Lesson | None = None

    @property
    def unseen_loss(self) -> bool:
        return self.lesson is not None and self.lesson.kind == "unseen_loss"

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


@dataclass(frozen=True)
class Played:
    """One move the referee took: what a recorder commits as `MovePlayed`."""

    ply: int
    player: int
    by: Literal["robot", "opponent"]
    move: Move
    claim: bool | None
    #: The cell the mover chose, when the camera saw the piece land elsewhere.
    aimed: int | None = None


@dataclass
class _Table:
    """The referee's side of a game in progress: its board and the players' position."""

    spec: GameSpec
    rules: MoveRules
    pos: Position
    board: Board
    given: str | None = None

    def apply(self, move: Move) -> None:
        cell, piece, give = move
        if cell != NO_PIECE:
            self.board = self.board.place(cell, self.rules.pieces[piece])
        self.given = _piece(self.rules, give)
        self.pos = self.rules.play(self.pos, move)


def _lesson(
    table: _Table, kind: Literal["denied_claim", "unseen_loss"], cells: tuple[int, ...], player: int
) -> Lesson:
    board = format_board(table.spec, table.board)
    return Lesson(kind=kind, cells=cells, player=player, board=board)


class BoardSide(Protocol):
    """A real board the moves are made on (robotd's): the move that counts is the one
    `carry_out` returns, what was seen there."""

    def setup(self, moves: Sequence[Move]) -> None: ...

    def carry_out(self, by: str, move: Move) -> Move: ...


def play_game(
    spec: GameSpec,
    robot: Player,
    opponent: Player,
    *,
    robot_first: bool,
    robot_predicate: WinPredicate | None,
    seed: int,
    index: int,
    start: Sequence[Move] = (),
    on_move: Callable[[Played], None] | None = None,
    board_side: BoardSide | None = None,
) -> GameRecord:
    """One game to its end. `start` are moves already played (a game taken up after a
    crash): they are applied, not asked again. Each choice is seeded by `seed`, the game's
    `index` and the ply, so a game taken up goes on exactly as it would have."""
    rules = MoveRules(spec)
    record = GameRecord(robot_first=robot_first)
    robot_id = rules.player_ids[0] if robot_first else rules.player_ids[1]
    table = _Table(spec, rules, rules.initial(), Board.empty(spec))
    for move in start:
        record.moves.append(rules.label(move))
        table.apply(move)
    if board_side is not None:
        board_side.setup(start)
    if start and is_win(spec, table.board, rules.other(table.pos.to_move)):
        record.result = "robot" if rules.other(table.pos.to_move) == robot_id else "opponent"
        return record
    while _goes_on(spec, table.board, table.pos.to_move, table.given):
        mover, pos = table.pos.to_move, table.pos
        by: Literal["robot", "opponent"] = "robot" if mover == robot_id else "opponent"
        chooser = move_chooser(by, seed, index, pos.ply)
        started = time.perf_counter()
        move = (robot if by == "robot" else opponent).move(pos, chooser)
        if by == "robot":
            record.robot_move_ms.append((time.perf_counter() - started) * 1e3)
        aimed = move
        if board_side is not None:
            move = board_side.carry_out(by, move)
        record.moves.append(rules.label(move))
        if _problem(spec, rules, table.board, mover, move, table.given) is not None:
            record.illegal = by
            record.result = "opponent" if by == "robot" else "robot"
            record.reason = f"illegal move by the {by}"
            return record
        table.apply(move)
        truly = is_win(spec, table.board, mover)
        claim = _judge(table, record, robot_predicate, by, mover, move[0], truly)
        if on_move:
            on_move(Played(pos.ply, mover, by, move, claim, None if move == aimed else aimed[0]))
        if truly:
            record.result = by
            record.reason = f"the {by} made a line"
            if by == "opponent" and record.lesson is None and not record.seen_loss:
                line = winning_lines(spec, table.board, mover)[0]
                record.lesson = _lesson(table, "unseen_loss", line, mover)
            return record
    record.result = "draw"
    record.reason = "no move left"
    return record


def _judge(
    table: _Table,
    record: GameRecord,
    predicate: WinPredicate | None,
    by: str,
    mover: int,
    cell: int,
    truly: bool,
) -> bool | None:
    """The robot's claim, if its predicate says it just won, as the teacher judged it; and
    whether the robot saw the opponent's win. Returns the claim (None: no claim)."""
    if predicate is None:
        return None
    cells = predicate.completed_cells(table.pos, mover, cell)
    if by == "opponent":
        record.seen_loss = cells is not None
        return None
    if cells is None:
        return None
    record.claims.append(truly)
    if not truly and record.lesson is None:
        record.lesson = _lesson(table, "denied_claim", cells, mover)
    return truly
