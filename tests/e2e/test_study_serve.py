"""`showme study serve` end to end: a two-participant study, each participant teaching in
a Chromium context of their own through their link (the first closing their tab midway
and going on where they were), the second unable to open the first's learner, the
experimenter's page showing both, and `showme export --format parquet` read back with
pandas against the store dialogd wrote.

The daemons are the ones `study serve` starts itself (nothing else on the default
endpoint), so its stopping stops them too; the knowledge is judged by the tables' measure
against the true rules, not by the page.
"""

from __future__ import annotations

import csv
import http.client
import json
import re
import socket
import subprocess
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import pytest
from conftest import Processes, until
from test_web_teacher import chromium  # noqa: F401  (the fixture)
from websockets.sync.client import connect

from showme.clients.bench.web_page import PageTeacher, wait_for_question
from showme.service.store import open_store
from showme.stack import free_port, showme_cmd

STUDY = """
name = "duo"
title = "Two people teach"
participants = 2
games = ["tictactoe"]

[assignment]
method = "counterbalanced"

[[conditions]]
name = "best"
policy = "best"
instructions = '''
Teach the robot how to win tic-tac-toe: show it a win when it asks for one.
'''
"""
STEP_MS = 60_000


def listening(port: int) -> bool:
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=1):
            return True
    except OSError:
        return False


def socket_url(link: str) -> str:
    return link.replace("http://", "ws://").replace("/?token=", "/ws?token=")


