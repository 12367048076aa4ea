"""A log recorded the default way replays: `showme teach` through dialogd and robotd's
PyBullet Baxter, whose camera reads every demonstration. The other recording paths (a
dialogd killed with SIGKILL, a teacher who quit and came back, in-process) replay in
test_reliability, test_terminal_teacher and the regression logs.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from conftest import export_and_replay

from showme.stack import showme_cmd


def test_a_session_taught_through_the_daemons_and_the_camera_replays(tmp_path: Path) -> None:
    db = f"sqlite:///{tmp_path / 'l3.db'}"
    teach = subprocess.run(
        showme_cmd(
            "teach", "--game", "connect4", "--teacher", "sim", "--policy", "best",
            "--seed", "3", "--learner", "b3", "--db", db, "--json",
        ),
        capture_output=True,
        text=True,
        timeout=300,
    )  # fmt: skip
    assert teach.returncode == 0, teach.stderr
    assert json.loads(teach.stdout)["knowledge"]["full_knowledge"]
    log = export_and_replay(db, "b3", tmp_path)
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    seen = [r for r in rows if r["type"] == "DemonstrationObserved"]
    assert seen and all(r["payload"]["source"] == "camera" for r in seen)
    exchanges = [r for r in rows if r["type"] == "TurnExchanged"]
    assert any(r["payload"]["observed_board"] for r in exchanges)  # the camera's reading

    first_belief = next(r for r in rows if r["type"] == "BeliefUpdated")
    first_belief["payload"]["after"]["p"] = 0.42  # a tampered belief value
    tampered = tmp_path / "tampered.jsonl"
    tampered.write_text("".join(json.dumps(r) + "\n" for r in rows))
    replay = subprocess.run(
        showme_cmd("replay", str(tampered)), capture_output=True, text=True, timeout=120
    )
    assert replay.returncode == 1
    assert "event BeliefUpdated" in replay.stdout and "after.p: expected 0.42, got 1.0" in (
        replay.stdout
    )
