"""Many games, colours alternating, summarised as `showme play --json` prints them; and
the play score of `eval --play`."""

from __future__ import annotations

from dataclasses import dataclass, field
from statistics import median
from typing import Any

from showme.clients.referee.referee import GameRecord, play_game
from showme.clients.referee.reference import reference_player
from showme.schema.game import GameSpec
from showme.service.knowledge.learner import LearnerState
from showme.service.play.learned import learned_predicate
from showme.service.play.players import SearchPlayer
from showme.service.play.position import MoveRules


@dataclass
class MatchResult:
    game: str
    records: list[GameRecord] = field(default_factory=list)

    def count(self, result: str) -> int:
        return sum(r.result == result for r in self.records)

    @property
    def score(self) -> float:
        games = len(self.records)
        return (self.count("robot") + self.count("draw") / 2) / games if games else 0.0

    def as_json(self) -> dict[str, Any]:
        times = [ms for r in self.records for ms in r.robot_move_ms]
        return {
            "game": self.game,
            "games": len(self.records),
            "wins": self.count("robot"),
            "draws": self.count("draw"),
            "losses": self.count("opponent"),
            "score": self.score,
            "illegal_moves": sum(r.illegal == "robot" for r in self.records),
            "move_ms_median": median(times) if times else 0.0,
            "records": [r.as_json() for r in self.records],
        }


def play_score(
    spec: GameSpec, learners: list[LearnerState], games: int, depth: int, seed: int
) -> float:
    """Learning judged by play: `games` games against the reference at equal depth, the
    robot's colour alternating; game i is played by learner i modulo their number."""
    rules = MoveRules(spec)
    reference = reference_player(spec, depth)
    players: dict[int, SearchPlayer] = {}
    result = MatchResult(game=spec.name)
    for index in range(games):
        which = index % len(learners)
        if which not in players:
            predicate = learned_predicate(learners[which], rules)
            players[which] = SearchPlayer.of("robot", rules, predicate, depth)
        robot = players[which]
        result.records.append(
            play_game(
                spec,
                robot,
                reference,
                robot_first=index % 2 == 0,
                robot_predicate=robot.predicate,
                seed=seed,
                index=index,
            )
        )
    return result.score
