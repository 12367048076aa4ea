"""What every question kind defines, with the defaults most kinds share.

Each method answers one question the dispatch sites ask of a function: `denotation` (the
boards and claim), `showing` (whether any board shows), `actions` (the belief an answer
moves, the questions to ask), `nl` (the words), `tree` and the knowledge summary. A kind
overrides only what it does differently; a method a kind never reaches keeps the default.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Generic, TypeVar

from showme.schema.acts import Claim
from showme.schema.board import Board
from showme.schema.functions import Function
from showme.schema.game import GameSpec
from showme.service.kinds.words import Sentence
from showme.service.knowledge.extension import Moves
from showme.service.knowledge.geometry import Pattern, Placement
from showme.service.knowledge.variations import Denotation

if TYPE_CHECKING:
    from showme.service.knowledge.learner import LearnerState
    from showme.service.knowledge.rules import Rule

F = TypeVar("F", bound=Function)
BeliefKey = tuple[str, str]
#: What a candidate search yields: a sort rank (`Kind.rank`) and the functions asked.
Group = tuple[int, tuple[Function, ...]]

#: How far one concrete confirmation moves the general belief (visual induction): two
#: agreeing boards are needed before the robot generalises.
INDUCTION = 0.35
SINGLE_BOARD = 0.6


@dataclass(frozen=True)
class Effect:
    rule: int
    component: str
    position: str
    weight: float = 1.0
    sign: int = 1  # +1: a yes raises the position; -1: a yes lowers it


class Kind(Generic[F]):
    """One function kind. `name` is the schema's `kind` (the registry's key), `component`
    the belief vector (eq. 1) its answers move."""

    name: ClassVar[str]
    component: ClassVar[str]
    #: Where its single verbal questions stand among the others (lower first; the order
    #: of the candidates breaks the policy's ties, so it is part of the behaviour).
    rank: ClassVar[int] = 100
    #: A visual question with this function alone is a verification picture (one board
    #: of what several beliefs imply), not the visual policy's board.
    pictured: ClassVar[bool] = False
    #: The question adds one of the other player's pieces (its boards are built in full).
    adds_other_piece: ClassVar[bool] = False
    #: Alone, the question is about the demonstration's own board (the order of placing).
    about_the_base: ClassVar[bool] = False
    #: The question shows the legal games that end in the pattern (`order_sequences`).
    shows_orders: ClassVar[bool] = False
    #: The picture that checks this kind's `All` belief by itself before the robot leaves
    #: a rule (`verification`), for a kind whose belief no other picture checks.
    picture: ClassVar[Function | None] = None
    #: What a believed position means, in the knowledge summary's words.
    meanings: ClassVar[dict[str, str]] = {}
    #: The family of `GameSpec.priors` the robot's expectation of this component is read
    #: from, when the game files name none of its own (None: the component's name).
    prior_from: ClassVar[str | None] = None

    # -- beliefs -------------------------------------------------------------------
    def key(self, f: F) -> BeliefKey:
        """The belief position a verbal answer about `f` moves."""
        return self.component, "All"

    def moves_from(self, position: str) -> Moves | None:
        """The moves a believed position of this kind's component adds to a rule's
        closure (`Rule.moves`); None for a kind that moves nothing."""
        return None

    def asks_all(self, f: F) -> bool:
        """`f` asks about every move of its kind at once (a question about it shows
        what a yes would make the rule recognise: `denotation.held_moves`)."""
        return False

    def carries_features(self, f: F) -> bool:
        """`f` asks whether the first rule's features hold for this rule too."""
        return False

    # -- denotation ----------------------------------------------------------------
    def moves(self, f: F) -> Moves:
        """The moves an `All` question about `f` closes the pattern under."""
        return Moves()

    def concrete(self, f: F) -> bool:
        """`f` moves the pattern to one place (its boards are that one pattern)."""
        return False

    def place(self, f: F, pattern: Pattern, rows: int, cols: int) -> Pattern | None:
        """Where `f` puts a pattern in a picture (None: off the board)."""
        return pattern

    def own_denotation(
        self, f: F, spec: GameSpec, base: Pattern, free: frozenset[str]
    ) -> Denotation | None:
        """The denotation of a question led by `f` when `f` alone decides it."""
        return None

    def change(
        self,
        f: F,
        spec: GameSpec,
        patterns: Sequence[Pattern],
        boards: list[Board],
        claim: Claim,
        player: int,
        visual: bool,
    ) -> tuple[list[Board], Claim]:
        """The shifted patterns' boards as `f` changes them (a ChangeDisk function)."""
        return boards, claim

    def picture_groups(
        self, f: F, spec: GameSpec, placed: Pattern, free: frozenset[str]
    ) -> Sequence[Sequence[Sequence[Placement]]] | None:
        """The candidates a picture shows instead of the placed pattern (None: it)."""
        return None

    def added(self, f: F, spec: GameSpec, board: Board, player: int) -> list[Board]:
        """The board with what `f` adds (a picture's other piece)."""
        return [board]

    # -- showing -------------------------------------------------------------------
    def own_shows(
        self, f: F, spec: GameSpec, base: Pattern, free: frozenset[str], shown: Board | None
    ) -> bool | None:
        """As `own_denotation`, up to the first board other than `shown`."""
        return None

    def lazy_change(
        self, f: F, patterns: Iterator[Pattern]
    ) -> Iterable[Sequence[Placement]] | None:
        """As `change`, lazily, for the kinds whose change keeps no piece of the other
        player's (None: it changes nothing)."""
        return None

    # -- questions -----------------------------------------------------------------
    def generalising(self, base: Pattern, rows: int, cols: int) -> F | None:
        """The ShiftBoard function of this kind that can show something new about a
        demonstrated base, or None (only ShiftBoard kinds have one)."""
        return None

    def verbal(self, state: LearnerState, rule: Rule, shifts: Sequence[Function]) -> list[Group]:
        """The verbal questions of this kind about `rule` (its generalising shifts)."""
        return [(self.rank, (f,)) for f in shifts if f.kind == self.name]

    def visual(self, state: LearnerState, rule: Rule) -> list[F]:
        """The concrete boards the visual policy may show of this kind."""
        return []

    visual_gate: ClassVar[BeliefKey | None] = None
    """The belief that must still be open for `visual` to be asked."""

    def visual_effects(self, f: F, rule: int) -> tuple[Effect, ...]:
        """What a yes to a single concrete board moves."""
        return (Effect(rule, *self.key(f), SINGLE_BOARD),)

    def picture_effects(self, f: F, rule: int, free: frozenset[str]) -> tuple[Effect, ...]:
        """What a yes to a verification picture says of `f`'s belief."""
        return (Effect(rule, *self.key(f)),)

    def slot(self, f: F) -> str:
        """The learned policy's catalogue slot (`observation.SLOTS`) of a single question."""
        return self.component

    def label(self, f: F) -> str:
        """The kind as the scripted policies name it."""
        return self.name

    # -- words ---------------------------------------------------------------------
    def clause(self, spec: GameSpec, f: F, mine: str) -> str:
        """`f` as a clause of "If ..., do I still win?" (`mine`: what moves, named)."""
        raise NotImplementedError(f"{self.name} has no clause")

    def joined(self, clause: str) -> str:
        """The clause after another that named what moves (now "them")."""
        return clause

    def sentence(self, spec: GameSpec, f: F, mine: str, alone: bool) -> Sentence | None:
        """The question's own words when `f` leads it (None: its clauses joined)."""
        return None

    # -- the tree and the summary ---------------------------------------------------
    def how(self, base: Pattern, member: Pattern, rows: int, cols: int) -> str | None:
        """How a member of a rule's closure comes from its base, as the tree says it."""
        return None

    def meaning(self, position: str) -> str | None:
        """A believed position in words (the knowledge summary)."""
        return self.meanings.get(position)
