"""The third-party teacher of examples/ (zenoh and json only) against a real dialogd: it
must carry a session to its end, and what it taught must be in the store as it says."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

from conftest import Processes

from showme.bus import Bus, wait_alive
from showme.schema.events import RuleInitialized, SessionFinished, TurnExchanged
from showme.schema.wire import ListSessions, ReadStream, SessionList, StreamEvents

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "minimal_teacher.py"
STANDARD = set(sys.stdlib_module_names)


def test_the_example_imports_nothing_of_showme() -> None:
    tree = ast.parse(EXAMPLE.read_text())
    imported = {
        alias.name.split(".")[0]
        for node in ast.walk(tree)
        if isinstance(node, ast.Import)
        for alias in node.names
    } | {
        (node.module or "").split(".")[0]
        for node in ast.walk(tree)
        if isinstance(node, ast.ImportFrom) and node.level == 0
    }
    assert imported - STANDARD == {"zenoh"}, imported


def test_the_minimal_teacher_finishes_a_session(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    procs.dialogd("--no-robot", "--db", str(tmp_path / "events.db"))
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    run = subprocess.run(
        [sys.executable, str(EXAMPLE), "--connect", procs.endpoint, "--learner", "third"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    said = json.loads(run.stdout)
    assert said["status"] == "finished"

    sessions = client.expect(
        client.keys.dialogd("list"), ListSessions(learner="third"), SessionList
    )
    assert [(s.session_id, s.status) for s in sessions.sessions] == [
        (said["session_id"], "finished")
    ]
    events = client.expect(
        client.keys.dialogd("stream"), ReadStream(learner="third"), StreamEvents
    ).events
    exchanges = [e for e in events if isinstance(e, TurnExchanged)]
    assert len(exchanges) == said["answered"]
    assert [e.teacher.act.type for e in exchanges][:2] == ["TeacherStart", "Inform"]
    assert exchanges[-1].teacher.act.type == "TeacherFinish"
    rules = [e for e in events if isinstance(e, RuleInitialized)]
    assert [(r.player, tuple(c for c, _ in r.pattern)) for r in rules] == [(1, (0, 1, 2))]
    assert isinstance(events[-1], SessionFinished)
