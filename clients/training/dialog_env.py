"""The teaching dialog as a Gymnasium environment, for learning a dialog policy offline.

It lives with the simulated teacher because its reward reads the true rules: knowledge is
scored by `measure.knowledge_report` (coverage, precision, properties, full knowledge),
never by the robot's own denotation. The observation and the action catalogue are those
of `service.dialog.observation`, the interface a slot-choosing agent learns on. `run`
plays a whole episode with a policy of the state instead (the `learned` policy's own
choice, whose pictures need not be `best`'s): the same teacher, exchanges and reward, the
score taken once at the end, which is what the step rewards sum to. Each episode draws a
game of the family (the variants included, one held out), a seed, and a teacher: the
oracle with noise 0-0.2, one that shows fewer ways to win, or the yes-sayer.

The dialog is driven by the pure manager (`decide_answer`, `evolve`) with no store: the
same events a session commits, without the engine's bookkeeping, which is the
environment's whole cost per step.
"""

from __future__ import annotations

import copy
import random
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from showme.clients.evaluation.measure import knowledge_report
from showme.clients.simulated.teacher import SimulatedTeacher, YesTeacher
from showme.schema.acts import (
    Finish,
    Negate,
    Question,
    RequestNewWinCondition,
    Start,
    TeacherAct,
    TeacherStart,
)
from showme.schema.events import SessionStarted, SpokenAct, TurnExchanged
from showme.schema.game import game_spec
from showme.service.dialog.actions import Candidate
from showme.service.dialog.manager import DEFAULT_MAX_TURNS, decide_answer
from showme.service.dialog.observation import OBS_SIZE, SLOTS, Observation, mask, observe
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.learner import LearnerState, evolve

#: Games an episode draws from, with how often (the large boards are slow to simulate).
TRAINING_GAMES: tuple[tuple[str, float], ...] = (
    ("connect4", 1.0),
    ("tictactoe", 1.0),
    ("gobblet", 1.0),
    ("quarto", 0.5),
    ("quarto-squares", 0.5),
    ("tictactoe-4x4", 1.0),
    ("tictactoe-4x4-straight", 1.0),
    ("connect5", 0.7),
    ("gomoku", 0.25),
)
#: The variant no episode of training ever sees, so the figures show how the policy
#: carries over to a game whose false generalisation it was not trained on.
HELD_OUT = "connect4-straight"
#: A question costs this much knowledge (of 4 points): knowledge comes first, as in the
#: issue's targets, and a turn only breaks ties (at 0.02 the search traded precision at
#: noise for turns).
TURN_PENALTY = 0.005
#: The session engine's own limit, so an episode ends where `showme eval`'s session does
#: (at 40, `best`'s long noisy Quarto dialogs were cut short in training only).
MAX_TURNS = DEFAULT_MAX_TURNS


@dataclass(frozen=True)
class TeacherDraw:
    kind: str  # "sim", "reticent" (shows fewer ways to win) or "yes"
    noise: float


