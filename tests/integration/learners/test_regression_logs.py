"""The recorded logs of tests/data replay exactly through the current code.

A failure prints the first divergence (session, turn, expected, got). When the change is
intended, re-record: `python tools/regressions.py tests/data`.
"""

from pathlib import Path

import pytest
from regressions import CASES

from showme.service.dialog.replay import check_log
from showme.service.sessions.policy_file import shipped_policies
from showme.service.store import open_store
from showme.service.store.jsonl import import_jsonl, parse_jsonl
from showme.service.store.rows import decode_record

DATA = Path(__file__).resolve().parents[2] / "data"


@pytest.mark.parametrize("case", [c.name for c in CASES])
def test_recorded_log_replays_exactly(case: str) -> None:
    path = DATA / f"{case}.jsonl"
    records = parse_jsonl(path.read_text().splitlines(), str(path))
    events = [decode_record(r) for r in records]
    divergence = check_log(events, shipped_policies())
    assert divergence is None, f"{path.name}: {divergence}"


def test_logs_cover_what_the_suite_promises() -> None:
    names = {c.name for c in CASES}
    assert {"paper-example", "noisy-semi-random-connect4", "resumed-twice-connect4"} <= names
    assert {c.game for c in CASES if c.policy == "best"} == {
        "connect4",
        "tictactoe",
        "gobblet",
        "quarto",
        "connect4-straight",  # a variant, with the simulated teacher and the yes-sayer
    }
    assert {c.teacher for c in CASES} == {"sim", "yes"}
    resumed = (DATA / "resumed-twice-connect4.jsonl").read_text()
    assert resumed.count('"SessionResumed"') == 2


def test_logs_import_into_a_fresh_store(tmp_path: Path) -> None:
    store = open_store(f"sqlite:///{tmp_path / 'fresh.db'}")
    for case in CASES:
        assert import_jsonl(store, DATA / f"{case.name}.jsonl") > 0
    assert len(store.sessions()) == len(CASES)
    store.close()
