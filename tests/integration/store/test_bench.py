"""The store bench runs and reports every figure docs/performance.md and `--json` promise."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import pytest
from synthetic import exchange, fold_beliefs, initial_beliefs, session_started

from showme.clients.bench.store_figures import run_store_bench
from showme.clients.bench.store_logs import LearnerFold, build_log, resume_ms
from showme.clients.cli import main

SYNTHETIC: LearnerFold[Any] = LearnerFold("synthetic", initial_beliefs(), fold_beliefs, dict, dict)


@pytest.mark.slow
def test_the_bench_reports_every_figure(tmp_path: Path) -> None:
    result = run_store_bench(
        learner=SYNTHETIC,
        make_exchange=exchange,
        make_start=session_started,
        lengths=(300, 600),
        append_exchanges=60,
        workdir=tmp_path,
    )
    for key in ("exchanges_per_s_full", "exchanges_per_s_normal", "replay_events_per_s"):
        assert result[key] > 0
    for sync in ("full", "normal"):
        assert result[f"raw_sqlite3_exchanges_per_s_{sync}"] > 0
        assert result[f"store_over_raw_{sync}"] > 0
    assert result["events_per_exchange"] == 5
    assert set(result["resume_ms"]) == set(result["resume_ms_no_snapshot"]) == {"300", "600"}
    assert set(result["raw_sqlite3_resume_ms"]) == set(result["resume_times_raw"]) == {"300", "600"}
    assert result["raw_sqlite3_read_events_per_s"] > 0 and result["read_store_over_raw"] > 0


def test_a_resume_that_skips_the_snapshot_is_no_figure(tmp_path: Path) -> None:
    """A learner whose reader expects another state format than its writer stamped (the
    snapshot is then ignored, and everything folded) makes the bench fail, not report."""
    skewed = LearnerFold("skewed", initial_beliefs(), fold_beliefs, dict, dict, state_version=2)
    reader = dataclasses.replace(skewed, state_version=3)
    url = f"sqlite:///{tmp_path / 'log.db'}"
    build_log(url, "bench-600", 600, 100, skewed, session_started, exchange)
    assert resume_ms(url, "bench-600", skewed, snapshot=True) > 0
    with pytest.raises(RuntimeError, match="used no snapshot"):
        resume_ms(url, "bench-600", reader, snapshot=True)


@pytest.mark.slow
def test_the_bench_prints_one_json_object(capsys: pytest.CaptureFixture[str]) -> None:
    """The real learner, and dialogd's resume through the daemon's code path."""
    assert main(["bench", "store", "--json", "--lengths", "300", "--exchanges", "30"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert set(printed["resume_ms"]) == set(printed["dialogd_resume_ms"]) == {"300"}
    assert printed["dialogd_resume_ms"]["300"] > 0
