"""Learning from play with a person (pexpect on the real `showme play --opponent terminal
--learn`, a real SQLite file): the person judges the robot's claims at the keyboard, and
says when they won. A denied claim, and a win the robot did not see (which it asks the
person to confirm), each become a learning turn with the person as teacher, stored as
events; the stream then replays."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pexpect

from showme.clients.evaluation.sessions import run_session
from showme.schema.acts import RequestInfo, RequestNewWinCondition
from showme.schema.events import (
    DemonstrationObserved,
    GameEnded,
    MovePlayed,
    SessionStarted,
    TurnExchanged,
)
from showme.schema.functions import WinProperty
from showme.schema.game import CONNECT4
from showme.service.play.learned import learned_predicate
from showme.service.play.position import MoveRules
from showme.service.sessions.learners import load_learner
from showme.service.store import open_store
from tests.e2e.conftest import export_and_replay, paper_learner_after_a_game
from tests.integration.play.test_learning_from_play import QuantityLiar

TIMEOUT_S = 60
MOVE = r"your move \(a column 0-6, add ' won' if it wins, or quit\)> "
VERDICT = r"Robot: (.*)\r?\n.*yes/no \(or quit\)> "
BEGIN = r"\(press a key and Enter to begin\) > "
DEMO = r"demo > "
YES_NO = r"(?<!or quit\)> )yes/no > "
DONE = r"game 1 \(.*first\): "


def _play(db: Path, learner: str, depth: int = 2) -> pexpect.spawn:
    argv = ["-m", "showme.clients.cli", "play", "--game", "connect4", "--learner", learner,
            "--db", str(db), "--opponent", "terminal", "--games", "1", "--depth", str(depth),
            "--learn"]  # fmt: skip
    return pexpect.spawn(sys.executable, argv, encoding="utf-8", timeout=TIMEOUT_S,
                         dimensions=(60, 160), env={"NO_COLOR": "1", "TERM": "dumb"})  # fmt: skip


def _events(db: Path, learner: str, kind: type) -> list:  # type: ignore[type-arg]
    store = open_store(f"sqlite:///{db}")
    try:
        return [r.event for r in store.read(learner) if isinstance(r.event, kind)]
    finally:
        store.close()


def test_a_win_the_robot_did_not_see_is_confirmed_and_then_shown(tmp_path: Path) -> None:
    """The paper's robot knows no vertical line in column 0. The person (moving first)
    stacks four discs there and says they won; the robot, which saw nothing, asks; the
    person confirms, and in the learning turn shows that line when asked for a way to win."""
    db = tmp_path / "learners.db"
    before = paper_learner_after_a_game(db)
    rules = MoveRules(CONNECT4)
    line = (0, 7, 14, 21)
    child = _play(db, "ada")
    for placed in range(1, 5):
        child.expect(MOVE)
        child.sendline("0 won" if placed == 4 else "0")
    child.expect(r"which cells make your line\? .*> ")
    child.sendline(" ".join(map(str, line)))
    child.expect(VERDICT)
    assert "does not see a win" in child.match.group(1)
    child.sendline("yes")
    child.expect(BEGIN)  # the learning turn, with the person as teacher
    child.sendline("go")
    child.expect(DEMO)
    for _ in line:
        child.sendline("Y 0")
        child.expect(DEMO)
    child.sendline("done " + " ".join(map(str, line)))
    child.expect(DONE + "the opponent won")
    child.expect(pexpect.EOF)
    ended = _events(db, "ada", GameEnded)[-1]
    assert ended.result == "opponent" and ended.lesson is not None
    assert ended.lesson.kind == "unseen_loss" and ended.lesson.cells == line
    lessons = [e for e in _events(db, "ada", SessionStarted) if e.policy == "play"]
    assert len(lessons) == 1 and lessons[0].teacher == "terminal"
    asked = [e.agent.act for e in _events(db, "ada", TurnExchanged)
             if e.session_id == lessons[0].session_id]  # fmt: skip
    assert any(isinstance(a, RequestNewWinCondition) for a in asked)
    shown = _events(db, "ada", DemonstrationObserved)[-1]
    assert shown.session_id == lessons[0].session_id and shown.demonstration.pattern == line
    store = open_store(f"sqlite:///{db}")
    try:
        after = load_learner(store, "ada")
    finally:
        store.close()
    assert after.lesson is None
    now = learned_predicate(after, rules)
    pos = rules.initial()
    for column in (0, 1, 0, 1, 0, 1, 0):
        pos = rules.play(pos, next(m for m in rules.moves(pos) if m[0] % 7 == column))
    assert now.completed_cells(pos, rules.player_ids[0], 21) == line  # it sees it now
    assert learned_predicate(before, rules).completed_cells(pos, rules.player_ids[0], 21) is None
    export_and_replay(str(db), "ada", tmp_path)


def test_a_claim_the_person_denies_is_asked_about(tmp_path: Path) -> None:
    """A robot told that the number of discs does not matter claims a win with three; the
    person says no, the game goes on, and the learning turn asks the quantity question
    again; the person's true answer mends the belief."""
    db = tmp_path / "learners.db"
    store = open_store(f"sqlite:///{db}")
    try:
        run_session("connect4", "best", 1, teacher=QuantityLiar(CONNECT4, seed=1), learner="liar",
                    store=store)  # fmt: skip
    finally:
        store.close()
    child = _play(db, "liar")
    columns = iter([c for _ in range(6) for c in (0, 6, 1, 5, 2, 4, 3)])
    denied = 0
    while True:
        index = child.expect([MOVE, VERDICT, BEGIN, DONE, "is not a legal move"])
        if index == 0:
            child.sendline(str(next(columns)))
        elif index == 4:
            child.expect(MOVE)
            child.sendline(str(next(columns)))
        elif index == 1:
            cells = re.findall(r"\d+", child.match.group(1))
            true = len(cells) == 4  # the person knows that four in a line win
            denied += not true
            child.sendline("yes" if true else "no")
        else:
            break
    assert index == 2 and denied >= 1  # a denied claim left a lesson: the learning turn
    child.sendline("go")
    child.expect(YES_NO)
    child.sendline("yes")  # yes, the number of discs matters
    child.expect(DONE)
    child.expect(pexpect.EOF)
    moves = _events(db, "liar", MovePlayed)
    first_denied = next(m for m in moves if m.claim is False)
    ended = _events(db, "liar", GameEnded)[-1]
    assert ended.lesson is not None and ended.lesson.kind == "denied_claim"
    assert len(ended.lesson.cells) == 3 and ended.lesson.player == first_denied.player
    lessons = [e for e in _events(db, "liar", SessionStarted) if e.policy == "play"]
    asked = [e.agent.act for e in _events(db, "liar", TurnExchanged)
             if e.session_id == lessons[-1].session_id]  # fmt: skip
    assert any(isinstance(a, RequestInfo) and a.functions == (WinProperty(feature="quantity"),)
               for a in asked)  # fmt: skip
    store = open_store(f"sqlite:///{db}")
    try:
        mended = load_learner(store, "liar")
    finally:
        store.close()
    assert len(learned_predicate(mended, MoveRules(CONNECT4)).patterns[1]) == 69
    export_and_replay(str(db), "liar", tmp_path)


