"""A teacher who reads only the screen: the real `showme teach --teacher terminal` under a
pseudo-terminal, its output rendered by a terminal emulator (pyte), answered from what a
person sees there.

It knows the game as a person does, from the true rules (`clients/simulated/rules.py`,
the game file's `rules` table), and nothing of the robot's side: not the claim, not the
act, not which answer affirms what. Each question is read by its words through this
file's own table (`READINGS`, regular expressions written apart from the robot's
templates), which says what fact of the game the question asks about the boards drawn
under it; the fact is judged on the boards as the screen draws them (read back cell by
cell, colour included), and the answer typed is the word that states it. Asked for a new
way to win, it sets up a true win it has not yet seen the robot accept, move by move, as
a person at the keyboard would, and says `none` when it has seen every one.

Run it on every shipped game: `python tests/e2e/screen_teacher.py` (`--help`).
"""

from __future__ import annotations

import argparse
import json
import random
import re
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pexpect
import pyte

from showme.clients.simulated.positions import position_of_play
from showme.clients.simulated.rules import (
    is_win,
    positive_cells,
    sequence_holds,
    true_patterns,
    winning_lines,
)
from showme.schema.board import Board
from showme.schema.game import WILDCARD, GameSpec, builtin_games, game_spec

WIDTH, HEIGHT = 200, 60
SHOWME = [sys.executable, "-m", "showme.clients.cli"]
PROMPTS = [
    r"\(press a key and Enter to begin\) > ",
    r"yes/no > ",
    r"demo > ",
    r"which cells win\? \(e\.g\. [^)]*\) > ",
    r"Is that the win you mean\? \(yes / no\) > ",
    pexpect.EOF,
]
START, YES_NO, DEMO, CELLS, CONFIRM, END = range(6)

#: Colours a person tells pieces apart by, as the terminal draws them: (pyte colour) ->
#: the colour's word in the game file (`[[features]] words`).
COLOUR_WORDS = {
    "yellow": "yellow",
    "brown": "yellow",  # ANSI 33, which pyte names brown
    "red": "red",
    "blue": "blue",
    "ff8700": "orange",  # rich's dark_orange, xterm 208
}
#: Gobblet's sizes as drawn (S, M, L) -> the words of its size feature.
SIZE_WORDS = {"S": "small", "M": "medium", "L": "large"}


# --- what is on the screen -------------------------------------------------------------


@dataclass(frozen=True)
class Token:
    """A run of non-blank characters on one line of the screen, with its colour."""

    text: str
    colour: str


def rendered(chunk: str) -> list[list[Token]]:
    """The chunk as a terminal shows it: one list of tokens per line."""
    lines = chunk.count("\n") + 2
    screen = pyte.Screen(WIDTH, max(lines, HEIGHT))
    stream = pyte.Stream(screen)
    stream.feed(chunk.replace("\r\n", "\n").replace("\n", "\r\n"))
    out: list[list[Token]] = []
    for y in range(screen.lines):
        row = screen.buffer[y]
        tokens: list[Token] = []
        text, colour = "", "default"
        for x in range(screen.columns):
            char = row[x]
            if char.data.strip():
                if not text:
                    colour = char.fg
                text += char.data
            elif text:
                tokens.append(Token(text, colour))
                text = ""
        if text:
            tokens.append(Token(text, colour))
        out.append(tokens)
    return out


def plain(lines: list[list[Token]]) -> str:
    return "\n".join(" ".join(t.text for t in line) for line in lines)


def _piece(spec: GameSpec, token: Token) -> str | None:
    """The piece a person reads in one drawn cell, by the game's own words for it."""
    if token.text == "·":
        return None
    if spec.look == "quarto" or spec.look == "marks":
        return token.text
    colour = spec.feature("color")
    code = colour.values[colour.words.index(COLOUR_WORDS[token.colour])]
    if spec.look == "gobblet":
        size = spec.feature("size")
        return code + size.values[size.words.index(SIZE_WORDS[token.text])]
    return code


