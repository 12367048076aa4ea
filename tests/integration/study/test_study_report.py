"""`showme study report`: each condition's figures from the sessions recorded for the study,
checked against the raw log (JSON Lines parsed here) and the exported sessions table."""

from __future__ import annotations

import json
from pathlib import Path
from statistics import mean
from typing import Any

import pandas as pd
import pytest

from showme.clients.cli import main
from showme.clients.study.assignment import assign
from showme.clients.study.study_file import load_study
from tests.integration.study.teaching import teach_planned, teach_tagged


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    root = tmp_path_factory.mktemp("report")
    db = f"sqlite:///{root / 'study.db'}"
    study_file = root / "study.toml"
    assert main(["study", "init", str(study_file)]) == 0
    study = load_study(study_file)
    plans = assign(study)
    for plan in plans[:4]:  # the first game of four participants, as serve will start it
        teach_planned(db, study, plan, 0)
    teach_tagged(db, "other-p01-1", "p01", "best", study="other")  # another study's
    assert main(["export", "--db", db, "--all", "-o", str(root / "all.jsonl")]) == 0
    assert main(["export", "--db", db, "--all", "--format", "csv", "-o", str(root / "t")]) == 0
    assert main(["export", "--db", db, "--all", "--format", "parquet", "-o", str(root / "p")]) == 0
    log = [json.loads(line) for line in (root / "all.jsonl").read_text().splitlines()]
    return {"root": root, "db": db, "file": study_file, "log": log, "study": study, "plans": plans}


def _report(recorded: dict[str, Any], capsys: pytest.CaptureFixture[str], *extra: str) -> Any:
    capsys.readouterr()
    argv = ["study", "report", str(recorded["file"]), "--db", recorded["db"], "--json", *extra]
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_each_condition_counts_its_own_sessions_and_turns(
    recorded: dict[str, Any], capsys: pytest.CaptureFixture[str]
) -> None:
    report = _report(recorded, capsys)
    by_condition = {row["condition"]: row for row in report["conditions"]}
    assert list(by_condition) == ["best", "random"]
    starts = {
        e["session_id"]: e["payload"]["params"]
        for e in recorded["log"]
        if e["type"] == "SessionStarted" and e["payload"]["params"].get("study") == "pilot"
    }
    for condition, row in by_condition.items():
        sessions = [s for s, p in starts.items() if p["condition"] == condition]
        assert row["sessions"] == len(sessions) == 2 and row["participants"] == 2
        turns = [
            sum(
                1
                for e in recorded["log"]
                if e["session_id"] == s
                and e["type"] == "TurnExchanged"
                and e["payload"]["agent"]["act"]["type"] not in ("Start", "Finish")
            )
            for s in sessions
        ]
        assert row["turns_mean"] == pytest.approx(mean(turns))
    table = pd.read_csv(recorded["root"] / "t" / "sessions.csv")
    mine = table[table["study"] == "pilot"]
    for condition, group in mine.groupby("condition"):
        row = by_condition[str(condition)]
        assert row["coverage_mean"] == pytest.approx(group["coverage"].mean())
        assert row["full_knowledge_rate"] == pytest.approx(group["full_knowledge"].mean())


def test_each_session_starts_as_its_participant_was_assigned(recorded: dict[str, Any]) -> None:
    study, plans = recorded["study"], {p.participant: p for p in recorded["plans"]}
    starts = [e["payload"] for e in recorded["log"] if e["type"] == "SessionStarted"]
    pilot = [s for s in starts if s["params"].get("study") == "pilot"]
    assert len(pilot) == 4
    for start in pilot:
        plan = plans[start["params"]["participant"]]
        condition = study.condition(plan.condition)
        assert start["params"]["condition"] == plan.condition
        assert start["learner"] == f"pilot-{plan.participant}-1"
        assert (start["game"], start["policy"]) == (plan.games[0], condition.policy)
        assert start["params"]["max_turns"] == condition.max_turns
        assert start["params"]["p_u"] == condition.p_u


@pytest.mark.parametrize("folder", ["t", "p"])
def test_the_exported_tables_give_the_same_figures(
    recorded: dict[str, Any], capsys: pytest.CaptureFixture[str], folder: str
) -> None:
    from_store = _report(recorded, capsys, "--by-game")["conditions"]
    tables = str(recorded["root"] / folder)
    from_tables = _report(recorded, capsys, "--by-game", "--tables", tables)["conditions"]
    for mine, theirs in zip(from_tables, from_store, strict=True):
        assert mine.keys() == theirs.keys()
        for key, value in theirs.items():
            assert mine[key] == (pytest.approx(value) if isinstance(value, float) else value)


def test_by_game_and_a_plot(recorded: dict[str, Any], capsys: pytest.CaptureFixture[str]) -> None:
    plot = recorded["root"] / "figures.png"
    report = _report(recorded, capsys, "--by-game", "-o", str(plot))
    assert sum(row["sessions"] for row in report["conditions"]) == 4
    assert {row["game"] for row in report["conditions"]} == {"connect4", "tictactoe"}
    assert plot.read_bytes().startswith(b"\x89PNG")


def test_the_table_and_its_errors(
    recorded: dict[str, Any], capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    capsys.readouterr()
    assert main(["study", "report", str(recorded["file"]), "--db", recorded["db"]]) == 0
    out = capsys.readouterr().out
    assert "study pilot: 4 sessions" in out and "semi-random" in out
    bad = ["study", "report", str(recorded["file"]), "--db", recorded["db"], "-o", "x.gif"]
    assert main(bad) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert main(["study", "report", str(tmp_path / "none.toml")]) == 2
    capsys.readouterr()
    assert main(["study", "report", str(recorded["file"]), "--tables", str(tmp_path)]) == 2
    assert "no sessions.parquet or sessions.csv" in capsys.readouterr().err
