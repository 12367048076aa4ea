"""The dialog manager, pure: the next question from state and policy, and the events an
answer causes. Nothing here touches a clock, a socket or a database.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from typing import Literal

from showme.schema.acts import (
    Demonstration,
    Finish,
    Inform,
    Question,
    RequestInfo,
    RequestNewWinCondition,
    RobotAct,
    Start,
    TeacherAct,
    TeacherFinish,
    TeacherStart,
    answer_value,
)
from showme.schema.board import Board, board_problems
from showme.schema.events import (
    BeliefUpdated,
    BeliefValue,
    DemonstrationObserved,
    Event,
    RuleInitialized,
    SessionFinished,
    SpokenAct,
    TurnExchanged,
)
from showme.schema.game import game_spec
from showme.schema.notation import format_board
from showme.service.dialog.actions import effects_of
from showme.service.dialog.memo import DECIDED, PerQuestion
from showme.service.dialog.nl import robot_says, teacher_says
from showme.service.dialog.policies import FIXED_POLICIES, Policy, policy_named
from showme.service.dialog.verification import checks_several, is_grouped, outvoted
from showme.service.kinds.registry import kind_of
from showme.service.knowledge.beliefs import update
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.draws import SeededDraws
from showme.service.knowledge.geometry import first_cell
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.sequences import PlaySequence, order_sequences

DEFAULT_MAX_TURNS = 200


class AnswerError(ValueError):
    """An answer that does not fit its question, or a demonstration that cannot be used."""


class WrongActError(AnswerError):
    """A teacher act of the wrong kind for the question asked (a yes to Start, ...)."""


def wrong_act(act: RobotAct, answer: TeacherAct) -> str | None:
    """Why `answer` is not an answer to `act` at all (None: it is one)."""
    name = answer.type.replace("Teacher", "")
    if isinstance(act, Start):
        return (
            None
            if isinstance(answer, TeacherStart)
            else f"Start() is answered by Start, not {name}"
        )
    if isinstance(act, Finish):
        return (
            None
            if isinstance(answer, TeacherFinish)
            else f"Finish() is answered by Finish, not {name}"
        )
    if isinstance(answer, TeacherStart | TeacherFinish):
        return f"{act.formal()} is not answered by {name}"
    demonstrated = isinstance(answer, Inform) and answer.demonstration is not None
    if demonstrated and not isinstance(act, RequestNewWinCondition):
        return f"{act.formal()} asks a yes or a no, not a demonstration"
    return None


def policy_rng(state: LearnerState) -> SeededDraws:
    """The policy's draws, keyed by the seed and the position in the learner's history,
    so replaying the same events draws the same numbers."""
    return SeededDraws(state.seed, state.sessions, state.turn)


def finish_reason(state: LearnerState) -> str:
    """Why the robot said Finish(), in words for the sessions list."""
    if state.turn > int(state.params.get("max_turns", DEFAULT_MAX_TURNS)):
        return "turn limit reached"
    if state.no_more_rules:
        return "the teacher has no more ways to win to show"
    return "no question left is worth another turn"


def decide_next_question(state: LearnerState, policies: Mapping[str, Policy]) -> Question:
    """The next question of the state's policy, found by its name in `policies` (the
    table the edge built: `policies.policy_table`)."""
    if state.turn == 0:
        return Question(act=Start())
    max_turns = int(state.params.get("max_turns", DEFAULT_MAX_TURNS))
    if state.turn > max_turns:
        return Question(act=Finish())
    policy = policy_named(state.policy, policies)
    if policy is not FIXED_POLICIES.get(state.policy):  # not the policy `memo` knows by name
        return _policy_question(state, policy)
    return DECIDED.get(state, lambda s: _policy_question(s, policy))


def _policy_question(state: LearnerState, policy: Policy) -> Question:
    """The policy's question (decided once per knowledge for some policies: `memo`)."""
    candidate = policy(state, policy_rng(state))
    if candidate is None:
        return Question(act=Finish())
    boards, claim = denote(state, candidate.act)
    return Question(
        act=candidate.act, boards=boards, claim=claim, sequences=_orders(state, candidate.act)
    )


def _orders(state: LearnerState, act: RobotAct) -> tuple[PlaySequence, ...]:
    """A question about order shows the legal games that end in the rule's pattern."""
    if not isinstance(act, RequestInfo) or act.visual:
        return ()
    if not any(kind_of(f).shows_orders for f in act.functions):
        return ()
    rule = state.rule(act.rule)
    return order_sequences(state.game, rule.base, rule.player)


def _spoken_robot(state: LearnerState, act: RobotAct) -> SpokenAct:
    words = robot_says(state.spec, act, not state.rules, _pieces_of(state, act), _doubt(state))
    return SpokenAct(act=act, formal=act.formal(), nl=words)


SPOKEN: PerQuestion[SpokenAct] = PerQuestion()
"""The robot's side of an exchange, by question object (`PerQuestion`)."""


def spoken_question(state: LearnerState, question: Question) -> SpokenAct:
    """The robot's side of the exchange: the act, its formal form and its words, which
    depend on nothing but the act, the game, whether a rule is known yet, how many
    pieces the rule asked about has and whether "no other way to win" is asked again (the
    wire question and the recorded exchange both say them)."""
    return SPOKEN.get(
        question,
        (state.game, not state.rules, _pieces_of(state, question.act), _doubt(state)),
        lambda: _spoken_robot(state, question.act),
    )


def _doubt(state: LearnerState) -> str | None:
    """Why "there is no other way to win" is asked again, if it is: the teacher answered
    yes and no to one thing, or a rule may neither move nor turn (`_heard_no_more`)."""
    if not state.doubted_no_more:
        return None
    beliefs = (v for r in state.rules for v in r.beliefs.values())
    return "contradicted" if any(v.yes and v.no for v in beliefs) else "narrow"


