"""The learned dialog policy: its environment, its shipped file, its training and how it
adapts to the teacher within a dialog. Knowledge is judged by the true rules."""

import dataclasses
import json
from collections.abc import Sequence
from pathlib import Path

import pytest
from gymnasium.utils.env_checker import check_env

from showme.clients.cli.main import main
from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.clients.training.dialog_env import HELD_OUT, TRAINING_GAMES, DialogEnv, TeacherDraw
from showme.clients.training.train_policy import (
    GROUP_GRID,
    batch_return,
    losing_conditions,
    paired_score,
    refine_grouping,
    train,
)
from showme.schema.acts import RequestInfo, RequestOtherPlayer
from showme.schema.events import BeliefValue, TurnExchanged
from showme.schema.game import builtin_games
from showme.service.dialog.actions import Candidate, prior_of
from showme.service.dialog.evidence import error_posterior
from showme.service.dialog.learned_policy import BEST, Params, PolicyFileError, decide
from showme.service.dialog.observation import GLOBAL_FEATURES, OBS_SIZE, SLOT_FEATURES, SLOTS
from showme.service.dialog.verification import verification
from showme.service.knowledge.learner import LearnerState
from showme.service.sessions.policy_file import read_params, shipped_params


def best_slot(vector: Sequence[float]) -> int:
    """The slot `best` picks in an observation (its pick is marked), 0 when it finishes."""
    g, w = len(GLOBAL_FEATURES), len(SLOT_FEATURES)
    pick = SLOT_FEATURES.index("best_pick")
    picked = [i for i in range(1, len(SLOTS)) if vector[g + i * w + pick] > 0.5]
    assert len(picked) <= 1
    return picked[0] if picked else 0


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
    total, done, vector = reward, False, obs.tolist()
    while not done:
        obs, reward, terminated, truncated, _ = env.step(best_slot(vector))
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


@pytest.mark.slow
@pytest.mark.parametrize(("game", "noise"), [("connect4-straight", 0.2), ("quarto", 0.1)])
def test_a_whole_episode_run_pays_what_its_steps_would(game: str, noise: float) -> None:
    """`run` (the learned policy's way through the environment) and `step` (a slot at a
    time) are two paths to one reward: `best` played both ways earns the same return."""
    draw = TeacherDraw("sim", noise)
    for seed in range(3):
        stepped = DialogEnv(games=((game, 1.0),), teacher=draw)
        obs, _ = stepped.reset(options={"seed": seed})
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = stepped.step(best_slot(obs.tolist()))
            total, done = total + reward, terminated or truncated
        ran = DialogEnv(games=((game, 1.0),), teacher=draw)
        ran.reset(options={"seed": seed})
        assert ran.run(lambda state: decide(state, BEST)) == pytest.approx(total)
        assert ran.state.turn == stepped.state.turn


def test_the_shipped_file_loads_and_an_old_one_is_refused(tmp_path: Path) -> None:
    assert isinstance(shipped_params(), Params)
    bad = tmp_path / "old.json"
    bad.write_text(json.dumps({"slots": ["finish"], "q_size": 3, "weights": [0, 0, 0]}))
    with pytest.raises(PolicyFileError, match="not a policy file"):
        read_params(bad)
    negative = tmp_path / "negative.json"
    raw = json.loads((Path(__file__).parents[2] / "service/dialog/learned_policy.json").read_text())
    raw["params"]["threshold"] = -1
    negative.write_text(json.dumps(raw))
    with pytest.raises(PolicyFileError, match="not negative"):
        read_params(negative)


@pytest.mark.slow
@pytest.mark.parametrize("game", sorted(builtin_games()))
def test_learned_runs_every_game(game: str) -> None:
    result = run_session(game, "learned", 1)
    report = knowledge_report(result.state)
    assert result.question_turns >= 1
    assert report["coverage"] > 0.0


