"""A person plays the robot in the web teacher (headless Chromium under Playwright, real
dialogd and `showme web` on loopback, a real SQLite file): the page shows dialogd's game,
a click on a column is the move, and the robot's question about a win it did not see is
answered with the page's buttons. The outcome is read from dialogd's stream."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from conftest import Processes, paper_learner_after_a_game
from test_play_through_dialogd import LINE
from test_web_teacher import chromium, open_page, reading, start_web
from web_checks import audit, shoot, table

from showme.bus import Bus
from showme.schema.events import GameEnded, GameStarted, MovePlayed
from showme.schema.wire import ReadStream, StreamEvents

__all__ = ["chromium"]  # the browser fixture, shared with the teaching tests


def _status(page: Any, waiting: str, text: str = "") -> str:
    selector = f'#play-game [data-testid="game-status"][data-waiting="{waiting}"]'
    page.wait_for_selector(selector + (f':has-text("{text}")' if text else ""))
    return str(page.text_content(selector))


def test_a_person_wins_a_game_in_the_page_that_the_robot_did_not_see(
    procs: Processes, client: Bus, chromium: Any, tmp_path: Path
) -> None:
    db = tmp_path / "events.db"
    paper_learner_after_a_game(db)
    procs.dialogd("--no-robot", "--db", f"sqlite:///{db}")
    page = open_page(chromium, start_web(procs))
    page.fill("#play-learner", "nobody")
    page.click('[data-testid="play"]')  # refused where the person looks: under the form
    page.wait_for_function("() => document.querySelector('#play-error').textContent.length > 0")
    assert page.is_visible("#play-error")
    page.fill("#play-learner", "ada")
    page.select_option("#play-game-name", "connect4")
    page.fill("#play-depth", "2")
    page.click('[data-testid="play"]')
    game = page.locator("#play-game")
    column = game.get_by_role("button", name="drop into column 1", exact=True)
    for ply in (1, 3, 5):
        _status(page, "move", f"ply {ply})")
        column.click()
    _status(page, "move", "ply 7)")
    assert game.get_by_test_id("game-sides").inner_text() == "You play yellow; the robot plays red."
    game.get_by_role("button", name="This move wins: mark my line").click()
    audit(page, "game: a winning move")
    for row in (1, 2, 3):  # the line's pieces, then the cell the winning disc goes to
        game.get_by_role("button", name=re.compile(f"^row {row} column 1: yellow disc")).click()
    page.set_viewport_size({"width": 1280, "height": 800})
    shoot(page, "web-game-1280x800", tmp_path)
    game.get_by_role("button", name=re.compile("^row 4 column 1: empty")).click()
    assert "does not see a win" in _status(page, "verdict")
    page.click('[data-testid="game-yes"]')
    assert "You won" in _status(page, "over")
    audit(page, "game over")
    print("\naxe-core violations (nodes) by impact\n" + table())
    page.wait_for_selector('#games tr[data-session="ada.game-2"][data-status="finished"]')
    assert page.locator("#sessions tr[data-session^='ada.game-']").count() == 0
    events = (
        reading(client)
        .expect(client.keys.dialogd("stream"), ReadStream(learner="ada"), StreamEvents)
        .events
    )
    started = [e for e in events if isinstance(e, GameStarted)][-1]
    assert started.opponent == "web"
    mine = [e.cell for e in events if isinstance(e, MovePlayed)
            and e.session_id == started.session_id and e.by == "opponent"]  # fmt: skip
    assert mine == list(LINE)
    ended = [e for e in events if isinstance(e, GameEnded)][-1]
    assert ended.lesson is not None and ended.lesson.kind == "unseen_loss"
    assert ended.lesson.cells == LINE
