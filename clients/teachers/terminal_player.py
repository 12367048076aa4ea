"""A person plays against the robot at this terminal (`showme play --opponent terminal`).

The board is shown after every move, row 0 at the bottom; the person types a column
(Connect Four) or a cell (tic-tac-toe: row * 3 + col), with ` won` after it when the move
wins. When the robot says a move won (its own or the person's: then it names the cells
of the line it sees), or does not see the person's win (then the person names the cells),
it asks, and the person answers yes or no.
A move that is not legal is named in one line and asked again; `quit` stops: the game
stays unfinished in the learner's stream, and the same command takes it up at its last
move. Nothing times out.
"""

from __future__ import annotations

from rich.console import Console

from showme.clients.presentation.display import board_text
from showme.schema.board import Board
from showme.schema.wire import GameView, PlayMove
from showme.service.play.decide import board_of, move_of
from showme.service.play.position import NO_PIECE, MoveRules, Position

YES = {"yes", "y"}
NO = {"no", "n"}


def typed_as_one_number(rules: MoveRules) -> bool:
    """Whether a move is typed as one number (a column under gravity, else a cell): when
    each player has one kind of piece, so no piece is chosen or handed over. Decided by
    the spec, not the game's name, so a game file plays too."""
    return len(rules.pieces) == 2 and not rules.shared


class TerminalPlayer:
    name = "terminal"

    def __init__(self, rules: MoveRules, console: Console | None = None) -> None:
        self.rules = rules
        self.console = console or Console(highlight=False)

    def board(self, pos: Position) -> Board:
        return board_of(self.rules, pos)

    def position(self, view: GameView) -> Position:
        pos = self.rules.initial()
        for played in view.moves:
            pos = self.rules.play(pos, move_of(self.rules, played))
        return pos

    def show(self, pos: Position, note: str = "") -> None:
        if note:
            self.console.print(note)
        self.console.print(board_text(self.rules.spec, self.board(pos)))

    def notice(self, text: str) -> None:
        self.console.print(text)

    def _read(self, prompt: str) -> str | None:
        try:
            text = input(prompt).strip().lower()
        except EOFError:
            return None
        return None if text == "quit" else text

    def verdict(self, view: GameView) -> bool | None:
        pos = self.position(view)
        if view.pending is not None:
            pos = self.rules.play(pos, move_of(self.rules, view.pending))
        who = "the robot's" if view.pending and view.pending.by == "robot" else "your"
        self.show(pos, f"after {who} move {view.ply + 1}:")
        self.console.print(f"Robot: {view.question}")
        while True:
            text = self._read("yes/no (or quit)> ")
            if text is None:
                return None
            if text in YES or text in NO:
                return text in YES
            self.console.print("please answer yes or no")

    def move(self, view: GameView) -> PlayMove | None:
        spec, rules = self.rules.spec, self.rules
        pos = self.position(view)
        what = f"a column 0-{spec.cols - 1}" if spec.gravity else f"a cell 0-{spec.cells - 1}"
        moves = {rules.label(m): m for m in rules.moves(pos)}
        self.show(pos, f"move {pos.ply + 1}: your turn ({spec.player(pos.to_move).name})")
        while True:
            text = self._read(f"your move ({what}, add ' won' if it wins, or quit)> ")
            if text is None:
                return None
            words = text.split()
            won = words[1:] == ["won"]
            if not words or not words[0].isdigit() or (len(words) > 1 and not won):
                self.console.print(f"not a move: {text!r} (type {what})")
                continue
            choice = moves.get(int(words[0]))
            if choice is None:
                self.console.print(f"{words[0]} is not a legal move now (type {what})")
                continue
            cell, piece, give = choice
            return PlayMove(
                learner=view.learner,
                ply=view.ply,
                cell=cell,
                piece=None if piece == NO_PIECE else rules.pieces[piece],
                give=None if give == NO_PIECE else rules.pieces[give],
                won=won,
            )

    def cells(self, reason: str) -> tuple[int, ...] | None:
        """The cells of the line the person says they won with: asked only when the robot
        sees no line there (`reason`); where it sees one, it asks to confirm its cells."""
        self.console.print(reason)
        line = self._read("which cells make your line? (row * columns + column)> ")
        return None if line is None else tuple(int(c) for c in line.split() if c.isdigit())