def replies(link: str, commands: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """What the study server answers each command of a participant's socket (pushes skipped)."""
    answers = []
    with connect(socket_url(link), open_timeout=10) as socket_:
        for command in commands:
            socket_.send(json.dumps(command))
            while True:
                message = json.loads(socket_.recv(timeout=30))
                if message["kind"] in ("refused", "watching", "started", "accepted", "game"):
                    answers.append(message)
                    break
    return answers


def open_link(chromium: Any, link: str) -> Any:  # noqa: F811
    context = chromium.new_context(viewport={"width": 1400, "height": 950})
    page = context.new_page()
    page.set_default_timeout(STEP_MS)
    page.goto(link)
    page.wait_for_selector("#alive-dialogd.up")
    page.wait_for_selector("#alive-robotd.up")
    return page


def teach_through_link(page: Any, seed: int) -> int:
    page.click("[data-testid=study-begin]")
    answered = PageTeacher(page, "tictactoe", seed=seed).teach()
    assert page.get_attribute("#session-status", "data-status") == "finished"
    page.wait_for_selector("#study-done:not([hidden])")
    return answered


def test_a_two_participant_study_is_served_taught_kept_apart_and_exported(
    procs: Processes,
    chromium: Any,  # noqa: F811
    tmp_path: Path,
) -> None:
    if listening(7447):
        pytest.skip("something listens on tcp/127.0.0.1:7447: study serve would attach to it")
    study, db, links = tmp_path / "study.toml", tmp_path / "duo.db", tmp_path / "links.csv"
    study.write_text(STUDY)
    port = free_port()
    serve = procs.start(
        "serve",
        showme_cmd(
            "study",
            "serve",
            str(study),
            "--db",
            str(db),
            "--robot",
            "symbolic",
            "--http",
            f"127.0.0.1:{port}",
            "--links",
            str(links),
        ),
    )
    until(links.exists, timeout=120, what="the links file")
    assert listening(port), "the links were handed out before the page listened"
    rows = {r["participant"]: r for r in csv.DictReader(links.open())}
    assert set(rows) == {"p01", "p02", "experimenter"}
    assert (tmp_path / "duo.study-secret").stat().st_mode & 0o777 == 0o600

    first = open_link(chromium, rows["p01"]["link"])
    assert "show it a win" in first.text_content("#study-instructions")
    assert first.is_hidden("#start-card") and first.is_hidden("#play-card")
    # Two answers, then the tab is closed; the link opened again goes on where it was.
    first.click("[data-testid=study-begin]")
    teacher = PageTeacher(first, "tictactoe", seed=1)
    ask = wait_for_question(first)
    assert ask is not None
    teacher.answer(ask)
    ask = wait_for_question(first, ask.correlation_id)
    assert ask is not None
    teacher.answer(ask)
    before = wait_for_question(first, ask.correlation_id)
    assert before is not None
    first_session = first.evaluate("location.hash").removeprefix("#session=")
    first.context.close()
    first = open_link(chromium, rows["p01"]["link"])
    first.wait_for_selector("[data-testid=study-begin]:has-text('Go on')")
    first.click("[data-testid=study-begin]")
    teacher.page = first
    again = wait_for_question(first)
    assert again is not None and again.correlation_id == before.correlation_id
    answered_first = 2 + teacher.teach(again)
    assert first.get_attribute("#session-status", "data-status") == "finished"
    first.wait_for_selector("#study-done:not([hidden])")
    assert first.evaluate("location.hash").removeprefix("#session=") == first_session

    # The second participant's link cannot open the first's learner, however it asks.
    second = open_link(chromium, rows["p02"]["link"])
    assert second.locator("#sessions tr").count() == 0
    second.evaluate(f"location.hash = '#session={first_session}'")
    second.wait_for_function("document.querySelector('#study-error').textContent !== ''")
    assert "is not yours" in second.text_content("#study-error")
    assert second.get_attribute("#session-status", "data-status") != "finished"
    written = len(open_store(f"sqlite:///{db}").read_all())
    refused = replies(
        rows["p02"]["link"],
        [
            {"op": "watch", "session": first_session},
            {"op": "resume", "session": first_session},
            {"op": "pause", "session": first_session},
            {"op": "answer", "session": first_session, "correlation_id": "x", "answer": {}},
            {"op": "start", "learner": "duo-p01-1", "game": "tictactoe"},
            {"op": "play", "learner": "duo-p01-1"},
        ],
    )
    assert [r["kind"] for r in refused] == ["refused"] * 6, refused
    assert len(open_store(f"sqlite:///{db}").read_all()) == written  # nothing was written

    answered_second = teach_through_link(second, seed=2)

    board = chromium.new_page()
    board.goto(rows["experimenter"]["link"])
    board.wait_for_function(
        "[...document.querySelectorAll('#participants tr')].filter("
        "r => r.textContent.includes('1 of 1')).length === 2",
        timeout=STEP_MS,
    )
    own = rows["p01"]["link"]
    forged = own[:-4] + ("AAAA" if not own.endswith("AAAA") else "BBBB")
    progress_as_participant = own.replace("/?", "/study/progress.json?")
    for link in (forged, own.split("?")[0], progress_as_participant):
        with pytest.raises(urllib.error.HTTPError) as denied:
            urllib.request.urlopen(link, timeout=10)
        assert denied.value.code == 403, link

    log = (tmp_path / "serve.log").read_text()
    started = re.search(r"on tcp/127\.0\.0\.1:(\d+); they stop", log)
    assert started, log
    procs.stop(serve)  # with the participants' tabs still open
    assert serve.returncode == 0, serve.returncode
    assert not listening(int(started.group(1))), "the dialogd study serve started outlived it"

    out = tmp_path / "tables"
    subprocess.run(
        showme_cmd("export", "--all", "--db", str(db), "--format", "parquet", "-o", str(out)),
        check=True, timeout=120,
    )  # fmt: skip
    import pandas

    sessions = pandas.read_parquet(out / "sessions.parquet").set_index("participant")
    exchanges = pandas.read_parquet(out / "exchanges.parquet")
    assert set(sessions.index) == {"p01", "p02"}
    assert set(sessions["study"]) == {"duo"} and set(sessions["condition"]) == {"best"}
    assert sessions.loc["p01", "learner"] == "duo-p01-1"
    assert sessions.loc["p02", "learner"] == "duo-p02-1"
    assert bool(sessions["full_knowledge"].all()), sessions
    store = open_store(f"sqlite:///{db}")
    for participant, answered in (("p01", answered_first), ("p02", answered_second)):
        session = sessions.loc[participant, "session"]
        events = [r.event for r in store.session_events(session)]
        mine = exchanges[exchanges["session"] == session]
        assert len(mine) == sum(e.type == "TurnExchanged" for e in events) == answered
        assert set(mine["participant"]) == {participant}


def test_beyond_loopback_a_study_is_served_over_tls_only(procs: Processes, tmp_path: Path) -> None:
    import ssl

    cert, key = tmp_path / "cert.pem", tmp_path / "key.pem"
    subprocess.run(
        ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", str(key),
         "-out", str(cert), "-days", "1", "-subj", "/CN=127.0.0.1"],
        check=True, capture_output=True, timeout=60,
    )  # fmt: skip
    study, links = tmp_path / "study.toml", tmp_path / "links.csv"
    study.write_text(STUDY)
    procs.dialogd("--no-robot")
    port = free_port()
    where = ["--connect", procs.endpoint, "--db", str(tmp_path / "tls.db")]
    tls = ["--http", f"0.0.0.0:{port}", "--tls-cert", str(cert), "--tls-key", str(key)]
    procs.start(
        "serve", showme_cmd("study", "serve", str(study), *where, *tls, "--links", str(links))
    )
    until(links.exists, what="the links file")
    link = next(csv.DictReader(links.open()))["link"]
    assert link.startswith(f"https://127.0.0.1:{port}/?token=")
    context = ssl.create_default_context(cafile=str(cert))
    context.check_hostname = False  # a certificate made for the test names no address
    until(lambda: listening(port), what="the TLS server")
    with urllib.request.urlopen(link, context=context, timeout=10) as page:
        assert page.status == 200 and b"study-begin" in page.read()
    with pytest.raises(urllib.error.HTTPError) as denied:
        urllib.request.urlopen(link.split("?")[0], context=context, timeout=10)
    assert denied.value.code == 403
    with pytest.raises((OSError, http.client.HTTPException)):
        urllib.request.urlopen(link.replace("https://", "http://"), timeout=10)