def test_a_win_the_robot_saw_is_confirmed_on_its_cells(tmp_path: Path) -> None:
    """The paper's robot knows the line four up the last column. The person (moving
    first; the robot searches one ply, so it does not block) stacks four discs there and
    says they won: the robot names the cells it sees and the person confirms them, without
    typing any; the game ends with the person's win, the robot's claim confirmed, and no
    lesson."""
    db = tmp_path / "learners.db"
    paper_learner_after_a_game(db)
    child = _play(db, "ada", depth=1)
    for placed in range(1, 5):
        child.expect(MOVE)
        child.sendline("6 won" if placed == 4 else "6")
    index = child.expect([VERDICT, r"which cells make your line\?"])
    assert index == 0, "the person was asked for cells the robot had seen"
    assert child.match.group(1).startswith("You say you won")
    assert re.findall(r"\d+", child.match.group(1)) == ["6", "13", "20", "27"]
    child.sendline("yes")
    child.expect(DONE + "the opponent won")
    child.expect(pexpect.EOF)
    last = _events(db, "ada", MovePlayed)[-1]
    assert last.by == "opponent" and last.cell == 27 and last.claim is True
    ended = _events(db, "ada", GameEnded)[-1]
    assert ended.result == "opponent" and ended.lesson is None
    assert not [e for e in _events(db, "ada", SessionStarted) if e.policy == "play"]
    export_and_replay(str(db), "ada", tmp_path)
