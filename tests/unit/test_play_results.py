"""Recorded games replay to the result they record, judged by a k-in-a-row scan written
here (not the referee's), and the robot's knowledge shows at the board."""

from __future__ import annotations

import json

import pytest

from showme.clients.cli.main import main
from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.clients.referee.reference import reference_predicate
from showme.schema.game import game_spec
from showme.service.knowledge.draws import SeededDraws
from showme.service.play.learned import learned_predicate
from showme.service.play.position import MoveRules, Position
from showme.service.play.search import Search

LENGTH = {"connect4": 4, "tictactoe": 3}


def _has_line(grid: dict[tuple[int, int], str], mark: str, rows: int, cols: int, k: int) -> bool:
    for row in range(rows):
        for col in range(cols):
            for d_row, d_col in ((0, 1), (1, 0), (1, 1), (1, -1)):
                cells = [(row + i * d_row, col + i * d_col) for i in range(k)]
                if all(grid.get(c) == mark for c in cells):
                    return True
    return False


def _replayed_result(game: str, record: dict[str, object]) -> str:
    spec = game_spec(game)
    grid: dict[tuple[int, int], str] = {}
    moves = record["moves"]
    assert isinstance(moves, list)
    robot_first = record["robot_first"]
    for ply, move in enumerate(moves):
        mark = "YR"[ply % 2] if game == "connect4" else "XO"[ply % 2]
        if game == "connect4":
            row = sum(1 for (_, c) in grid if c == move)
            cell = (row, move)
        else:
            cell = divmod(move, 3)
        assert cell not in grid and 0 <= cell[0] < spec.rows and 0 <= cell[1] < spec.cols
        grid[cell] = mark
        if _has_line(grid, mark, spec.rows, spec.cols, LENGTH[game]):
            assert ply == len(moves) - 1, "the game went on after a win"
            robot_moved = (ply % 2 == 0) == robot_first
            return "robot" if robot_moved else "opponent"
    assert len(grid) == spec.cells, "a draw before the board was full"
    return "draw"


@pytest.mark.slow
@pytest.mark.parametrize(
    ("game", "policy", "opponent"),
    [
        ("connect4", "best", "random"),
        ("connect4", "scripted", "reference"),
        ("tictactoe", "visual", "reference"),
        ("tictactoe", "best", "random"),
    ],
)
def test_recorded_results_agree_with_the_true_rules(
    game: str, policy: str, opponent: str, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["play", "--game", game, "--policy", policy, "--seed", "2", "--opponent", opponent]
    assert main([*argv, "--games", "6", "--depth", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {
        "game", "games", "wins", "draws", "losses", "score", "illegal_moves",
        "move_ms_median", "records",
    }  # fmt: skip
    assert out["games"] == 6 and out["illegal_moves"] == 0
    assert [r["robot_first"] for r in out["records"]] == [True, False] * 3
    results = [_replayed_result(game, r) for r in out["records"]]
    assert results == [r["result"] for r in out["records"]]
    assert out["wins"] == results.count("robot") and out["losses"] == results.count("opponent")
    assert out["score"] == (results.count("robot") + results.count("draw") / 2) / 6


def _after(rules: MoveRules, columns: list[int]) -> Position:
    pos = rules.initial()
    for col in columns:
        move = next(m for m in rules.moves(pos) if m[0] % rules.cols == col)
        pos = rules.play(pos, move)
    return pos


#: Yellow to move; red has three on the rising diagonal (1,1), (2,2), (3,3) and takes
#: (0,0) next: a diagonal the paper's demonstrations never taught.
DIAGONAL_THREAT = [1, 1, 2, 3, 2, 6, 3, 2, 3, 3]


def test_a_robot_that_lacks_the_diagonals_loses_to_one_it_cannot_see() -> None:
    spec = game_spec("connect4")
    rules = MoveRules(spec)
    pos = _after(rules, DIAGONAL_THREAT)
    assert pos.to_move == 1
    truth = reference_predicate(spec, rules)
    demo = run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS).state
    full = run_session("connect4", "best", 1).state
    for depth in (2, 4):
        blind = Search(rules, learned_predicate(demo, rules), depth).choose(pos, SeededDraws(0))
        sighted = Search(rules, learned_predicate(full, rules), depth).choose(pos, SeededDraws(0))
        assert sighted[0] == 0, "full knowledge blocks the diagonal"
        assert blind[0] != 0
        after = rules.play(pos, blind)
        reply = Search(rules, truth, depth).choose(after, SeededDraws(0))
        assert reply[0] == 0
        assert truth.winner_after(rules.play(after, reply), 2, 0) == 2


def test_full_knowledge_is_the_true_rules_at_the_board() -> None:
    for game in ("connect4", "tictactoe", "gobblet", "quarto"):
        spec = game_spec(game)
        rules = MoveRules(spec)
        learned = learned_predicate(run_session(game, "best", 1).state, rules)
        truth = reference_predicate(spec, rules)
        assert {p: set(c) for p, c in learned.patterns.items()} == {
            p: set(c) for p, c in truth.patterns.items()
        }, game
        assert not learned.ordered


@pytest.mark.slow
def test_eval_judges_learning_by_play(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["eval", "--game", "connect4", "--episodes", "2", "--seed", "1"]
    assert main([*argv, "--play", "20", "--depth", "2", "--json"]) == 0
    rows = {r["policy"]: r for r in json.loads(capsys.readouterr().out)}
    assert set(rows) == {"best", "semi-random", "visual", "learned"}
    # Full knowledge plays the reference even; one kind of line loses to it.
    assert rows["best"]["play_score"] >= 0.35
    assert rows["visual"]["play_score"] < rows["best"]["play_score"]
    assert main([*argv, "--json"]) == 0
    assert all("play_score" not in r for r in json.loads(capsys.readouterr().out))
    assert main([*argv, "--policy", "learned,best", "--json"]) == 0  # the order asked for
    assert [r["policy"] for r in json.loads(capsys.readouterr().out)] == ["learned", "best"]
