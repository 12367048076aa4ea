"""The words every kind's sentence is made of: a yes/no question and what its answers say.

`Sentence` carries the answers' polarity, so a kind says once whether a plain "yes" to its
words says that the boards win; `nl.choices` puts that with the question's claim.
"""

from __future__ import annotations

from dataclasses import dataclass

from showme.schema.game import GameSpec

_NUMBERS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


@dataclass(frozen=True)
class Sentence:
    """A yes/no question in words, and what its natural answers say.

    `yes_means_win`: a plain "yes" to these words says that the boards the question is about
    are wins ("do I still win?"); False where "yes" says that something *matters*, i.e. that
    some of those boards are not ("does the order matter?"). With the question's claim this
    fixes which answer affirms it (`choices`), for every kind alike."""

    text: str
    yes_says: str
    no_says: str
    yes_means_win: bool


def mine(spec: GameSpec, count: int | None) -> str:
    """What moves, named: "my four discs" (shared pieces: "these four pieces")."""
    number = "" if count is None else f"{_NUMBERS[count] if count < 10 else count} "
    owner = "my" if spec.owner_feature is not None else "these"
    return f"{owner} {number}{spec.piece_word}{'' if count == 1 else 's'}"


def steps(count: int, unit: str, forward: str, back: str) -> str:
    many = "" if abs(count) == 1 else "s"
    return f"{abs(count)} {unit}{many} {forward if count > 0 else back}"