def _pieces_of(state: LearnerState, act: RobotAct) -> int | None:
    """How many pieces the rule a question is about has: its words name them ("my four
    discs"), never "it"."""
    rule = getattr(act, "rule", None)
    if rule is None or not 1 <= rule <= len(state.rules):
        return None
    return len(state.rule(rule).base.pieces)


def _demonstration_events(
    state: LearnerState, turn: int, demo: Demonstration, source: Literal["teacher", "camera"]
) -> list[Event]:
    spec = state.spec
    problems = board_problems(spec, demo.board)
    if problems:
        raise AnswerError("that demonstration is not a legal board: " + "; ".join(problems))
    tops = demo.board.tops()
    if not demo.pattern or any(cell not in tops for cell in demo.pattern):
        raise AnswerError(f"the demonstrated cells {list(demo.pattern)} are not all occupied")
    if demo.player not in {p.id for p in spec.players}:
        known = ", ".join(f"{p.id} ({p.name})" for p in spec.players)
        raise AnswerError(f"there is no player {demo.player} in {spec.name}: players are {known}")
    owner = spec.player(demo.player).owns
    if owner is not None and any(spec.owner_of(tops[c]) != owner for c in demo.pattern):
        raise AnswerError(f"the demonstrated cells are not all {spec.player(demo.player).name}")
    sid = state.session_id or ""
    rule_id = len(state.rules) + 1
    events: list[Event] = [
        DemonstrationObserved(session_id=sid, turn=turn, demonstration=demo, source=source),
        RuleInitialized(
            session_id=sid,
            rule=rule_id,
            player=demo.player,
            pattern=tuple((c, tops[c]) for c in sorted(demo.pattern)),
            pivot=first_cell(list(demo.pattern)),
        ),
    ]
    for cell in sorted(demo.pattern):
        after = update(BeliefValue(), True, state.p_u)
        events.append(
            BeliefUpdated(
                session_id=sid,
                turn=turn,
                rule=rule_id,
                component="coordinate",
                position=str(cell),
                before=BeliefValue(),
                after=after,
            )
        )
    return events


def _belief_events(state: LearnerState, turn: int, act: RobotAct, yes: bool) -> list[Event]:
    effects = effects_of(state, act)
    if len(effects) > 1 and not yes and not getattr(act, "visual", False):
        return []  # a "no" to a compound question says only that not everything holds
    if not yes and is_grouped(act.formal()):
        return []  # nor to a grouped picture: its pictures one by one say which is wrong
    events: list[Event] = []
    several = checks_several(act, effects)
    for e in effects:
        before = state.rule(e.rule).belief(e.component, e.position) or BeliefValue()
        raise_it = yes == (e.sign > 0)
        weight = e.weight if raise_it else 1.0
        after = update(before, raise_it, state.p_u * weight)
        if several and not yes:
            after = outvoted(state, (e.component, e.position), before, after)
        events.append(
            BeliefUpdated(
                session_id=state.session_id or "",
                turn=turn,
                rule=e.rule,
                component=e.component,
                position=e.position,
                before=before,
                after=after,
            )
        )
    return events


@lru_cache(maxsize=1 << 12)
def _notation(game: str, board: Board) -> str:
    """A board as an exchange records it; the same boards come back question after question."""
    return format_board(game_spec(game), board)


NOTATIONS: PerQuestion[tuple[str, ...]] = PerQuestion()
"""A question's boards as an exchange records them, by question object (`PerQuestion`)."""


def decide_answer(
    state: LearnerState,
    question: Question,
    answer: TeacherAct,
    *,
    observed: Board | None = None,
    timings: Mapping[str, float] | None = None,
    images: tuple[str, ...] = (),
) -> list[Event]:
    """Events for one turn exchange: the exchange itself, then what it taught.

    `observed` is the board the robot's camera read when the teacher showed a
    demonstration: an input like the answer, recorded in the exchange, so that the rule is
    learned from what the robot saw and replay re-derives it from the log alone. Timings
    and image digests are recorded as they are (replay ignores them).
    """
    act = question.act
    turn = state.turn
    misfit = wrong_act(act, answer)
    if misfit:
        raise WrongActError(misfit)
    demo = answer.demonstration if isinstance(answer, Inform) else None
    source: Literal["teacher", "camera"] = "teacher"
    if observed is not None and demo is not None:
        demo, source = demo.model_copy(update={"board": observed}), "camera"
    else:
        observed = None
    exchange = TurnExchanged(
        session_id=state.session_id or "",
        turn=turn,
        agent=spoken_question(state, question),
        teacher=SpokenAct(
            act=answer, formal=answer.formal(), nl=teacher_says(state.spec, question, answer)
        ),
        boards=NOTATIONS.get(
            question, state.game, lambda: tuple(_notation(state.game, b) for b in question.boards)
        ),
        claim=question.claim,
        images=images,
        timings=dict(timings or {}),
        observed_board=format_board(state.spec, observed) if observed is not None else None,
    )
    events: list[Event] = [exchange]
    if isinstance(act, Finish):
        return [
            *events,
            SessionFinished(session_id=exchange.session_id, reason=finish_reason(state)),
        ]
    if isinstance(act, Start):
        return events
    if isinstance(act, RequestNewWinCondition):
        if demo is not None:
            return events + _demonstration_events(state, turn, demo, source)
        if answer_value(answer) is False:
            return events
        raise AnswerError("asked for a demonstration: show a win, or say there is none left")
    value = answer_value(answer)
    if value is None:
        raise AnswerError(f"{act.formal()} needs a yes or a no")
    return events + _belief_events(state, turn, act, value)