def boards_on(spec: GameSpec, lines: list[list[Token]]) -> list[Board]:
    """Every board drawn: rows numbered from the top one down to 0, then the column
    numbers; each row's cells read left to right."""
    found: list[Board] = []
    for i, line in enumerate(lines):
        if i + spec.rows >= len(lines) or not line or line[0].text != str(spec.rows - 1):
            continue
        block = lines[i : i + spec.rows]
        labels = [row[0].text for row in block]
        columns = [t.text for t in lines[i + spec.rows]]
        if labels != [str(r) for r in reversed(range(spec.rows))]:
            continue
        if columns != [str(c) for c in range(spec.cols)]:
            continue
        if any(len(row) != spec.cols + 1 for row in block):
            continue
        pieces = []
        for r, row in zip(reversed(range(spec.rows)), block, strict=True):
            for c, token in enumerate(row[1:]):
                piece = _piece(spec, token)
                if piece is not None:
                    pieces.append((r * spec.cols + c, piece))
        found.append(Board.from_pieces(spec, pieces))
    return found


def games_on(text: str) -> list[tuple[tuple[int, str], ...]]:
    """The games of a question about order, as listed: `game: 0:Y 1:Y ...`."""
    return [
        tuple((int(cell), code) for cell, code in re.findall(r"(\d+):(\S+)", line))
        for line in text.splitlines()
        if line.startswith("game:")
    ]


# --- what the words ask ----------------------------------------------------------------


@dataclass(frozen=True)
class Seen:
    """What a question puts in front of the teacher: its boards, its games, whose win."""

    spec: GameSpec
    player: int
    boards: list[Board]
    games: list[tuple[tuple[int, str], ...]]

    def all_win(self) -> bool:
        return bool(self.boards) and all(is_win(self.spec, b, self.player) for b in self.boards)

    def none_wins(self) -> bool:
        return not any(is_win(self.spec, b, self.player) for b in self.boards)

    def every_order_wins(self) -> bool:
        return bool(self.games) and all(
            sequence_holds(self.spec, moves, self.player) for moves in self.games
        )


#: The teacher's reading of each kind of question: (words, the fact that makes the answer
#: "yes"). Its own, from what the words say, not from the robot's templates.
READINGS: list[tuple[re.Pattern[str], Callable[[Seen], bool]]] = [
    # "Does it matter in which order ...": yes, when some order shown does not win
    (re.compile(r"matter in which order", re.I), lambda s: not s.every_order_wins()),
    # "Do I need every one of these ...": yes, when none of the boards with fewer wins
    # "Is it a win because of the number of ...?": read as the paper's teacher did (four
    # are needed), yes when none of the boards with fewer wins
    (re.compile(r"need every one of these|because of the number", re.I), Seen.none_wins),
    # "Do the gaps between my four discs matter for this win?": yes, when some board
    # with the discs spread out along their line, gaps elsewhere, is no win
    (re.compile(r"\bgaps? between .+ matter", re.I), lambda s: not s.all_win()),
    # "If I flip my four discs over, do I still win?" (alone or with a turn or a move):
    # yes, when every board, the discs as in a mirror, is a win
    (re.compile(r"\bflip .+ over\b.*\bstill (?:be )?(?:a |my )?win", re.I), Seen.all_win),
    # "Does the shape ... matter" / "Does the <feature> ... matter": yes, when some
    # board with that changed is no win
    (re.compile(r"\bmatter\b", re.I), lambda s: not s.all_win()),
    # "... do I still win?", "... I still win, right?", "... do my four discs still win?",
    # "Is this a win for ...?", "... would it still be a win?", "... still a win in any
    # row ...", "... count here as they did ...": yes, when every board shown is a win
    (re.compile(r"still (?:be )?(?:a |my )?win|is this a win|as they did", re.I), Seen.all_win),
]


def said(text: str) -> str:
    """The robot's sentence: from `Robot:` to the line of its formal act."""
    lines = text.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("Robot:"))
    words = []
    for line in lines[first:]:
        if re.match(r"\w+\(", line):
            break
        words.append(line)
    return " ".join(words)


def reading(sentence: str) -> Callable[[Seen], bool]:
    for words, fact in READINGS:
        if words.search(sentence):
            return fact
    raise AssertionError(f"the screen teacher cannot read {sentence!r}")


# --- the teacher -----------------------------------------------------------------------


