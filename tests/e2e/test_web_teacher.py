"""The web teacher in a real browser: Debian's Chromium, headless, driven by Playwright,
against real dialogd, robotd and `showme web` processes on loopback.

The page is taught through the way a person would: the test reads the question the page
shows, asks the oracle what the true rules say, and clicks the page's buttons, pieces and
cells. Whether the robot ended up knowing everything is judged from dialogd's own event
stream with the measure against the true rules, not from what the page says.
"""

from __future__ import annotations

import os
import re
import signal
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from conftest import Processes, until

from showme.bus import Bus, BusError, wait_alive
from showme.clients.bench.web_page import (
    BrowserMissing,
    PageTeacher,
    browser,
    shown_question,
    start_session,
    wait_for_question,
)
from showme.clients.simulated.measure import knowledge_report
from showme.schema.game import game_spec
from showme.schema.wire import GetPending, PendingQuestion, ReadStream, StreamEvents
from showme.service.knowledge.learner import replay
from showme.stack import free_port, robotd_cmd, showme_cmd

STEP_MS = 60_000


@pytest.fixture(scope="module")
def chromium() -> Iterator[Any]:
    try:
        with browser() as launched:
            yield launched
    except BrowserMissing as error:
        if os.environ.get("SHOWME_REQUIRE_BROWSER"):
            pytest.fail(f"the web teacher's tests need a browser: {error}")
        pytest.skip(f"no browser for the web teacher's tests: {error} (.ci/run installs it)")


def start_web(procs: Processes) -> str:
    port = free_port()
    procs.start(
        "web", showme_cmd("web", "--connect", procs.endpoint, "--http", f"127.0.0.1:{port}")
    )
    url = f"http://127.0.0.1:{port}/"

    def up() -> bool:
        try:
            with urllib.request.urlopen(url, timeout=1) as reply:
                return bool(reply.status == 200)
        except OSError:
            return False

    until(up, what="the web server")
    return url


def reading(client: Bus) -> Bus:
    """The test's own client, once it has found dialogd (it was opened before dialogd)."""
    assert wait_alive(client, client.keys.alive("dialogd"), 60), (
        "the test's client found no dialogd"
    )
    return client


def open_page(chromium: Any, url: str) -> Any:
    page = chromium.new_page(viewport={"width": 1400, "height": 950})
    page.set_default_timeout(STEP_MS)
    page.goto(url)
    page.wait_for_selector("#alive-dialogd.up")
    return page


def shots_dir(tmp_path: Path, name: str) -> Path:
    keep = os.environ.get("SHOWME_SHOTS")
    return Path(keep) / name if keep else tmp_path / "shots"


def test_a_whole_connect_four_session_through_the_page_ends_in_full_knowledge(
    procs: Processes, client: Bus, chromium: Any, tmp_path: Path
) -> None:
    procs.dialogd()
    procs.start("robotd", robotd_cmd(procs.port))  # the PyBullet Baxter and its camera
    url = start_web(procs)
    page = open_page(chromium, url)
    elsewhere: list[str] = []  # the page works offline: nothing is loaded from elsewhere
    page.on("request", lambda r: None if r.url.startswith(url) else elsewhere.append(r.url))
    page.reload()
    page.wait_for_selector("#alive-robotd.up", timeout=STEP_MS)
    shots = shots_dir(tmp_path, "session")
    start_session(page, "ada")
    teacher = PageTeacher(page, "connect4", shots=shots)
    answered = teacher.teach()
    assert page.text_content("#session-status") is not None
    assert page.get_attribute("#session-status", "data-status") == "finished"
    events = (
        reading(client)
        .expect(client.keys.dialogd("stream"), ReadStream(learner="ada"), StreamEvents)
        .events
    )
    state = replay(events)
    report = knowledge_report(state)
    assert report["full_knowledge"], report
    assert report["coverage"] == 1.0
    # The demonstration went through the camera: dialogd learned the board robotd saw.
    assert any(e.type == "DemonstrationObserved" and e.source == "camera" for e in events)
    assert answered == sum(1 for e in events if e.type == "TurnExchanged")
    # The page follows the events: a bar card per rule; Connect Four has 69 lines of four.
    assert page.locator("#beliefs .rule").count() == len(state.rules)
    assert page.locator("#tree svg").count() == 1
    assert "recognises 69 winning pattern(s)" in (page.text_content("#known") or "")
    pictures = sorted(shots.glob("*.png"))
    assert len(pictures) >= answered + 1  # one per question shown, and the end
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pictures)
    assert [u for u in elsewhere if not u.startswith("data:")] == []
    timings = page.evaluate("window.showme.timings")
    assert len(timings) == answered - 1  # every answer but Finish's was followed by a question