@pytest.mark.slow
def test_training_is_reproducible_from_the_seed(tmp_path: Path) -> None:
    one, two = tmp_path / "one.json", tmp_path / "two.json"
    for path in (one, two):
        args = ["train-policy", "--episodes", "3", "--rounds", "2", "--validation", "2"]
        args += ["--refine", "4"]
        args += ["--population", "2"]
        assert main([*args, "--seed", "5", "-o", str(path), "--json"]) == 0
    assert one.read_bytes() == two.read_bytes()
    data = json.loads(one.read_text())
    assert data["held_out"] == HELD_OUT and len(data["curve"]) == 6  # the mean's, 2 x 3
    assert len(data["history"]) == 2 and set(data["params"]) == set(BEST.__dataclass_fields__)
    other = train(3, 6, rounds=2, validation=2, population=2, refine=4)
    assert other["curve"] != data["curve"]  # another seed, other episodes
    picture = tmp_path / "curve.png"
    assert main(["plot", "training", str(one), "-o", str(picture)]) == 0
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_training_on_two_workers_writes_what_one_writes() -> None:
    """The episodes go to worker processes; the result is the same, seed for seed."""
    settings = {"rounds": 2, "validation": 3, "population": 2, "refine": 4}
    assert train(3, 8, workers=2, **settings) == train(3, 8, workers=1, **settings)


@pytest.mark.slow
def test_the_grouping_grid_plays_once_what_every_limit_would_play() -> None:
    """`refine_grouping` plays an episode once when the highest limit shows no grouped
    picture there: its scores must be those of playing every limit on every episode."""
    env = DialogEnv(games=(("tictactoe-4x4-straight", 1.0),), teacher=TeacherDraw("sim", 0.2))
    params = dataclasses.replace(shipped_params(), group_below=0.07)
    seeds = list(range(8))
    baseline = batch_return(env, BEST, seeds)
    refined, scores = refine_grouping(env, params, seeds, baseline)
    limits = sorted({*GROUP_GRID, 0.07})
    played = {}
    for g in limits:
        returns = batch_return(env, dataclasses.replace(params, group_below=g), seeds)
        played[g] = paired_score(returns, baseline)
    assert scores == {str(g): round(v, 5) for g, v in played.items()}
    top = max(played.values())
    assert refined.group_below == min(g for g in limits if round(played[g], 9) == round(top, 9))
    assert len(set(played.values())) > 1  # the seeds do group: the shortcut was exercised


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


@pytest.mark.slow
@pytest.mark.parametrize("game", ["connect4", "tictactoe"])
def test_a_teacher_who_contradicts_themselves_is_asked_again_and_a_reliable_one_is_not(
    game: str,
) -> None:
    """Against the oracle the robot never asks a thing twice; against the same oracle
    answering wrongly one time in five it checks what it heard."""
    assert _asked_again(game, 0.0, range(8)) == 0.0
    assert _asked_again(game, 0.2, range(8)) > 0.0


@pytest.mark.parametrize(("game", "noise"), [("connect4", 0.2), ("quarto", 0.1)])
def test_best_is_a_member_of_the_learned_family_and_its_pick_is_in_the_observation(
    game: str, noise: float
) -> None:
    """The search starts from `best` and falls back to it: `BEST` must ask exactly what
    `best` asks, pictures included, and the environment's observation must mark that pick
    (the slot interface an agent learns on carries best's own choice)."""
    for seed in range(3):
        env = DialogEnv(games=((game, 1.0),), teacher=TeacherDraw("sim", noise))
        obs, _ = env.reset(options={"seed": seed})
        asked, done = [], False
        while not done:
            slot = best_slot(obs.tolist())
            candidate = env.candidate(slot)
            mine = decide(env.state, BEST)
            assert (mine.act.formal() if mine else None) == (
                candidate.act.formal() if candidate else None
            )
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


@pytest.mark.slow
def test_the_error_estimate_falls_with_clean_answers_and_rises_with_contradictions() -> None:
    """The adaptation itself, on real dialogs: against the oracle every answer heard is
    evidence of reliability; a contradiction is evidence of an error."""
    params = Params(prior_error=0.1, prior_answers=10.0, threshold=0.01, turn_cost=0.3)
    assert params.error(LearnerState()) == pytest.approx(0.1, abs=0.005)
    for seed in range(4):
        reliable = run_session("connect4", "best", seed).state
        assert params.error(reliable) < 0.1
    contradicted = [run_session("connect4", "best", seed, noise=0.2).state for seed in range(12)]
    seen = [
        s for s in contradicted if any(v.yes and v.no for r in s.rules for v in r.beliefs.values())
    ]
    assert seen, "a teacher wrong one time in five contradicts themselves in 12 sessions"
    assert all(
        params.error(s) > params.error(run_session("connect4", "best", 0).state) for s in seen
    )
    assert BEST.error(seen[0]) == BEST.error(LearnerState()) == pytest.approx(0.1)


