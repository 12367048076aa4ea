"""`showme bench load` on a few teachers: every session finishes, and the sockets are
those of client mode (each teacher and the bench's own client one connection to dialogd,
two sockets each on loopback)."""

from __future__ import annotations

import json
import subprocess

from showme.stack import showme_cmd

TEACHERS = 3


def test_bench_load_reports_every_session_finished_over_one_connection_each() -> None:
    run = subprocess.run(
        showme_cmd("bench", "load", "--teachers", str(TEACHERS), "--json"),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.stdout, run.stderr
    figures = json.loads(run.stdout)
    said = json.dumps(figures) + run.stderr
    assert figures["sessions_started"] == figures["sessions_finished"] == TEACHERS, said
    assert figures["teachers_failed"] == 0, said
    assert figures["turns"] > 0 and figures["round_trip_ms_p50"] > 0, said
    assert figures["dialogd_work_ms_p99"] is not None, said
    assert 2 <= figures["established_sockets_peak"] <= 2 * (TEACHERS + 1), said