class ReticentTeacher(SimulatedTeacher):
    """The oracle, less informative: asked for another way to win, it says there is none
    with probability `reticence` (a teacher who says little)."""

    kind = "sim"

    def __init__(self, *args: Any, reticence: float = 0.3, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.reticence = reticence

    def reply(self, question: Question) -> TeacherAct:
        act = question.act
        asked_for_more = isinstance(act, RequestNewWinCondition) and act.known
        if asked_for_more and self.rng.random() < self.reticence:
            return Negate()
        return super().reply(question)


def draw_teacher(rng: random.Random) -> TeacherDraw:
    roll = rng.random()
    if roll < 0.15:
        return TeacherDraw("yes", 0.0)
    noise = rng.choice((0.0, 0.0, 0.05, 0.1, 0.15, 0.2))
    return TeacherDraw("reticent" if roll < 0.25 else "sim", noise)


def make_teacher(draw: TeacherDraw, game: str, seed: int) -> SimulatedTeacher:
    spec = game_spec(game)
    if draw.kind == "yes":
        return YesTeacher(spec, seed=seed)
    if draw.kind == "reticent":
        return ReticentTeacher(spec, seed=seed, noise=draw.noise)
    return SimulatedTeacher(spec, seed=seed, noise=draw.noise)


def knowledge_score(state: LearnerState) -> float:
    """What the robot knows, judged by the true rules: coverage + precision + the share
    of properties right + 1 for full knowledge (0 before the first rule)."""
    if not state.rules:
        return 0.0
    report = knowledge_report(state)
    properties = report["properties"]
    right = sum(p["right"] for p in properties.values()) / len(properties) if properties else 1.0
    return float(report["coverage"] + report["precision"] + right + float(report["full_knowledge"]))


class DialogEnv(gym.Env[np.ndarray, Any]):
    """One teaching session per episode. Action: a slot of `observation.SLOTS` (0 is
    finish); `info["action_mask"]` says which are present. A masked action is a turn
    wasted: it costs the turn penalty and asks nothing. Reward: the change in
    `knowledge_score` minus `TURN_PENALTY` per question."""

    def __init__(
        self,
        games: tuple[tuple[str, float], ...] = TRAINING_GAMES,
        teacher: TeacherDraw | None = None,
        turn_penalty: float = TURN_PENALTY,
        max_turns: int = MAX_TURNS,
    ) -> None:
        self.metadata = {"render_modes": []}
        self.games = games
        self.fixed_teacher = teacher
        self.turn_penalty = turn_penalty
        self.max_turns = max_turns
        self.observation_space = spaces.Box(0.0, 2.0, shape=(OBS_SIZE,), dtype=np.float64)
        self.action_space = spaces.Discrete(len(SLOTS))
        self._draws = random.Random(0)
        self.state = LearnerState()
        self.teacher: SimulatedTeacher | None = None
        self.game = ""
        self.draw = TeacherDraw("sim", 0.0)
        self._observation: Observation | None = None
        self._score = 0.0

    def clone(self) -> DialogEnv:
        """This episode as it stands, to be played on separately: the teacher's draws go
        on from the same point, so two branches from one state differ only by what the
        robot asked (common random numbers for comparing questions)."""
        twin = copy.copy(self)
        if self.teacher is not None:
            teacher = copy.copy(self.teacher)
            teacher.rng = random.Random()
            teacher.rng.setstate(self.teacher.rng.getstate())
            teacher.script = list(self.teacher.script)
            twin.teacher = teacher
        twin._draws = random.Random()
        twin._draws.setstate(self._draws.getstate())
        return twin

    def candidate(self, action: int) -> Candidate | None:
        """The question behind a slot of the last observation (None: masked, or finish)."""
        return self._observation.candidates[action] if self._observation else None

    def _obs(self) -> tuple[np.ndarray, dict[str, Any]]:
        self._observation = observe(self.state)
        vector = np.asarray(self._observation.vector, dtype=np.float64)
        info = {
            "action_mask": np.asarray(mask(self._observation.vector), dtype=np.int8),
            "game": self.game,
            "teacher": self.draw.kind,
            "noise": self.draw.noise,
        }
        return vector, info

    def _exchange(self, question: Question) -> None:
        assert self.teacher is not None
        answer = self.teacher.reply(question)
        for event in decide_answer(self.state, question, answer):
            self.state = evolve(self.state, event)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            self._draws = random.Random(seed)
        options = options or {}
        names = [g for g, _ in self.games]
        weights = [w for _, w in self.games]
        self.game = options.get("game") or self._draws.choices(names, weights)[0]
        draw = options.get("teacher") or self.fixed_teacher or draw_teacher(self._draws)
        self.draw = draw
        episode_seed = int(options.get("seed", self._draws.randrange(1 << 30)))
        self.teacher = make_teacher(draw, self.game, episode_seed)
        started = SessionStarted(
            session_id="env",
            learner="env",
            game=self.game,
            policy="learned",
            seed=episode_seed,
            params={"p_u": 1.0, "noise": draw.noise},
            teacher="yes" if draw.kind == "yes" else "sim",
        )
        self.state = evolve(LearnerState(), started)
        self._exchange(Question(act=Start()))
        self._score = knowledge_score(self.state)
        return self._obs()

    def run(self, policy: Callable[[LearnerState], Candidate | None]) -> float:
        """Play the episode `reset` began to its end with `policy` (None: finish), and
        return its return: the same sum `step` would have paid, knowledge by the true rules
        less `turn_penalty` a question, truncated after `max_turns` like `step`."""
        start, questions = self._score, 0
        while self.state.turn <= self.max_turns:
            candidate = policy(self.state)
            if candidate is None:
                self._exchange(Question(act=Finish()))
                break
            boards, claim = denote(self.state, candidate.act)
            self._exchange(Question(act=candidate.act, boards=boards, claim=claim))
            questions += 1
        self._score = knowledge_score(self.state)
        self._observation = None
        return self._score - start - self.turn_penalty * questions

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        assert self._observation is not None, "call reset() first"
        action = int(action)
        if action == 0:
            self._exchange(Question(act=Finish()))
            vector, info = self._obs()
            return vector, 0.0, True, False, info
        candidate = self._observation.candidates[action]
        if candidate is not None:
            boards, claim = denote(self.state, candidate.act)
            self._exchange(Question(act=candidate.act, boards=boards, claim=claim))
        else:  # a masked slot: nothing is asked, and the turn is lost all the same
            self.state = evolve(self.state, _lost_turn(self.state))
        score = knowledge_score(self.state)
        reward = score - self._score - self.turn_penalty
        self._score = score
        truncated = self.state.turn > self.max_turns
        vector, info = self._obs()
        return vector, reward, False, truncated, info


def _lost_turn(state: LearnerState) -> TurnExchanged:
    """A turn that asked nothing, as an empty exchange of Start: it moves the turn on and
    teaches nothing."""
    return TurnExchanged(
        session_id="env",
        turn=state.turn,
        agent=SpokenAct(act=Start(), formal="Start()", nl=""),
        teacher=SpokenAct(act=TeacherStart(), formal="Start()", nl=""),
    )
