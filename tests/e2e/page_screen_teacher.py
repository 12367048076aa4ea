"""A teacher who reads only the screen: the web page as Chromium renders it, and the game's
true rules as a person who knows the game knows them.

It reads what a person reads: the sentence, the answer buttons' labels, the line that says
whose win it is about, and the boards through their accessible descriptions (every piece
and its cell, as a screen reader says them); never the page's script state, the wire
message, the formal claim or `service/dialog/nl.py`. What each sentence asks is its own
table (`READINGS`), written from the words alone: a sentence it cannot read fails the
test with the sentence, so the table is never silently stale. It judges the boards the
words are about with the true rules (`is_win`), picks the answer whose label says what it
found, and demonstrates a win by clicking pieces and columns and by the keyboard (Enter on
each focused cell it marks), confirming when the page asks whether the marks are meant.

A way to win it has not yet shown nor confirmed (a board it said wins, of that shape) is
what it shows when asked for another; with none left it says there is no other way.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path
from typing import Any

from showme.clients.simulated.rules import is_win, positive_cells, true_patterns, winning_lines
from showme.schema.board import Board, board_problems
from showme.schema.game import WILDCARD, GameSpec, game_spec

STEP_MS = 60_000

# What "yes" says about the boards (and games) the words are about, by sentence.
ALL_WIN = "yes: every one of them is a win"
NONE_WINS = "yes: none of them is a win"
SOME_NOT = "yes: not every one of them is a win"
READINGS: tuple[tuple[re.Pattern[str], str], ...] = (
    (re.compile(r"^Is this a win for .+\?$"), ALL_WIN),
    (re.compile(r"^Do I need every one of these \w+ to win\?$"), NONE_WINS),
    (re.compile(r"^Does it matter in which order .+\?$"), SOME_NOT),
    (re.compile(r"^Does the .+ matter for this win\?$"), SOME_NOT),
    (re.compile(r"^Do the gaps between .+ matter for this win\?$"), SOME_NOT),
    (
        re.compile(r"^If I flip .+ over(, | and .+, )(do I still win|do my .+ still win)\?$"),
        ALL_WIN,
    ),
    (re.compile(r"^Do the .+ count here as they did in my first way to win.*\?$"), ALL_WIN),
    (
        re.compile(
            r"^If .+, (would it still be a win|is it still (a|my) win|do I still win"
            r"|do my .+ still win|does \w+ still win)\?$"
        ),
        ALL_WIN,
    ),
    (re.compile(r"^If .+, (I|\w+) still wins?, right\?$"), ALL_WIN),
    (re.compile(r"^Is it still a win in any row and any column\?$"), ALL_WIN),
    (re.compile(r"^Do my .+ still win in any row and any column.*\?$"), ALL_WIN),
)
ASKS_FOR_A_WIN = re.compile(
    r"show me (a|another) way to win\?$|is there another way to win\? If there is, could you "
    r"show me\?$"
)
PIECE_AT = re.compile(
    r"^(?P<what>.+?)(?: on top of \d+ more)? in row (?P<row>\d+) column (?P<col>\d+)(?P<rest>.*)$"
)
MOVE = re.compile(r"move (\d+)")
BOARDS = re.compile(r"The (\d+) boards these words are about")


def fits(wanted: str, code: str) -> bool:
    return all(w in (WILDCARD, v) for w, v in zip(wanted, code, strict=True))


def reading(sentence: str) -> str:
    for pattern, meaning in READINGS:
        if pattern.search(sentence):
            return meaning
    raise AssertionError(f"the screen teacher cannot read the sentence {sentence!r}")


def piece_words(spec: GameSpec) -> dict[str, str]:
    """A piece as the page names it ("yellow disc", "tall dark round solid piece")."""
    named = {}
    for code, _ in spec.supply:
        words = [f.words[f.values.index(v)] for f, v in zip(spec.features, code, strict=True)]
        named[" ".join([*words, spec.piece_word])] = code
    return named


def shape(cells: tuple[int, ...], cols: int) -> frozenset[tuple[int, int]]:
    """A line's shape wherever it stands: its cells' rows and columns from its corner."""
    rows = [c // cols for c in cells]
    columns = [c % cols for c in cells]
    return frozenset((r - min(rows), c - min(columns)) for r, c in zip(rows, columns, strict=True))


@dataclass
class Shown:
    """One question as the page shows it."""

    turn: str
    sentence: str
    buttons: list[str]
    player: int | None
    boards: list[Board]
    games: list[list[tuple[int, str]]]


@dataclass
class ScreenTeacher:
    page: Any
    game: str
    spec: GameSpec = field(init=False)
    names: dict[str, str] = field(init=False)
    taught: set[frozenset[tuple[int, int]]] = field(default_factory=set)
    answered: int = 0
    shots: Path | None = None
    log: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.spec = game_spec(self.game)
        self.names = piece_words(self.spec)

    # --- reading the screen --------------------------------------------------------

    def described(self, label: str) -> list[tuple[int, str, int | None]]:
        """(cell, piece code, move number) for each piece a board's description names."""
        _, _, listing = label.partition(": ")
        found = []
        for part in listing.rstrip(".").split("; "):
            if not part:
                continue
            match = PIECE_AT.match(part)
            assert match, f"a board description the screen teacher cannot read: {label!r}"
            row, col = int(match["row"]) - 1, int(match["col"]) - 1
            what = match["what"]
            assert what in self.names, f"an unknown piece {what!r} in {label!r}"
            move = MOVE.search(match["rest"])
            found.append(
                (row * self.spec.cols + col, self.names[what], int(move[1]) if move else None)
            )
        return found

    def board(self, label: str) -> Board:
        return Board.from_pieces(
            self.spec, [(cell, code) for cell, code, _ in self.described(label)]
        )

    def read(self) -> Shown:
        page = self.page
        card = page.locator("#question .question")
        about = " ".join(card.locator(".about").all_inner_texts())
        more = card.locator("details.more-boards > summary")
        if more.count():  # "Show the other N boards": opened, as a person would
            more.click()
        counted = BOARDS.search(about)
        wanted = int(counted[1]) if counted else card.locator(".board-item").count()
        page.wait_for_function(
            "(n) => document.querySelectorAll('#question .board-item svg').length === n",
            arg=wanted,
        )
        names = "(svgs) => svgs.map((svg) => svg.getAttribute('aria-label'))"
        labels = [str(n) for n in card.locator(".board-item svg").evaluate_all(names)]
        games = []
        for label in card.locator("figure.game svg").evaluate_all(names):
            moves = self.described(str(label))
            games.append([(cell, code) for cell, code, _ in sorted(moves, key=lambda m: m[2] or 0)])
        player = None
        for p in self.spec.players:
            if f"I play {p.name}." in about:
                player = p.id
        return Shown(
            turn=str(card.locator(".turn").text_content()),
            sentence=card.locator(".nl").inner_text().strip(),
            buttons=[b.inner_text().strip() for b in card.locator(".answers > button").all()],
            player=player,
            boards=[self.board(label) for label in labels],
            games=games,
        )

    def next_question(
        self, after: str | None, arrived: Callable[[], None] | None = None
    ) -> Shown | None:
        """The question on the page once it is not `after` (its turn line); None once the
        page says the session is finished. `arrived` looks at the page first, as it came
        (reading it opens the folded boards, and the focus goes with the click)."""
        try:
            self._wait(after)
        except Exception as error:
            refusal = self.page.locator("#question .refusal").all_inner_texts()
            if self.shots is not None:
                self.page.screenshot(path=str(self.shots), full_page=True)
            raise AssertionError(
                f"no next question after {after!r}: {refusal} {self.log}"
            ) from error
        if (self.page.text_content("#session-status") or "").startswith("finished"):
            return None
        if arrived is not None:
            arrived()
        return self.read()

    def _wait(self, after: str | None) -> None:
        self.page.wait_for_function(
            """(after) => {
                const turn = document.querySelector('#question .question .turn');
                const status = document.querySelector('#session-status').textContent;
                return (turn && turn.textContent !== after
                        && !document.querySelector('#question').classList.contains('busy'))
                    || status.startsWith('finished');
            }""",
            arg=after,
            timeout=STEP_MS,
        )

    # --- judging, by the true rules -----------------------------------------------

    def holds(self, moves: list[tuple[int, str]], player: int) -> bool:
        """A game reaches a win for `player` at its last move, and nobody's before."""
        board = Board.empty(self.spec)
        for step, (cell, code) in enumerate(moves):
            board = board.place(cell, code)
            last = step == len(moves) - 1
            if not last and any(is_win(self.spec, board, p.id) for p in self.spec.players):
                return False
        return bool(moves) and is_win(self.spec, board, player)

    def says_yes(self, shown: Shown) -> bool:
        player = shown.player or 1
        wins = [is_win(self.spec, b, player) for b in shown.boards]
        wins += [self.holds(g, player) for g in shown.games]
        meaning = reading(shown.sentence)
        if meaning == ALL_WIN:
            return all(wins)
        if meaning == NONE_WINS:
            return not any(wins)
        return not all(wins)

    def remember_wins(self, shown: Shown, player: int) -> None:
        for board in shown.boards:
            for line in winning_lines(self.spec, board, player):
                self.taught.add(shape(tuple(line), self.spec.cols))

    # --- answering on the page ------------------------------------------------------

    def answer(self, shown: Shown) -> None:
        page = self.page
        card = page.locator("#question .question")
        self.answered += 1
        if shown.buttons == ["Begin"] or shown.buttons == ["Finish"]:
            self.log.append(f"{shown.sentence} -> {shown.buttons[0]}")
            card.get_by_role("button", name=shown.buttons[0], exact=True).click()
            return
        if ASKS_FOR_A_WIN.search(shown.sentence):
            self.demonstrate(card)
            return
        yes = self.says_yes(shown)
        label = next(b for b in shown.buttons if b.startswith("Yes" if yes else "No"))
        self.log.append(f"{shown.sentence} -> {label}")
        meaning = reading(shown.sentence)
        if (meaning == ALL_WIN and yes) or (meaning == SOME_NOT and not yes):
            self.remember_wins(shown, shown.player or 1)
        card.get_by_role("button", name=label, exact=True).click()

    def next_win(self, player: int) -> tuple[dict[int, str], tuple[int, ...]] | None:
        """The first true way to win of a shape not yet taught, as a board a game can end
        on (pieces under a line are filled in), or None: the robot knows every way."""
        candidates = []
        for pattern in true_patterns(self.spec, player):
            cells = positive_cells(pattern)
            if shape(cells, self.spec.cols) in self.taught:
                continue
            wanted = dict((c, code) for c, code in pattern if c in cells)
            under = self.supports(cells)
            candidates.append((len(under), cells, under, wanted))
        for _, cells, under, wanted in sorted(candidates, key=lambda c: c[:2]):
            pieces = self.pieces_for(wanted)
            board = self.set_up(pieces, under, player) if pieces else None
            if board is not None:
                return board, cells
        return None

    def pieces_for(self, wanted: dict[int, str]) -> dict[int, str] | None:
        """A piece of the supply for each cell, as the true pattern allows ("*": any), that
        share no feature the pattern leaves free: a teacher shows what wins, no more."""
        cells = sorted(wanted)
        fixed = {i for code in wanted.values() for i, w in enumerate(code) if w != WILDCARD}
        supply = [code for code, count in self.spec.supply for _ in range(count)]
        choices = [[c for c in dict.fromkeys(supply) if fits(wanted[cell], c)] for cell in cells]
        for combo in product(*choices):
            if any(combo.count(c) > supply.count(c) for c in combo):
                continue
            shared = {i for i in range(len(combo[0])) if len({c[i] for c in combo}) == 1}
            if shared <= fixed | self.owner_index():
                return dict(zip(cells, combo, strict=True))
        return None

    def owner_index(self) -> set[int]:
        owner = self.spec.owner_feature
        return {self.spec.feature_index(owner)} if owner else set()

    def supports(self, cells: tuple[int, ...]) -> tuple[int, ...]:
        if not self.spec.gravity:
            return ()
        below = {c - self.spec.cols * k for c in cells for k in range(1, c // self.spec.cols + 1)}
        return tuple(sorted(below - set(cells)))

    def set_up(
        self, line: dict[int, str], under: tuple[int, ...], player: int
    ) -> dict[int, str] | None:
        """The line's pieces and the pieces under it, the others' first: a legal board on
        which the line is a win for `player` and nobody wins otherwise."""
        cells = tuple(sorted(line))
        mine = line[cells[0]]
        other = self.spec.opponent(player).owns or mine
        for first in (other, mine):
            pieces = dict(line)
            turn = first
            for c in under:
                pieces[c] = turn
                turn = mine if turn == other else other
            board = Board.from_pieces(self.spec, sorted(pieces.items()))
            lines = winning_lines(self.spec, board, player)
            opponent = self.spec.opponent(player).id
            shared = self.spec.owner_feature is None  # a line of shared pieces wins for both
            theirs = () if shared else winning_lines(self.spec, board, opponent)
            if not board_problems(self.spec, board) and list(lines) == [cells] and not theirs:
                return pieces
        return None

    def demonstrate(self, card: Any) -> None:
        player = 1
        found = self.next_win(player)
        if found is None:
            self.log.append("another way to win? -> There is no other way to win")
            card.get_by_role("button", name="There is no other way to win").click()
            return
        pieces, cells = found
        self.log.append(f"another way to win? -> shows cells {list(cells)}")
        names = {code: name for name, code in self.names.items()}
        for cell in sorted(pieces, key=lambda c: (c // self.spec.cols, c % self.spec.cols)):
            card.get_by_role("button", name=re.compile(f"^{names[pieces[cell]]} ")).click()
            row, col = cell // self.spec.cols + 1, cell % self.spec.cols + 1
            if self.spec.gravity:
                card.get_by_role("button", name=f"drop into column {col}", exact=True).click()
            else:
                card.get_by_role("button", name=re.compile(f"^row {row} column {col}:")).click()
        card.get_by_role("button", name="2 · Mark the win").click()
        for cell in cells:
            row, col = cell // self.spec.cols + 1, cell % self.spec.cols + 1
            target = card.get_by_role("button", name=re.compile(f"^row {row} column {col}:"))
            target.focus()
            target.press("Enter")
        marked = card.locator(".marked-list").inner_text()
        assert marked.count(" in row ") == len(cells), marked
        card.get_by_role("button", name="Done", exact=True).click()
        confirm = card.get_by_role("button", name=re.compile(r"^Yes, send these"))
        if confirm.count() and confirm.is_visible():
            confirm.click()  # the pieces under the line are not part of the win: meant so
        self.taught.add(shape(cells, self.spec.cols))

    def teach(self) -> int:
        """Answer until the page says the session is finished; the questions answered."""
        shown = self.next_question(None)
        while shown is not None:
            self.answer(shown)
            shown = self.next_question(shown.turn)
        return self.answered
