"""The store bench runs and reports every figure the README and `--json` promise."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from showme.service.store.bench import main, run_store_bench


def test_the_bench_reports_every_figure(tmp_path: Path) -> None:
    result = run_store_bench(lengths=(300, 600), append_exchanges=60, workdir=tmp_path)
    for key in ("exchanges_per_s_full", "exchanges_per_s_normal", "replay_events_per_s"):
        assert result[key] > 0
    for sync in ("full", "normal"):
        assert result[f"raw_sqlite3_exchanges_per_s_{sync}"] > 0
        assert result[f"store_over_raw_{sync}"] > 0
    assert result["events_per_exchange"] == 5
    assert set(result["resume_ms"]) == set(result["resume_ms_no_snapshot"]) == {"300", "600"}


def test_the_bench_prints_one_json_object(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--json", "--lengths", "100"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert set(printed["resume_ms"]) == {"100"}