@pytest.mark.slow
def test_the_estimate_of_a_teacher_wrong_one_time_in_five_is_not_below_bests() -> None:
    """An estimate that counted contradictions would miss a teacher who errs where
    nothing is asked twice (such a teacher contradicts nobody: quarto-squares at noise 0.2,
    seed 7, would read as 4 % after 190 questions). The posterior reads every answer
    against the robot's prior;
    over long noisy dialogs it stays above `best`'s assumed one answer in ten, and after
    clean ones below it."""
    params = Params(prior_error=0.1, prior_answers=20.0, threshold=0.01, turn_cost=0.3)
    noisy = [run_session("quarto-squares", "best", seed, noise=0.2).state for seed in range(6, 9)]
    assert all(params.error(s) > 0.1 for s in noisy)
    clean = [run_session("quarto-squares", "best", seed).state for seed in range(6, 9)]
    assert all(params.error(s) < 0.1 for s in clean)


def test_the_estimate_is_the_posterior_mean_worked_out_apart() -> None:
    """A second reading of `error_posterior`: one belief with a 0.8 prior heard yes once and
    no once, under a flat prior (a Beta(1, 1), `prior_answers` 2), integrated by the midpoint
    rule on its own grid over the same range."""
    state = run_session("tictactoe", "best", 1).state
    rule = state.rules[0]
    key = next(k for k, v in rule.beliefs.items() if k[0] != "coordinate" and (v.yes or v.no))
    one = dataclasses.replace(
        state,
        rules=(rule.with_belief(*key, BeliefValue(yes=1, no=1)), *state.rules[1:]),
    )
    others = [
        (prior_of(one, *k), v.yes, v.no)
        for r in one.rules
        for k, v in r.beliefs.items()
        if k[0] != "coordinate" and (v.yes or v.no)
    ]
    low, high, n = 0.0025, 0.45, 20_000
    num = den = 0.0
    for i in range(n):
        e = low + (high - low) * (i + 0.5) / n
        like = 1.0
        for p, yes, no in others:
            like *= p * (1 - e) ** yes * e**no + (1 - p) * e**yes * (1 - e) ** no
        num, den = num + e * like, den + like
    assert error_posterior(one, 0.5, 2.0) == pytest.approx(num / den, abs=2e-3)


def _pictures(game: str, policy: str, seed: int, noise: float = 0.0) -> int:
    result = run_session(game, policy, seed, noise=noise)
    return sum(
        isinstance(e, TurnExchanged)
        and isinstance(e.agent.act, RequestInfo)
        and e.agent.act.visual
        and e.agent.act.win_value is True
        for e in result.events
    )


def test_the_shipped_policy_shows_a_reliable_teacher_fewer_pictures_than_best() -> None:
    """The held-out variant with the oracle: every picture agrees, so each is a turn
    wasted; what the policy learned saves some of them (and knowledge is checked by the
    table, `make bench-learn`)."""
    mine = [_pictures(HELD_OUT, "learned", seed) for seed in range(4)]
    theirs = [_pictures(HELD_OUT, "best", seed) for seed in range(4)]
    assert all(a <= b for a, b in zip(mine, theirs, strict=True)) and sum(mine) < sum(theirs)


def _played(game: str, noise: float, seed: int, params: Params) -> tuple[float, int, object]:
    env = DialogEnv(games=((game, 1.0),), teacher=TeacherDraw("sim", noise))
    env.reset(options={"seed": seed})
    paid = env.run(lambda state: decide(state, params))
    return paid, env.state.turn, sorted(env.state.asked)


@pytest.mark.slow
@pytest.mark.parametrize(("game", "noise"), [("connect4-straight", 0.0), ("connect4", 0.1)])
def test_the_floor_keeps_bests_checks_under_a_trusting_estimate(game: str, noise: float) -> None:
    """A policy that takes its teacher for almost infallible shows none of `best`'s
    pictures; with the floor at stake 0 it shows every one of them, and so asks what `best`
    asks (the floor judges a belief with `best`'s own doubt, whatever the estimate)."""
    trusting = dataclasses.replace(BEST, prior_error=1e-4)
    floored = dataclasses.replace(trusting, keep_stake=0.0)
    fewer = 0
    for seed in range(4):
        theirs = _played(game, noise, seed, BEST)
        assert _played(game, noise, seed, floored) == theirs
        fewer += _played(game, noise, seed, trusting)[1] < theirs[1]
    assert fewer >= 1