@dataclass
class Outcome:
    game: str
    questions: int
    demonstrations: int
    full_knowledge: bool
    transcript: str = field(repr=False)
    #: Every yes/no question as the screen said it, with the word typed back.
    asked: list[tuple[str, str]] = field(default_factory=list, repr=False)


class ScreenTeacher:
    """Answers what is on the screen; `seen` holds every win the robot was told it has."""

    def __init__(self, spec: GameSpec, seed: int) -> None:
        self.spec = spec
        self.rng = random.Random(f"screen-teacher:{seed}")
        self.player = 1
        self.accepted: set[tuple[int, ...]] = set()
        self.questions = 0
        self.demonstrations = 0
        self.marked: tuple[int, ...] = ()
        self.asked: list[tuple[str, str]] = []

    def whose(self, text: str) -> None:
        """Whose win the terminal asks for: `Set up a win for yellow ...`."""
        self.player = self._named(text, self.player)

    def _named(self, text: str, otherwise: int) -> int:
        """The player a sentence names as the winner ("a win for yellow")."""
        for p in self.spec.players:
            if f"win for {p.name}" in text:
                return p.id
        return otherwise

    def answer(self, child: pexpect.spawn, screen: str) -> None:
        """A yes/no question: all its boards (typing `more` when some are hidden), the
        fact its words ask, the word that says it."""
        if "type more to see them all" in screen:
            child.sendline("more")
            child.expect(PROMPTS[YES_NO])
            screen += child.before or ""
        lines = rendered(screen)
        text = plain(lines)
        sentence = said(text)
        player = self._named(sentence, self.player)
        seen = Seen(self.spec, player, boards_on(self.spec, lines), games_on(text))
        yes = reading(sentence)(seen)
        if seen.all_win():
            for board in seen.boards:
                self.accepted.update(winning_lines(self.spec, board, player))
        self.questions += 1
        self.asked.append((sentence, "yes" if yes else "no"))
        child.sendline("yes" if yes else "no")

    def confirm(self, child: pexpect.spawn, screen: str) -> None:
        """The terminal shows the mark back when it may not be what was meant (the win's
        pieces beside others of the same player): yes when it is the cells marked."""
        shown = re.search(r"You marked cells ([\d ]+) \(underlined\)", plain(rendered(screen)))
        assert shown, screen
        cells = tuple(int(c) for c in shown.group(1).split())
        child.sendline("yes" if cells == self.marked else "no")

    def unseen(self) -> list[tuple[tuple[int, str], ...]]:
        """The true wins whose cells the robot was never shown or told to win."""
        return [
            t
            for t in true_patterns(self.spec, self.player)
            if tuple(sorted(positive_cells(t))) not in self.accepted
        ]

    def demonstrate(self, child: pexpect.spawn) -> None:
        """A true win the robot has not accepted, set up move by move; `none` if none."""
        self.questions += 1
        for pattern in self.rng.sample(self.unseen(), len(self.unseen())):
            board = self._board(pattern)
            if board is None:
                continue
            cells = tuple(sorted(positive_cells(pattern)))
            for move in self._moves(board):
                child.sendline(move)
                child.expect(PROMPTS[DEMO])
            child.sendline("done " + " ".join(str(c) for c in cells))
            self.marked = cells
            self.accepted.add(cells)
            self.demonstrations += 1
            return
        child.sendline("none")

    def _board(self, pattern: tuple[tuple[int, str], ...]) -> Board | None:
        """The win as the end of a legal game: pieces for the pattern, drawn so that they
        share no more than they must, with supports and the other player's pieces around
        (the simulated teacher's `position_of_play`)."""
        wanted = [(cell, code) for cell, code in pattern if not code.startswith("~")]
        needed = sum(v != WILDCARD for v in wanted[0][1])
        pieces = self._draw(wanted)
        for _ in range(20):
            if (
                len(pieces[0][1]) == 1
                or sum(len({p[i] for _, p in pieces}) == 1 for i in range(len(pieces[0][1])))
                <= needed
            ):
                break
            pieces = self._draw(wanted)
        for _ in range(5):
            board = position_of_play(self.spec, pieces, self.player, self.rng)
            if board is not None:
                return board
        return None

    def _draw(self, wanted: list[tuple[int, str]]) -> list[tuple[int, str]]:
        used: dict[str, int] = {}
        pieces = []
        for cell, code in wanted:
            fits = [
                c
                for c, supply in self.spec.supply
                if all(w in (WILDCARD, v) for w, v in zip(code, c, strict=True))
                and used.get(c, 0) < supply
            ]
            piece = self.rng.choice(fits)
            used[piece] = used.get(piece, 0) + 1
            pieces.append((cell, piece))
        return pieces

    def _moves(self, board: Board) -> Iterator[str]:
        """What to type to set `board` up: bottom row first (gravity), each stack from
        its bottom piece."""
        for cell in range(self.spec.cells):
            for piece in board.cells[cell]:
                where = cell % self.spec.cols if self.spec.gravity else cell
                yield f"{piece} {where}"