def test_a_reload_comes_back_to_the_pending_question_and_two_tabs_agree(
    procs: Processes, chromium: Any, tmp_path: Path
) -> None:
    procs.dialogd()
    procs.robotd()
    url = start_web(procs)
    page = open_page(chromium, url)
    start_session(page, "bo")
    teacher = PageTeacher(page, "connect4")
    ask = wait_for_question(page)
    assert ask is not None
    teacher.answer(ask)  # Start
    ask = wait_for_question(page, ask.correlation_id)
    assert ask is not None
    teacher.answer(ask)  # the demonstration
    pending = wait_for_question(page, ask.correlation_id)
    assert pending is not None and pending.question.act.type == "RequestInfo"
    page.reload()
    again = wait_for_question(page)
    assert again is not None and again.correlation_id == pending.correlation_id
    assert page.text_content(".question .nl") == pending.nl
    other = open_page(chromium, page.url)
    mirrored = wait_for_question(other)
    assert mirrored is not None and mirrored.correlation_id == pending.correlation_id
    PageTeacher(other, "connect4").answer(mirrored)  # answered in the second tab ...
    moved = wait_for_question(page, pending.correlation_id)  # ... the first tab moves on
    assert moved is not None
    assert wait_for_question(other, pending.correlation_id) == moved
    page.click("[data-testid=pause]")  # paused in one tab: both say so, and resume
    for tab in (page, other):
        tab.wait_for_selector("#session-status[data-status=paused]")
    other.click("[data-testid=resume]")
    again = wait_for_question(page, None)
    assert again is not None and again.correlation_id == moved.correlation_id
    other.close()


def test_a_wrong_demonstration_is_refused_on_the_page(
    procs: Processes, chromium: Any, tmp_path: Path
) -> None:
    procs.dialogd()
    procs.robotd()
    page = open_page(chromium, start_web(procs))
    start_session(page, "cy")
    teacher = PageTeacher(page, "connect4")
    ask = wait_for_question(page)
    assert ask is not None
    teacher.answer(ask)  # Start
    demo = wait_for_question(page, ask.correlation_id)
    assert demo is not None and demo.question.act.type == "RequestNewWinCondition"
    page.click("[data-testid=done]")  # nothing placed yet
    assert "place the pieces of a win first" in (page.text_content(".question .refusal") or "")
    teacher.demonstrate({0: "R", 1: "R", 2: "R", 3: "R"}, (0, 1, 2, 3))  # red: not the player
    page.click("[data-testid=done]")
    page.wait_for_function(
        "() => document.querySelector('.question .refusal').textContent.includes('not all yellow')"
    )
    page.screenshot(path=str(shots_dir(tmp_path, "refused").with_suffix(".png")))
    assert page.evaluate("window.showme.shown") == demo.correlation_id  # still the same question
    page.click("[data-testid=clear]")
    teacher.demonstrate({0: "Y", 1: "Y", 2: "Y", 3: "Y"}, (0, 1, 2, 3))
    page.click("[data-testid=done]")
    assert wait_for_question(page, demo.correlation_id) is not None  # the right one is taken


def test_a_demonstration_made_by_keyboard_says_whose_win_and_asks_about_doubtful_marks(
    procs: Processes, client: Bus, chromium: Any, tmp_path: Path
) -> None:
    """The editor says in one sentence what to do and for whom, names its pieces, asks
    again when fewer pieces are marked than the winner placed or the marks have a gap, and
    takes the other player's win when that player is chosen: all by keyboard."""
    procs.dialogd("--no-robot")
    page = open_page(chromium, start_web(procs))
    start_session(page, "kb")
    ask = wait_for_question(page)
    assert ask is not None
    page.get_by_role("button", name="Begin").press("Enter")
    demo = wait_for_question(page, ask.correlation_id)
    assert demo is not None and demo.question.act.type == "RequestNewWinCondition"
    card = page.locator("#question .question")
    assert "Show a win for yellow" in card.locator(".instructions").inner_text()
    assert card.get_by_role("button", name=re.compile(r"^yellow disc 21 left$")).count() == 1

    def key(name: str | re.Pattern[str]) -> None:
        target = card.get_by_role("button", name=name)
        target.focus()
        target.press("Enter")

    for col in (1, 2, 3, 4):
        key(f"drop into column {col}")
    key("2 · Mark the win")
    for col in (1, 2, 3):
        key(re.compile(f"^row 1 column {col}:"))
    assert card.locator(".marked-list").inner_text().count(" in row ") == 3
    key("Done")
    doubt = card.get_by_role("alertdialog")
    assert "You placed 4 yellow's pieces but marked 3" in doubt.inner_text()
    key("No, let me change it")
    key(re.compile("^row 1 column 3:"))  # unmarked: 1, 2 and 4 marked, a gap
    key(re.compile("^row 1 column 4:"))
    key("Done")
    assert "there is a gap" in doubt.inner_text()
    key("No, let me change it")
    key("Clear")
    card.get_by_label("red").check()
    assert "Show a win for red" in card.locator(".instructions").inner_text()
    key(re.compile("^red disc"))
    for col in (1, 2, 3, 4):
        key(f"drop into column {col}")
    key("2 · Mark the win")
    for col in (1, 2, 3, 4):
        key(re.compile(f"^row 1 column {col}:"))
    key("Done")
    assert wait_for_question(page, demo.correlation_id) is not None  # taken, for red
    stream = ReadStream(learner="kb")
    events = reading(client).expect(client.keys.dialogd("stream"), stream, StreamEvents).events
    shown = [e for e in events if e.type == "DemonstrationObserved"]
    assert [(e.demonstration.player, e.demonstration.pattern) for e in shown] == [(2, (0, 1, 2, 3))]


