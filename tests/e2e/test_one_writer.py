"""Only dialogd writes a store it serves: an in-process teacher, an import and a second
dialogd on the same store each refuse in one line and write nothing."""

from __future__ import annotations

import subprocess
from pathlib import Path

from conftest import Processes

from showme.bus import Bus, wait_alive
from showme.service.store import open_store
from showme.stack import dialogd_cmd, showme_cmd


def _one_line_refusal(cmd: list[str]) -> str:
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    return lines[0]


def test_nobody_writes_behind_a_serving_dialogd(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'served.db'}"
    procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    teach = showme_cmd(
        "teach", "--in-process", "--learner", "ada", "--db", db, "--policy", "best",
    )  # fmt: skip
    assert "serves this store" in _one_line_refusal(teach)
    log = tmp_path / "other.jsonl"
    log.write_text("")
    assert "serves this store" in _one_line_refusal(showme_cmd("import", str(log), "--db", db))
    second = dialogd_cmd(procs.port + 1, "--no-robot", "--db", db)
    assert "already serves this store" in _one_line_refusal(second)
    store = open_store(db)
    assert store.read_all() == []  # nothing was written by any of them
    store.close()


def test_a_killed_dialogd_frees_its_store_at_once(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'freed.db'}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    procs.stop(dialogd, 9)
    teach = subprocess.run(
        showme_cmd("teach", "--in-process", "--learner", "ada", "--db", db, "--json"),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert teach.returncode == 0, teach.stderr