def teach(game: str, seed: int, workdir: Path, timeout: float = 120.0) -> Outcome:
    """One session of `showme teach --teacher terminal`, answered from the screen."""
    spec = game_spec(game)
    db = workdir / f"{game}-{seed}.db"
    argv = ["-m", "showme.clients.cli", "teach", "--teacher", "terminal", "--game", game,
            "--seed", str(seed), "--symbolic", "--db", f"sqlite:///{db}",
            "--learner", f"screen-{game}"]  # fmt: skip
    child = pexpect.spawn(
        sys.executable,
        argv,
        encoding="utf-8",
        timeout=timeout,
        dimensions=(HEIGHT, WIDTH),
        env={"TERM": "xterm-256color", "COLUMNS": str(WIDTH), "PATH": "/usr/bin:/bin"},
        maxread=1 << 20,
    )
    teacher = ScreenTeacher(spec, seed)
    transcript = []
    while True:
        index = child.expect(PROMPTS)
        screen = child.before or ""
        transcript.append(screen)
        if index == START:
            child.sendline("go")
        elif index == YES_NO:
            teacher.answer(child, screen)
        elif index == DEMO:
            teacher.whose(plain(rendered(screen)))
            teacher.demonstrate(child)
        elif index == CONFIRM:
            teacher.confirm(child, screen)
        elif index == CELLS:
            raise AssertionError(f"asked for the cells again:\n{plain(rendered(screen))}")
        else:
            break
    child.close()
    text = plain(rendered("".join(transcript[-1:])))
    assert child.exitstatus == 0, text
    return Outcome(
        game,
        teacher.questions,
        teacher.demonstrations,
        "full knowledge: yes" in " ".join(text.split()),
        text,
        teacher.asked,
    )


def simulated_questions(game: str, seed: int) -> tuple[int, bool]:
    """The simulated teacher's session on the same game and seed: questions, full
    knowledge (`showme teach --teacher sim`)."""
    argv = ["teach", "--in-process", "--teacher", "sim", "--game", game, "--seed", f"{seed}"]
    out = subprocess.run(
        [*SHOWME, *argv, "--json"],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    )
    result = json.loads(out.stdout)
    return questions_in(result), bool(result["knowledge"]["full_knowledge"])


def questions_in(result: dict[str, object]) -> int:
    """The turns that asked the teacher something: every turn but Start and Finish."""
    turns = result["turns"]
    assert isinstance(turns, list)
    return sum(t["agent"]["formal"] not in ("Start()", "Finish()") for t in turns)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("games", nargs="*", help="games to teach (default: every shipped one)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="one JSON object per game")
    args = parser.parse_args()
    import tempfile

    rows = []
    with tempfile.TemporaryDirectory(prefix="screen-teacher-") as work:
        for game in args.games or builtin_games():
            began = time.perf_counter()
            outcome = teach(game, args.seed, Path(work), timeout=1800)
            seconds = time.perf_counter() - began
            sim, sim_full = simulated_questions(game, args.seed)
            rows.append(
                dict(
                    game=game,
                    seed=args.seed,
                    screen_questions=outcome.questions,
                    screen_full_knowledge=outcome.full_knowledge,
                    sim_questions=sim,
                    sim_full_knowledge=sim_full,
                    seconds=round(seconds, 1),
                )
            )
            row = rows[-1]
            print(json.dumps(row) if args.json else "  ".join(f"{k} {v}" for k, v in row.items()))
    return 0 if all(r["screen_full_knowledge"] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