def test_the_page_says_when_a_daemon_goes_and_waits_for_it(
    procs: Processes, client: Bus, chromium: Any, tmp_path: Path
) -> None:
    db = f"sqlite:///{tmp_path / 'web.db'}"
    dialogd = procs.dialogd("--db", db)
    robotd = procs.robotd()
    page = open_page(chromium, start_web(procs))
    start_session(page, "di")
    ask = wait_for_question(page)
    assert ask is not None
    procs.stop(robotd)
    page.wait_for_selector("#banners [data-key=robotd]")
    page.wait_for_selector("#session-status[data-status=paused]")
    robotd = procs.robotd()
    resumed = wait_for_question(page, None)
    page.wait_for_selector("#session-status[data-status=running]")
    assert resumed is not None and resumed.correlation_id == ask.correlation_id
    procs.stop(dialogd, signal.SIGKILL)
    page.wait_for_selector("#banners [data-key=dialogd]")
    assert "dialogd is not running" in (page.text_content("#banners") or "")
    procs.dialogd("--db", db, "--teacher-grace", "1")
    page.wait_for_selector("#alive-dialogd.up")
    page.wait_for_selector("#banners [data-key=dialogd]", state="detached")
    PageTeacher(page, "connect4").answer(resumed)  # the answer still counts after the restart
    after = wait_for_question(page, resumed.correlation_id)
    assert after is not None
    url = page.url
    page.close()  # the teacher's last tab closes: dialogd sees them go, and pauses

    def status() -> str:
        """The session's status as dialogd says it ("" while this client reconnects)."""
        pending = GetPending(session_id=after.session_id)
        try:
            reply = client.expect(client.keys.dialogd("pending"), pending, PendingQuestion)
        except BusError:
            return ""
        return reply.session.status

    until(lambda: status() == "paused", 60, "the session to pause without its teacher")
    page = open_page(chromium, url)  # back: it goes on with the same question
    back = wait_for_question(page)
    assert back is not None and back.correlation_id == after.correlation_id
    until(lambda: status() == "running", 60, "the session to go on with its teacher back")


def shown_games(page: Any) -> list[list[list[Any]]]:
    """Each game the page draws for a question about order: [cell, move number, piece
    drawn there] for every numbered cell, as the page's SVG has them."""
    return list(
        page.evaluate(
            """() => [...document.querySelectorAll('.order > .games > [data-testid=game]')]
                .map((game) =>
                [...game.querySelectorAll('.move-number')].map((n) => [Number(n.dataset.cell),
                    Number(n.dataset.move), n.parentNode.querySelector('.piece')?.dataset.piece])
                .sort((a, b) => a[0] - b[0]))"""
        )
    )


def teach_checking_games(page: Any, client: Bus, teacher: PageTeacher) -> int:
    """Teach the page's session to its end, and at every question about order check that
    the page shows its games as dialogd asks them (its first three, each piece numbered by
    its move, the last piece of a cell on top); returns how many such questions came."""
    checked = 0
    ask = shown_question(page)
    while ask is not None:
        pending = GetPending(session_id=ask.session_id)
        asked = client.expect(client.keys.dialogd("pending"), pending, PendingQuestion).question
        assert asked is not None and asked.correlation_id == ask.correlation_id
        sequences = asked.question.sequences
        if sequences:
            expected = []
            for moves in sequences[:3]:
                last = {cell: (n, code) for n, (cell, code) in enumerate(moves, 1)}
                expected.append([[cell, n, code] for cell, (n, code) in sorted(last.items())])
            assert shown_games(page) == expected
            counted = page.locator(".order .count").text_content() or ""
            assert counted.startswith(f"{len(sequences)} game"), counted
            checked += 1
        teacher.answer(ask)
        ask = wait_for_question(page, ask.correlation_id)
    return checked


def test_the_other_games_are_drawn_from_their_specs_and_taught_by_clicking_cells(
    procs: Processes, client: Bus, chromium: Any, tmp_path: Path
) -> None:
    procs.dialogd()
    procs.robotd()
    page = open_page(chromium, start_web(procs))
    for game in ("tictactoe", "gobblet", "quarto"):
        spec = game_spec(game)
        start_session(page, f"web-{game}", game)
        teacher = PageTeacher(page, game)
        first = wait_for_question(page)
        assert first is not None
        teacher.answer(first)  # Start: next, the demonstration editor
        assert wait_for_question(page, first.correlation_id) is not None
        assert page.locator(".demo [data-cell]").count() == spec.cells
        assert page.locator(".palette button").count() == len(spec.supply)
        if game == "quarto":
            continue  # 31 exchanges: its board and 16 pieces are what is checked here
        assert teach_checking_games(page, reading(client), teacher) >= 1, game
        learner = ReadStream(learner=f"web-{game}")
        events = reading(client).expect(client.keys.dialogd("stream"), learner, StreamEvents).events
        assert knowledge_report(replay(events))["full_knowledge"], game
