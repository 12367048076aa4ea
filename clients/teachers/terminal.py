"""The terminal teacher: a person answers dialogd's questions at a keyboard.

Each question shows its boards in colour (`more` shows those past the third), its words,
the two answers as the words mean them, and its formal form; the picture of a visual
question is saved and its path printed. Answers: `yes`, `no`; asked for a new win, the
teacher sets pieces up (`Y 3`: a yellow disc into column 3; in games without gravity
`X 4`: an X on cell 4), then `done` and the cells that win, or `none`; a mark that leaves
some of the winner's pieces out or has a gap is shown back and asked about. `help`
explains, `quit` pauses the session and prints the command that resumes it. Nothing
times out.
"""

from __future__ import annotations

import base64
import tempfile
from pathlib import Path

from rich.console import Console

from showme.clients.presentation.display import board_text
from showme.clients.teachers.marked import MarkError, doubts, winner
from showme.schema.acts import (
    Affirm,
    Demonstration,
    Finish,
    Inform,
    Negate,
    RequestNewWinCondition,
    Start,
    TeacherAct,
    TeacherFinish,
    TeacherStart,
)
from showme.schema.board import Board, board_problems
from showme.schema.game import GameSpec, Player, game_spec
from showme.schema.wire import AskQuestion

HELP = """answers:
  yes | no            your answer to the robot's words (each question lists what they mean)
  more                every board and game of the question, when it has more than three
  <piece> <column>    (asked for a win) drop a disc, e.g. Y 3  (no gravity: <piece> <cell>)
  undo                take the last disc back
  done <cells>        the board is set up; <cells> are the winning cells, e.g. done 1 2 3 4
  none                there is no other way to win
  help                this text
  quit                pause the session; resume it later with
                        {resume}"""

YES = {"yes", "y", "affirm", "true"}
NO = {"no", "n", "negate", "false"}


def demonstration_help(spec: GameSpec) -> str:
    """One sentence that says whose win to set up and how, in this game's own pieces."""

    def pieces(player: Player) -> list[str]:
        return [code for code, _ in spec.supply if spec.owner_of(code) == player.owns]

    first, second = spec.players[0], spec.players[-1]
    piece = pieces(first)[0]
    whose = (
        f"a win for {first.name} (pieces {', '.join(pieces(first)[:3])}; or for "
        f"{second.name}, pieces {', '.join(pieces(second)[:3])})"
        if first.owns
        else "a win"
    )
    where = f"{piece} 3: into column 3" if spec.gravity else f"{piece} 4: on cell 4"
    example = " ".join(str(c) for c in range(min(3, spec.cols)))
    return (
        f"Set up {whose}: place pieces ({where}), `undo` takes one back, then type `done` "
        f"and the winning cells (cell = row * {spec.cols} + column, e.g. `done {example}`); "
        "`none` if there is no other way to win."
    )


class Quit(Exception):
    """The teacher wants to stop for now."""


