"""Numbers a command line takes, checked as they are parsed: a value out of range is one
line naming the option and what it takes (exit 2, from `OneLineParser`), before anything
starts, rather than a traceback from deep inside a session."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path


def at_least(lowest: int) -> Callable[[str], int]:
    """An integer no smaller than `lowest` (episodes, games, depths, turn limits)."""

    def check(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < lowest:
            raise argparse.ArgumentTypeError(f"{value} is below {lowest}: give {lowest} or more")
        return value

    return check


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def probability(text: str) -> float:
    """A probability, 0 to 1 (a teacher's noise)."""
    value = _number(text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"{value:g} is not a probability: give 0 to 1")
    return value


def confidence(text: str) -> float:
    """P_u, the confidence in an answer: above 0 (an answer that counts for nothing would
    leave every belief where it was) and at most 1."""
    value = _number(text)
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f"{value:g} is out of range: give more than 0, up to 1")
    return value


def existing_file(text: str) -> Path:
    """A file to read (a log to import or replay): one that is not there is said at once."""
    path = Path(text)
    if not path.is_file():
        raise argparse.ArgumentTypeError(f"{text}: no such file")
    return path
