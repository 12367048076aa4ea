"""`learned`: `best`'s greedy dialog, with its doubt of the teacher estimated per dialog.

`best` assumes every teacher errs one answer in ten (`verification.ASSUMED_ERROR`), checks
a belief with a picture when (chance wrong) x (stake) reaches a fixed threshold, and asks
a question while it is worth a fixed turn cost. For a reliable teacher its pictures are
wasted turns; for a noisy one, more checking buys knowledge. So this policy estimates the
error rate of *this* teacher from every answer of the dialog so far: the posterior mean
under a Beta prior of mean `prior_error` worth `prior_answers` answers, each belief's
answers explained by either truth as the robot's prior weighs them
(`evidence.error_posterior`). It runs `policies.greedy` with that error, its own
threshold and its own turn cost, and two rules of how to check:

* a floor: a belief whose stake (the share of what is recognised it decides) reaches
  `keep_stake` is checked whenever `best`'s own doubt would check it. The shipped
  policy's floor is 0 (`train_policy.FLOOR_STAKE`): every picture `best` shows is shown,
  and the estimate adds pictures for a teacher who errs, never drops one;
* grouping: the rule's picture (turned, moved) and the game's (longer, the other
  player's piece) are shown as one board while the chance that any belief they check is
  wrong, under the estimated error, is below `group_below` (group testing: a "yes"
  settles all in one turn; a "no" changes none of them and the two pictures follow).
  A teacher who errs raises the estimate and gets the pictures one by one again; a
  reliable one gets one picture where `best` shows two.

The numbers (`Params`; all but the floor) are learned by direct policy search in
simulation (`showme train-policy`, `clients/simulated/train_policy.py`) and ship in
`learned_policy.json`, which the edge reads (`service/sessions/policy_file.py`) and hands
in as `Params`: this module reads no file.
`best` is the member of this family with prior_error 0.1, an infinite pseudo-count,
threshold 0.01, turn cost 0.3, no floor and no grouping (`BEST`).

The estimate is a posterior over error rates, not a count of contradictions: a teacher
erring one answer in five contradicts themselves only where a question is asked twice, so
a count would put such a teacher near 4 % and trust most the teacher it should trust
least. A file written for a count is refused in one line (`params_from_text`). How the
numbers are trained: docs/design.md section 11.

The decision is a pure function of the folded state, so replay draws the same questions.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, fields

from showme.service.dialog.actions import Candidate
from showme.service.dialog.evidence import error_posterior
from showme.service.dialog.policies import TURN_COST, Policy, greedy
from showme.service.dialog.verification import ASSUMED_ERROR, VERIFY_VALUE, Doubt
from showme.service.knowledge.draws import SeededDraws
from showme.service.knowledge.learner import LearnerState

#: The estimate never reaches certainty either way: a teacher is never taken for
#: infallible, nor for a coin.
ERROR_RANGE = (1e-4, 0.45)
#: A pseudo-count this large is a fixed error rate: no dialog moves it.
FIXED = 1e9


@dataclass(frozen=True)
class Params:
    """What the policy learned. `prior_answers` is how many answers' worth the prior error
    weighs against the evidence (large: the estimate hardly moves, as `best`'s)."""

    prior_error: float
    prior_answers: float
    threshold: float
    turn_cost: float
    #: Beliefs whose stake reaches this are checked whenever `best` would check them
    #: (`Doubt.keep_stake`); `FIXED`: no floor.
    keep_stake: float = FIXED
    #: Group the rule's and the game's pictures into one while the chance that any belief
    #: they check is wrong is below this (`Doubt.group_below`); 0: never, as `best`.
    group_below: float = 0.0

    def error(self, state: LearnerState) -> float:
        """This teacher's error rate, estimated from the dialog so far."""
        low, high = ERROR_RANGE
        if self.prior_answers >= FIXED:
            return min(high, max(low, self.prior_error))  # `best`'s: evidence weighs nothing
        estimate = error_posterior(state, self.prior_error, self.prior_answers)
        return min(high, max(low, estimate))

    def doubt(self, state: LearnerState) -> Doubt:
        return Doubt(
            error=self.error(state),
            threshold=self.threshold,
            keep_stake=self.keep_stake,
            group_below=self.group_below,
        )


#: `best` itself, as a member of the family (its error never moves from 0.1).
BEST = Params(
    prior_error=ASSUMED_ERROR,
    prior_answers=FIXED,
    threshold=VERIFY_VALUE,
    turn_cost=TURN_COST,
)
PARAM_NAMES = tuple(f.name for f in fields(Params))


def decide(state: LearnerState, params: Params) -> Candidate | None:
    """The question `best` would ask if it doubted this teacher as `params` say."""
    return greedy(state, params.turn_cost, params.doubt(state))


class PolicyFileError(ValueError):
    """A policy file that is not one `showme train-policy` wrote for this policy."""


def params_to_json(params: Params) -> dict[str, float]:
    return {k: round(v, 8) for k, v in asdict(params).items()}


def params_from_text(text: str, name: str) -> Params:
    """The parameters of a policy file's text (`name` says which file in messages); a
    file of another layout (linear weights over action slots, or counts of
    contradictions) is refused in one line, not misread."""
    try:
        raw = json.loads(text)["params"]
        values = {k: float(raw[k]) for k in PARAM_NAMES}
        unknown = sorted(set(raw) - set(PARAM_NAMES))
    except (ValueError, KeyError, TypeError) as error:
        raise PolicyFileError(f"{name}: not a policy file of this policy ({error})") from None
    if unknown:
        raise PolicyFileError(
            f"{name}: written for another estimate of the teacher (it has {', '.join(unknown)});"
            " train it again with showme train-policy"
        )
    if not all(math.isfinite(v) and v >= 0 for v in values.values()):
        raise PolicyFileError(f"{name}: parameters must be finite and not negative")
    return Params(**values)


def learned_with(params: Params) -> Policy:
    """The `learned` policy with these numbers, as the policy table holds it."""

    def learned(state: LearnerState, rng: SeededDraws) -> Candidate | None:
        return decide(state, params)

    return learned