class TerminalTeacher:
    kind = "terminal"

    def __init__(self, game: str, images: str | None = None, resume: str | None = None) -> None:
        self.spec = game_spec(game)
        self.help = HELP.format(resume=resume or "showme teacher --session ID")
        self.console = Console(highlight=False)
        self.images = Path(images or tempfile.mkdtemp(prefix="showme-images-"))

    def notice(self, text: str) -> None:
        self.console.print(f"[dim]·· {text}[/dim]")

    def _read(self, prompt: str) -> str:
        while True:
            try:
                line = input(prompt).strip()
            except EOFError as error:
                raise Quit from error
            if line.lower() == "help":
                self.console.print(self.help, markup=False, soft_wrap=True)
            elif line.lower() in ("quit", "exit", "pause"):
                raise Quit
            elif line:
                return line

    def answer(self, ask: AskQuestion) -> TeacherAct | None:
        self._show(ask)
        try:
            act = ask.question.act
            if isinstance(act, Start):
                self._read("(press a key and Enter to begin) > ")
                return TeacherStart()
            if isinstance(act, Finish):
                return TeacherFinish()
            if isinstance(act, RequestNewWinCondition):
                return self._demonstrate()
            return self._yes_no(ask, getattr(act, "win_value", None) is not None)
        except Quit:
            self.console.print("[yellow]pausing the session[/yellow]")
            return None

    def _show(self, ask: AskQuestion) -> None:
        self.console.rule(f"turn {ask.turn}")
        self.console.print(f"[green]Robot:[/green] {ask.nl}")
        self.console.print(f"[dim]{ask.formal}  (formal claim: {ask.question.claim})[/dim]")
        self._boards(ask, 3)
        orders = ask.question.sequences
        if orders:
            self.console.print(
                f"[dim]{len(orders)} games in all; the claim also says each reaches the win "
                "at its last move and no win before[/dim]"
            )
        if ask.image_png_b64:
            self.images.mkdir(parents=True, exist_ok=True)
            path = self.images / f"{ask.correlation_id}.png"
            path.write_bytes(base64.b64decode(ask.image_png_b64))
            self.console.print(f"image ({ask.image_source}): {path}")

    def _boards(self, ask: AskQuestion, most: int | None) -> None:
        """The question's boards and games (a question about order), `most` of each."""
        boards, orders = ask.question.boards, ask.question.sequences
        for board in boards[:most]:
            self.console.print(board_text(self.spec, board, self._pattern(ask, board)))
        for moves in orders[:most]:  # a question about order: games, move by move
            self.console.print("game: " + " ".join(f"{cell}:{code}" for cell, code in moves))
        hidden = max(len(boards), len(orders)) - (most or 0)
        if most is not None and hidden > 0:
            self.console.print(f"[dim](and {hidden} more: type more to see them all)[/dim]")

    def _pattern(self, ask: AskQuestion, board: Board) -> tuple[int, ...]:
        """The cells a question's board is about, underlined: the asking player's pieces
        (the other player's, added to spoil the win, stay plain); every piece where pieces
        are shared."""
        owns = self.spec.player(getattr(ask.question.act, "player", 1)).owns
        return tuple(
            cell
            for cell, piece in board.tops().items()
            if owns is None or self.spec.owner_of(piece) == owns
        )

    def _yes_no(self, ask: AskQuestion, affirm_form: bool) -> TeacherAct:
        """A yes or a no to the robot's words: each choice says what it means and whether it
        affirms the claim, so "no" to "does the order matter?" says that any order wins."""
        choices = {choice.word: choice for choice in ask.answers}
        for choice in ask.answers:
            self.console.print(f"  [bold]{choice.word:<3}[/bold]  {choice.says}")
        while True:
            word = self._read("yes/no > ").lower()
            if word == "more":
                self._boards(ask, None)
                continue
            picked = "yes" if word in YES else "no" if word in NO else None
            if picked in choices:
                affirms = choices[picked].affirms
                if affirm_form:
                    return Affirm() if affirms else Negate()
                return Inform(value=affirms)
            self.console.print("please answer yes or no (help: all answers)")

    def _demonstrate(self) -> TeacherAct:
        board = Board.empty(self.spec)
        placed: list[Board] = []
        self.console.print(demonstration_help(self.spec))
        while True:
            words = self._read("demo > ").split()
            head = words[0].lower()
            if head == "none":
                return Negate()
            if head == "undo" and placed:
                board = placed.pop()
            elif head == "done":
                demo = self._finished(board, words[1:])
                if demo is not None:
                    return Inform(demonstration=demo)
            elif len(words) == 2 and words[1].isdigit():
                try:
                    placed.append(board)
                    board = self._drop(board, words[0].upper(), int(words[1]))
                except ValueError as error:
                    board = placed.pop()
                    self.console.print(f"[red]{error}[/red]")
            else:
                self.console.print("not understood (help: all answers)")
                continue
            self.console.print(board_text(self.spec, board))

    def _drop(self, board: Board, piece: str, where: int) -> Board:
        spec = self.spec
        if self.spec.supply_of(piece) == 0:
            raise ValueError(f"{piece} is no {spec.title} piece")
        if not spec.gravity:
            if not 0 <= where < spec.cells:
                raise ValueError(f"there is no cell {where}")
            return board.place(where, piece)
        if not 0 <= where < spec.cols:
            raise ValueError(f"there is no column {where}")
        for row in range(spec.rows):
            if not board.cells[row * spec.cols + where]:
                return board.place(row * spec.cols + where, piece)
        raise ValueError(f"column {where} is full")

    def _finished(self, board: Board, cells: list[str]) -> Demonstration | None:
        """The demonstration as marked, once it is a legal board and a mark of one
        player's pieces; a mark a person may not have meant is shown and asked about."""
        if not cells:
            cells = self._read("which cells win? (e.g. 1 2 3 4) > ").split()
        if not all(c.isdigit() for c in cells):
            self.console.print("[red]cells are numbers: row * columns + column[/red]")
            return None
        problems = board_problems(self.spec, board)
        pattern = tuple(sorted({int(c) for c in cells}))
        try:
            if problems:
                raise MarkError("; ".join(problems))
            player = winner(self.spec, board, pattern)
        except MarkError as error:
            self.console.print(f"[red]{error}[/red]")
            return None
        concerns = doubts(self.spec, board, pattern, player)
        if concerns:
            self.console.print(board_text(self.spec, board, highlight=pattern))
            marked = " ".join(str(c) for c in pattern)
            self.console.print(
                f"You marked cells {marked} (underlined) as a win for "
                f"{self.spec.player(player).name}, but {'; and '.join(concerns)}."
            )
            if self._read("Is that the win you mean? (yes / no) > ").lower() not in YES:
                self.console.print("go on setting up, or type `done` with the cells again")
                return None
        return Demonstration(board=board, pattern=pattern, player=player)
