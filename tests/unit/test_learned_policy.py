"""The learned dialog policy: its environment, its shipped file, its training and how it
adapts to the teacher within a dialog. Knowledge is judged by the true rules."""

import json
from pathlib import Path

import pytest
from gymnasium.utils.env_checker import check_env

from showme.clients.cli.main import main
from showme.clients.simulated.dialog_env import HELD_OUT, TRAINING_GAMES, DialogEnv, TeacherDraw
from showme.clients.simulated.measure import knowledge_report
from showme.clients.simulated.sessions import run_session
from showme.clients.simulated.train_policy import train
from showme.schema.acts import RequestInfo, RequestOtherPlayer
from showme.schema.events import TurnExchanged
from showme.schema.game import builtin_games
from showme.service.dialog.learned_policy import (
    OBS_SIZE,
    SLOTS,
    PolicyFileError,
    choose,
    imitation_weights,
    read_weights,
    shipped_weights,
)


def test_the_dialog_environment_passes_gymnasiums_checker() -> None:
    env = DialogEnv(games=(("tictactoe", 1.0),))
    check_env(env, skip_render_check=True)


def test_an_episode_is_rewarded_by_the_true_rules() -> None:
    """A full dialog with the oracle ends with all four points of knowledge; a turn lost on
    a masked slot costs exactly the turn penalty and teaches nothing."""
    env = DialogEnv(games=(("tictactoe", 1.0),), teacher=TeacherDraw("sim", 0.0))
    obs, info = env.reset(seed=3)
    assert obs.shape == (OBS_SIZE,)
    masked = [i for i, ok in enumerate(info["action_mask"]) if not ok]
    obs, reward, terminated, _, _ = env.step(masked[0])
    assert reward == pytest.approx(-env.turn_penalty) and not terminated
    weights = shipped_weights()
    total, done, vector = reward, False, obs.tolist()
    while not done:
        obs, reward, terminated, truncated, _ = env.step(choose(vector, weights))
        vector, total, done = obs.tolist(), total + reward, terminated or truncated
    report = knowledge_report(env.state)
    assert report["full_knowledge"]
    assert 3.0 < total < 4.0  # four points, less the turns


def test_the_held_out_variant_is_never_drawn_in_training() -> None:
    assert HELD_OUT not in {g for g, _ in TRAINING_GAMES}
    env = DialogEnv()
    drawn = set()
    for seed in range(40):
        _, info = env.reset(seed=seed)
        drawn.add(info["game"])
    assert HELD_OUT not in drawn and len(drawn) >= 5


def test_the_shipped_file_loads_and_fits_the_catalogue(tmp_path: Path) -> None:
    assert len(shipped_weights()) > len(SLOTS)
    bad = tmp_path / "old.json"
    bad.write_text(json.dumps({"slots": ["finish"], "q_size": 3, "weights": [0, 0, 0]}))
    with pytest.raises(PolicyFileError):
        read_weights(bad)


@pytest.mark.parametrize("game", sorted(builtin_games()))
def test_learned_runs_every_game(game: str) -> None:
    result = run_session(game, "learned", 1)
    report = knowledge_report(result.state)
    assert result.question_turns >= 1
    assert report["coverage"] > 0.0


def test_training_is_reproducible_from_the_seed(tmp_path: Path) -> None:
    one, two = tmp_path / "one.json", tmp_path / "two.json"
    for path in (one, two):
        args = ["train-policy", "--episodes", "4", "--rounds", "2", "--validation", "2"]
        assert main([*args, "--seed", "5", "-o", str(path), "--json"]) == 0
    assert one.read_bytes() == two.read_bytes()
    data = json.loads(one.read_text())
    assert data["held_out"] == HELD_OUT and len(data["curve"]) == 4
    other = train(4, 6, rounds=2, validation=2)
    assert other["curve"] != data["curve"]  # another seed, other episodes
    picture = tmp_path / "curve.png"
    assert main(["plot", "training", str(one), "-o", str(picture)]) == 0
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _asked_again(game: str, noise: float, seeds: range) -> float:
    """Questions per session that ask about a rule what was already asked about it."""
    again = 0
    for seed in seeds:
        result = run_session(game, "learned", seed, noise=noise)
        heard: set[tuple[int, str]] = set()
        for event in result.events:
            act = event.agent.act if isinstance(event, TurnExchanged) else None
            if isinstance(act, RequestInfo | RequestOtherPlayer):
                key = (act.rule, act.formal())
                again += key in heard
                heard.add(key)
    return again / len(seeds)


@pytest.mark.parametrize("game", ["connect4", "tictactoe"])
def test_a_teacher_who_contradicts_themselves_is_asked_again_and_a_reliable_one_is_not(
    game: str,
) -> None:
    """Against the oracle the robot never asks a thing twice; against the same oracle
    answering wrongly one time in five it checks what it heard."""
    assert _asked_again(game, 0.0, range(8)) == 0.0
    assert _asked_again(game, 0.2, range(8)) > 0.0


@pytest.mark.parametrize(("game", "noise"), [("connect4", 0.2), ("quarto", 0.1)])
def test_the_imitation_weights_ask_exactly_what_best_asks(game: str, noise: float) -> None:
    """Training starts from `best` and falls back to it: the observation must carry best's
    own choice, its pictures included, for the imitation to be exact."""
    weights = imitation_weights()
    for seed in range(3):
        env = DialogEnv(games=((game, 1.0),), teacher=TeacherDraw("sim", noise))
        obs, _ = env.reset(options={"seed": seed})
        asked, done = [], False
        while not done:
            slot = choose(obs.tolist(), weights)
            candidate = env.candidate(slot)
            asked.append(candidate.act.formal() if candidate else "Finish()")
            obs, _, terminated, truncated, _ = env.step(slot)
            done = terminated or truncated
        session = run_session(game, "best", seed, noise=noise)
        spoken = [
            e.agent.act.formal()
            for e in session.events
            if isinstance(e, TurnExchanged) and e.agent.act.type != "Start"
        ]
        assert asked == spoken
