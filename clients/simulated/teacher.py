"""The simulated teacher: an oracle that knows the true rules and answers any question by
judging the boards it denotes.

It is cooperative: asked for a new win condition it shows a true pattern the robot does
not yet recognise (the robot says what it knows), and when there is none it says so.
With `noise` it answers a yes/no question wrongly with that probability, each answer on
its own. Which answers are wrong is drawn apart from the demonstrations, per question and
per time it is asked (`_errs`): two policies that ask the same question the same time
meet the same mistake, so comparing them on one seed shows what they asked, not whose
teacher happened to err (common random numbers). When the mistakes shared one stream
with the demonstrations, a policy that asked one question fewer met every later mistake
and demonstration shifted, and two 20-episode rows differed by luck. A scripted
teacher is the same oracle with its demonstrations given in advance (section 4.3). The
yes-sayer (`--teacher yes`) demonstrates like it but says yes to every yes/no question:
the teacher that shows whether the robot's answers matter at all.
"""

from __future__ import annotations

import random
from collections.abc import Sequence

from showme.clients.simulated.positions import position_of_play
from showme.clients.simulated.rules import (
    NOT,
    claim_holds,
    sequence_holds,
    uncovered,
    winning_lines,
)
from showme.schema.acts import (
    Affirm,
    Demonstration,
    Finish,
    Inform,
    Negate,
    Question,
    RequestNewWinCondition,
    Start,
    TeacherAct,
    TeacherFinish,
    TeacherStart,
)
from showme.schema.board import Board, board_problems
from showme.schema.game import WILDCARD, GameSpec, spec_key
from showme.schema.wire import AskQuestion
from showme.service.dialog.memo import PerQuestion


def true_answer(spec: GameSpec, question: Question, player: int) -> bool:
    """The claim of a yes/no question by the true rules: its boards, and its games."""
    return claim_holds(spec, question.boards, question.claim, player) and all(
        sequence_holds(spec, moves, player) for moves in question.sequences
    )


TRUTHS: PerQuestion[bool] = PerQuestion()
"""`true_answer` by question object: an evaluation's teachers judge the same questions
session after session."""


class DemonstrationError(ValueError):
    """A demonstration that is not a legal board or not a win: nothing is learned from it."""


