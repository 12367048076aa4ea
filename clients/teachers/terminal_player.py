"""A person plays against the robot at this terminal (`showme play --opponent terminal`).

The board is shown after every move, row 0 at the bottom; the person types a column
(Connect Four) or a cell (tic-tac-toe: row * 3 + col). A move that is not legal is named
in one line and asked again; `quit` stops: the game stays unfinished in the learner's
stream, and the same command takes it up at its last move. Nothing times out.
"""

from __future__ import annotations

from rich.console import Console

from showme.clients.presentation.display import board_text
from showme.schema.board import Board
from showme.service.play.position import Move, MoveRules, Position
from showme.service.play.search import Chooser

GAMES = ("connect4", "tictactoe")


class GameLeft(Exception):
    """The person typed `quit`: the game waits in the stream for them to come back."""


class TerminalPlayer:
    name = "terminal"

    def __init__(self, rules: MoveRules, console: Console | None = None) -> None:
        self.rules = rules
        self.console = console or Console(highlight=False)

    def board(self, pos: Position) -> Board:
        spec = self.rules.spec
        cells = tuple(tuple(self.rules.pieces[p] for p in s) for s in pos.stacks)
        return Board(rows=spec.rows, cols=spec.cols, cells=cells)

    def show(self, pos: Position, note: str = "") -> None:
        if note:
            self.console.print(note)
        self.console.print(board_text(self.rules.spec, self.board(pos)))

    def move(self, pos: Position, chooser: Chooser) -> Move:
        spec = self.rules.spec
        gravity = spec.gravity
        what = f"a column 0-{spec.cols - 1}" if gravity else f"a cell 0-{spec.cells - 1}"
        moves = {self.rules.label(m): m for m in self.rules.moves(pos)}
        self.show(pos, f"move {pos.ply + 1}: your turn ({spec.player(pos.to_move).name})")
        while True:
            text = input(f"your move ({what}, or quit)> ").strip().lower()
            if text == "quit":
                raise GameLeft()
            if not text.isdigit():
                self.console.print(f"not a move: {text!r} (type {what})")
                continue
            choice = moves.get(int(text))
            if choice is None:
                self.console.print(f"{text} is not a legal move now (type {what})")
                continue
            return choice
