"""Teachers outlast a dialogd that stalls or dies: every command is asked again until it
is answered (a start twice starts one session), and a dialogd that stays gone is named
in one line. dialogd is stalled for real, with SIGSTOP: nothing it was sent is answered
until SIGCONT, so a reply a teacher waits for does not come in time."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pexpect
from conftest import Processes, export_and_replay, until

from showme.bus import Bus, wait_alive
from showme.clients.bench.load import established_sockets
from showme.schema.events import SessionFinished, SessionStarted
from showme.schema.wire import ReadStream, StreamEvents
from showme.stack import showme_cmd

TEACHERS = 3


def _stall_until(dialogd: subprocess.Popen[bytes], done: threading.Event) -> None:
    """Stop dialogd for 1.5 s, let it run for 0.1 s, again, until `done`: each stall is
    longer than the teachers' 1 s wait for a reply, shorter than Zenoh's 10 s link lease,
    and a window is shorter than a whole session (a fast dialogd finished a tic-tac-toe
    session inside a 0.3 s window, so no reply was ever late)."""
    while not done.is_set():
        os.kill(dialogd.pid, signal.SIGSTOP)
        done.wait(1.5)
        os.kill(dialogd.pid, signal.SIGCONT)
        time.sleep(0.1)


def test_teachers_finish_through_a_dialogd_that_keeps_stalling(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'events.db'}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    done = threading.Event()
    staller = threading.Thread(target=_stall_until, args=(dialogd, done), daemon=True)
    staller.start()
    argv = ["simteacher", "--connect", procs.endpoint, "--game", "connect4-straight",
            "--timeout", "1", "--give-up", "120", "--wait", "60", "--json"]  # fmt: skip
    teachers = [
        subprocess.Popen(
            showme_cmd(*argv, "--learner", f"t{index}", "--seed", str(index)),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for index in range(TEACHERS)
    ]
    try:
        results = [teacher.communicate(timeout=240) for teacher in teachers]
    finally:
        done.set()
        staller.join()
        for teacher in teachers:
            if teacher.poll() is None:
                teacher.kill()
    said = "".join(err for _out, err in results)
    assert [t.returncode for t in teachers] == [0] * TEACHERS, said
    assert "Traceback" not in said
    assert "asking again" in said  # replies were late, and the commands were asked again
    for index, (out, _err) in enumerate(results):
        assert json.loads(out)["turns"], out  # the session printed, as it ended
        events = client.expect(
            client.keys.dialogd("stream"), ReadStream(learner=f"t{index}"), StreamEvents
        ).events
        starts = [e for e in events if isinstance(e, SessionStarted)]
        assert len(starts) == 1, starts  # a start asked again started no second session
        ends = [e for e in events if isinstance(e, SessionFinished)]
        assert [e.session_id for e in ends] == [starts[0].session_id], ends
    export_and_replay(db, "t0", tmp_path)


def test_a_start_dialogd_answers_too_late_is_asked_again_and_starts_one_session(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    """With the default wait for a reply (30 s): dialogd stalls for 32 s while the start
    is on its way, longer than Zenoh's link lease too, so the teacher also sees it go
    and come back."""
    db = f"sqlite:///{tmp_path / 'events.db'}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    argv = ["simteacher", "--connect", procs.endpoint, "--learner", "late", "--game",
            "tictactoe", "--wait-robot", "4", "--json"]  # fmt: skip
    teacher = subprocess.Popen(showme_cmd(*argv), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)  # fmt: skip
    try:
        until(lambda: established_sockets([teacher.pid]) > 0, 60, "the teacher's connection")
        time.sleep(1.0)  # it has seen dialogd; it waits 4 s for a robotd that is not there
        os.kill(dialogd.pid, signal.SIGSTOP)
        time.sleep(32)  # the start is sent, and waits for a reply, in vain
        os.kill(dialogd.pid, signal.SIGCONT)
        out, err = teacher.communicate(timeout=180)
    finally:
        os.kill(dialogd.pid, signal.SIGCONT)
        if teacher.poll() is None:
            teacher.kill()
    assert teacher.returncode == 0, err
    assert json.loads(out)["turns"], out
    events = client.expect(
        client.keys.dialogd("stream"), ReadStream(learner="late"), StreamEvents, 30
    ).events
    starts = [e for e in events if isinstance(e, SessionStarted)]
    assert len(starts) == 1, starts


def test_a_teacher_whose_dialogd_is_gone_is_told_so_in_one_line(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'events.db'}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    argv = ["-m", "showme.clients.cli", "teacher", "--connect", procs.endpoint,
            "--learner", "p", "--game", "tictactoe", "--give-up", "3"]  # fmt: skip
    child = pexpect.spawn(sys.executable, argv, encoding="utf-8", timeout=30,
                          dimensions=(50, 160), env={"NO_COLOR": "1", "TERM": "dumb"})  # fmt: skip
    child.expect("press a key")
    procs.stop(dialogd, signal.SIGKILL)
    child.expect("dialogd went away")
    child.sendline("go")  # the answer finds no dialogd, for 3 s
    child.expect(r"showme: dialogd has not answered for 3 s: it is gone or stalled; "
                 r"the session waits in its store: "
                 r"go on with .*--session (s-[0-9a-f]+)")  # fmt: skip
    session = child.match.group(1)
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 1
    assert "Traceback" not in (child.before or "")
    procs.dialogd("--no-robot", "--db", db)  # what it committed is there to go on with
    again = pexpect.spawn(sys.executable, ["-m", "showme.clients.cli", "teacher", "--connect",
                          procs.endpoint, "--session", session], encoding="utf-8", timeout=30,
                          dimensions=(50, 160), env={"NO_COLOR": "1", "TERM": "dumb"})  # fmt: skip
    again.expect("press a key")
    again.close()