class SimulatedTeacher:
    kind = "sim"

    def __init__(
        self,
        spec: GameSpec,
        seed: int = 0,
        noise: float = 0.0,
        script: Sequence[Sequence[int]] = (),
        player: int = 1,
        prefer: Sequence[Sequence[int]] = (),
    ) -> None:
        self.spec = spec
        #: Lines to show first when asked for a way to win, if the robot does not know
        #: them: the line a game was just lost to, shown by the teacher who watched it.
        self.prefer = {tuple(sorted(cells)) for cells in prefer}
        self.rng = random.Random(f"teacher:{seed}")
        self.seed = seed
        self.noise = noise
        self.times_asked: dict[str, int] = {}
        self.script = [tuple(cells) for cells in script]
        self.player = player

    def answer(self, ask: AskQuestion) -> TeacherAct:
        """The teacher port (`showme.schema.ports.Teacher`): the question as asked."""
        return self.reply(ask.question)

    def notice(self, text: str) -> None:
        """The oracle needs no news of the world; `showme simteacher` prints it."""

    def reply(self, question: Question) -> TeacherAct:
        """The oracle's answer: the question's boards judged by the true rules."""
        act = question.act
        if isinstance(act, Start):
            return TeacherStart()
        if isinstance(act, Finish):
            return TeacherFinish()
        if isinstance(act, RequestNewWinCondition):
            return self._demonstrate(act)
        truth = self.judge(question)
        if getattr(act, "win_value", None) is None:
            return Inform(value=truth)
        return Affirm() if truth else Negate()

    def judge(self, question: Question) -> bool:
        """The claim of a yes/no question, judged by the true rules (wrongly, with noise)."""
        truth = TRUTHS.get(
            question,
            (spec_key(self.spec), self.player),
            lambda: true_answer(self.spec, question, self.player),
        )
        if self._errs(question.act.formal()):
            truth = not truth
        return truth

    def _errs(self, about: str) -> bool:
        """Whether this answer about `about` is a mistake (with `noise`): drawn from the
        seed, the question and how many times it was asked, never from the stream the
        demonstrations draw from."""
        if not self.noise:
            return False
        times = self.times_asked[about] = self.times_asked.get(about, 0) + 1
        return random.Random(f"teacher-errs:{self.seed}:{about}:{times}").random() < self.noise

    def _demonstrate(self, act: RequestNewWinCondition) -> TeacherAct:
        if self.script:
            cells = self.script.pop(0)
            pieces = [(cell, self.spec.player(self.player).owns or "") for cell in cells]
            return Inform(demonstration=self.demonstration(pieces))
        unknown = list(uncovered(self.spec, self.player, tuple(act.known)))
        if not unknown or self._errs(act.formal()):
            return Negate()  # with noise, a teacher may also wrongly say that was all
        preferred = (
            [t for t in unknown if tuple(sorted(c for c, _ in t)) in self.prefer]
            if self.prefer
            else []
        )
        target = preferred[0] if preferred else self.rng.choice(unknown)
        return Inform(demonstration=self.demonstration(self._instance(target)))

    def _instance(self, pattern: tuple[tuple[int, str], ...]) -> list[tuple[int, str]]:
        """Concrete pieces for a true pattern, drawn at random. A good teacher avoids
        coincidences: it redraws (a few times) pieces that share more than they must."""
        pattern = tuple((cell, code) for cell, code in pattern if not code.startswith(NOT))
        wanted = sum(c != WILDCARD for c in pattern[0][1])
        pieces = self._draw(pattern)
        for _ in range(20):
            shared = sum(len({p[i] for _, p in pieces}) == 1 for i in range(len(pieces[0][1])))
            if shared <= wanted:
                break
            pieces = self._draw(pattern)
        return pieces

    def _draw(self, pattern: tuple[tuple[int, str], ...]) -> list[tuple[int, str]]:
        codes = [code for code, _ in self.spec.supply]
        used: dict[str, int] = {}
        pieces = []
        for cell, wanted in pattern:
            options = [
                c
                for c in codes
                if all(w in (WILDCARD, v) for w, v in zip(wanted, c, strict=True))
                and used.get(c, 0) < self.spec.supply_of(c)
            ]
            choice = self.rng.choice(options)
            used[choice] = used.get(choice, 0) + 1
            pieces.append((cell, choice))
        return pieces

    def demonstration(self, pieces: list[tuple[int, str]]) -> Demonstration:
        """The pieces shown as the end of a game (`positions`): the one win on the board."""
        raw = board_problems(self.spec, Board.from_pieces(self.spec, pieces))
        problems = [p for p in raw if not p.endswith("floats")]  # supports come below
        if problems:
            raise DemonstrationError(
                "that demonstration is not a legal board: " + "; ".join(problems)
            )
        cells = tuple(sorted(cell for cell, _ in pieces))
        board = None
        for _ in range(5):
            board = position_of_play(self.spec, pieces, self.player, self.rng)
            if board is not None:
                break
        if board is None or cells not in winning_lines(self.spec, board, self.player):
            raise DemonstrationError(
                f"cells {list(cells)} are not a win in {self.spec.title} "
                "that can end a game on its own"
            )
        return Demonstration(board=board, pattern=cells, player=self.player)


class YesTeacher(SimulatedTeacher):
    """Demonstrates like the simulated teacher, and says yes to every yes/no question."""

    kind = "yes"

    def judge(self, question: Question) -> bool:
        return True


TEACHERS: dict[str, type[SimulatedTeacher]] = {"sim": SimulatedTeacher, "yes": YesTeacher}


def simulated_teacher(
    kind: str,
    spec: GameSpec,
    seed: int = 0,
    noise: float = 0.0,
    script: Sequence[Sequence[int]] = (),
) -> SimulatedTeacher:
    """The simulated teacher of that kind (`sim` or `yes`)."""
    if kind not in TEACHERS:
        raise ValueError(f"unknown teacher {kind!r}: choose one of {', '.join(TEACHERS)}")
    return TEACHERS[kind](spec, seed=seed, noise=noise, script=script)