def test_a_loss_weighs_more_than_a_gain_and_a_steady_loss_blocks_shipping() -> None:
    """The training's score against `best` (`paired_score`) and its shipping rule
    (`losing_conditions`), on numbers worked out by hand."""
    baseline = [3.0, 3.0, 3.0, 3.0]
    assert paired_score(baseline, baseline) == 0.0
    # +0.1 on three episodes, -0.1 on one: a mean of +0.05, a score of (0.3 - 1.0) / 4.
    assert paired_score([3.1, 3.1, 3.1, 2.9], baseline) == pytest.approx(-0.175)
    conditions = ["quarto noise 0.2", "quarto noise 0.2", "tictactoe noise 0", "gomoku yes"]
    # quarto at 0.2 loses on both episodes (mean -0.5, beyond its standard error of 0);
    # tictactoe gains; gomoku loses on its only episode.
    losing = losing_conditions(conditions, [2.5, 2.5, 3.2, 2.99], baseline)
    assert losing == {"quarto noise 0.2": -0.5, "gomoku yes": -0.01}
    # One loss among gains of the same condition is within its standard error.
    assert losing_conditions(["c"] * 3, [3.1, 3.1, 2.8], [3.0] * 3) == {}


def test_a_file_written_for_the_counted_estimate_is_refused_in_one_line(tmp_path: Path) -> None:
    """A file that weighs contradictions and surprises is of another estimate; read now, its numbers
    would mean another estimate, so it is refused and says what to do."""
    raw = json.loads((Path(__file__).parents[2] / "service/dialog/learned_policy.json").read_text())
    raw["params"] |= {"per_contradiction": 0.45, "per_surprise": 0.0}
    old = tmp_path / "counted.json"
    old.write_text(json.dumps(raw))
    with pytest.raises(PolicyFileError, match=r"per_contradiction.*train it again"):
        read_params(old)


@pytest.mark.slow
@pytest.mark.parametrize("noise", [0.1, 0.2])
def test_the_shipped_policy_keeps_bests_knowledge_on_the_held_out_variant_in_fewer_turns(
    noise: float,
) -> None:
    """The held-out variant with a teacher who errs: the teacher's mistakes are common to
    both policies (drawn per question), so the comparison is seed by seed. Judged by the
    true rules: no seed ends knowing less than `best` does, and all together ask fewer."""
    mine_turns = theirs_turns = 0
    for seed in range(20):  # six were too few: the saving is 0.5-0.8 turns a session
        mine = run_session(HELD_OUT, "learned", seed, noise=noise)
        theirs = run_session(HELD_OUT, "best", seed, noise=noise)
        a, b = knowledge_report(mine.state), knowledge_report(theirs.state)
        assert a["coverage"] >= b["coverage"] and a["precision"] >= b["precision"], seed
        mine_turns += mine.question_turns
        theirs_turns += theirs.question_turns
    assert mine_turns < theirs_turns


@pytest.mark.slow
@pytest.mark.parametrize(
    ("game", "noise"),
    [("connect4-straight", 0.1), ("gomoku", 0.2), ("quarto-squares", 0.2), ("tictactoe", 0.2)],
)
def test_the_shipped_policy_shows_a_picture_wherever_best_would(game: str, noise: float) -> None:
    """The floor at 0, read in the dialog: in every state of `best`'s own noisy dialogs
    where `best` would show a picture before leaving the rule, the shipped policy shows
    one too (its own, or the grouped board), whatever it estimates of the teacher: a floor
    above 0 (0.244, say) fails this on quarto-squares, and loses precision there."""
    params = shipped_params()
    checked = 0
    for seed in range(3):
        env = DialogEnv(games=((game, 1.0),), teacher=TeacherDraw("sim", noise))
        env.reset(options={"seed": seed})

        def best_checking(state: LearnerState) -> Candidate | None:
            nonlocal checked
            if verification(state, BEST.doubt(state)) is not None:
                checked += 1
                assert verification(state, params.doubt(state)) is not None, state.turn
            return decide(state, BEST)

        env.run(best_checking)
    assert checked >= 3
