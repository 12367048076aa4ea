"""`showme export --format csv|parquet`: the study tables, read back with pandas and checked
against the raw event log (JSON Lines parsed here with `json`, not through showme)."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from showme.clients.cli import main
from showme.clients.cli.learners import teach_learner
from tests.integration.study.teaching import teach_tagged

DATA = Path(__file__).parents[2] / "data"
#: What each teacher act says to the claim, written apart from `answer_value`.
AFFIRMED = {"Affirm": True, "Negate": False}


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    root = tmp_path_factory.mktemp("export")
    db = f"sqlite:///{root / 'study.db'}"
    teach_tagged(db, "pilot-p1", "p1", "full")
    teach_tagged(db, "pilot-p2", "p2", "short", max_turns=1)
    teach_tagged(db, "pilot-p3", "p3", "noisy", noise=0.3)
    teach_learner("cy", "connect4", "best", 2, db=db, max_turns=1)  # no study: untagged
    teach_learner("cy", "connect4", "best", 2, db=db)
    assert main(["import", "--db", db, str(DATA / "resumed-twice-connect4.jsonl")]) == 0
    for fmt in ("csv", "parquet"):
        assert main(["export", "--db", db, "--all", "--format", fmt, "-o", str(root / fmt)]) == 0
    assert main(["export", "--db", db, "--all", "-o", str(root / "all.jsonl")]) == 0
    lines = (root / "all.jsonl").read_text().splitlines()
    return {"root": root, "db": db, "log": [json.loads(line) for line in lines]}


def _tables(root: Path, fmt: str) -> dict[str, pd.DataFrame]:
    read = pd.read_csv if fmt == "csv" else pd.read_parquet
    return {
        name: read(root / fmt / f"{name}.{fmt}") for name in ("exchanges", "beliefs", "sessions")
    }


@pytest.mark.parametrize("fmt", ["csv", "parquet"])
def test_one_row_per_exchange_with_its_words_as_logged(exported: dict[str, Any], fmt: str) -> None:
    log, exchanges = exported["log"], _tables(exported["root"], fmt)["exchanges"]
    turns = [e for e in log if e["type"] == "TurnExchanged"]
    assert len(exchanges) == len(turns)
    assert Counter(exchanges["session"]) == Counter(e["session_id"] for e in turns)
    by_key = {(e["session_id"], e["payload"]["turn"]): e["payload"] for e in turns}
    for row in exchanges.itertuples():
        payload = by_key[(row.session, row.turn)]
        assert row.question == payload["agent"]["nl"]
        assert row.answer == payload["teacher"]["nl"]
        assert row.question_kind == payload["agent"]["act"]["type"]
        act = payload["teacher"]["act"]
        expected = AFFIRMED.get(act["type"], act.get("value"))
        assert (None if pd.isna(row.affirmed) else bool(row.affirmed)) == expected
        assert row.answer_ms == pytest.approx(payload["timings"]["answer_ms"])
    assert set(exchanges["affirmed"].dropna()) == {True, False}  # the noisy teacher said no


@pytest.mark.parametrize("fmt", ["csv", "parquet"])
def test_participants_and_conditions_as_recorded(exported: dict[str, Any], fmt: str) -> None:
    log, tables = exported["log"], _tables(exported["root"], fmt)
    starts = {e["session_id"]: e["payload"]["params"] for e in log if e["type"] == "SessionStarted"}
    for name in ("exchanges", "sessions"):
        for row in tables[name].itertuples():
            recorded = starts[row.session].get("participant")
            assert (None if pd.isna(row.participant) else row.participant) == recorded
            assert (None if pd.isna(row.condition) else row.condition) == starts[row.session].get(
                "condition"
            )
    sessions = tables["sessions"].set_index("participant", drop=False)
    assert sessions.loc["p1", "condition"] == "full" and sessions.loc["p2", "max_turns"] == 1


@pytest.mark.parametrize("fmt", ["csv", "parquet"])
def test_one_row_per_session_with_knowledge_by_the_true_rules(
    exported: dict[str, Any], fmt: str
) -> None:
    log, tables = exported["log"], _tables(exported["root"], fmt)
    sessions = tables["sessions"].set_index("session")
    assert set(sessions.index) == {e["session_id"] for e in log if e["type"] == "SessionStarted"}
    for session, row in sessions.iterrows():
        mine = [e for e in log if e["session_id"] == session]
        questions = [
            e
            for e in mine
            if e["type"] == "TurnExchanged"
            and e["payload"]["agent"]["act"]["type"] not in ("Start", "Finish")
        ]
        assert row["turns"] == len(questions)
        first, last = (pd.Timestamp(mine[i]["recorded_at"]) for i in (0, -1))
        assert row["duration_s"] == pytest.approx((last - first).total_seconds())
        assert row["status"] == ("finished" if mine[-1]["type"] == "SessionFinished" else "running")
    by_participant = sessions.set_index("participant")
    # Connect Four's 69 lines of four on 6 x 7; one demonstration alone knows one of them.
    assert (sessions["true_patterns"] == 69).all()
    assert by_participant.loc["p1", "full_knowledge"] and by_participant.loc["p1", "coverage"] == 1
    assert by_participant.loc["p2", "turns"] == 1
    assert by_participant.loc["p2", "coverage"] == pytest.approx(1 / 69)
    assert not by_participant.loc["p2", "full_knowledge"]
    assert (sessions["precision"] <= 1).all()
    beliefs = tables["beliefs"]
    assert len(beliefs) == sum(e["type"] == "BeliefUpdated" for e in log)
    exchanges = tables["exchanges"]
    assert exchanges["beliefs_updated"].sum() == len(beliefs)


def test_one_session_alone_with_the_knowledge_its_learner_had_at_its_end(
    exported: dict[str, Any],
) -> None:
    root, log = exported["root"], exported["log"]
    first, second = [
        e["session_id"] for e in log if e["type"] == "SessionStarted" and e["stream_id"] == "cy"
    ]
    for session, coverage in ((first, 1 / 69), (second, 1.0)):
        out = root / f"only-{session}"
        argv = ["export", "--db", exported["db"], "--session", session, "--format", "csv"]
        assert main([*argv, "-o", str(out)]) == 0
        tables = {n: pd.read_csv(out / f"{n}.csv") for n in ("exchanges", "sessions", "beliefs")}
        assert all(set(t["session"]) == {session} for t in tables.values() if len(t))
        turns = [e for e in log if e["session_id"] == session and e["type"] == "TurnExchanged"]
        assert len(tables["exchanges"]) == len(turns)
        (row,) = tables["sessions"].itertuples()
        assert row.coverage == pytest.approx(coverage) and pd.isna(row.participant)
        started = next(e for e in log if e["session_id"] == session)["payload"]
        assert (None if pd.isna(row.resumed_from) else row.resumed_from) == started["resumed_from"]


def test_a_user_error_is_one_line_and_leaves_no_file(
    exported: dict[str, Any], capsys: pytest.CaptureFixture[str]
) -> None:
    root, db = exported["root"], exported["db"]
    capsys.readouterr()
    for argv in (
        ["--learner", "nobody", "--format", "csv", "-o", str(root / "none")],
        ["--session", "nothing", "--format", "parquet", "-o", str(root / "none")],
        ["--learner", "nobody", "-o", str(root / "none.jsonl")],
    ):
        assert main(["export", "--db", db, *argv]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and ("nobody" in err or "nothing" in err), err
    assert not (root / "none").exists() and not (root / "none.jsonl").exists()
    with pytest.raises(SystemExit) as bad_format:
        main(["export", "--db", db, "--all", "--format", "xlsx", "-o", str(root / "none")])
    assert bad_format.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (root / "none").exists()
