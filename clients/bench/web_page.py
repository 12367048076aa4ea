"""Drive the web teacher's page in a real Chromium as a person would: the browser tests
and `showme bench web` both teach through it.

The answers are the oracle's (`SimulatedTeacher`) for the question the page shows; they
are given by clicking the page's buttons, pieces, columns and cells, never by talking to
dialogd. Playwright drives Debian's Chromium (no browser download): heavy and optional, so
imported here only, with a clear error when missing.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.acts import (
    Affirm,
    Inform,
    Negate,
    TeacherAct,
    TeacherFinish,
    TeacherStart,
)
from showme.schema.game import game_spec
from showme.schema.wire import AskQuestion

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--headless",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
STEP_TIMEOUT_MS = 60_000


class BrowserMissing(RuntimeError):
    """No Chromium or no Playwright here: the message says which and how to get it."""


def chromium_path() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        raise BrowserMissing("no chromium on PATH (Debian: apt-get install chromium)")
    return path


@contextmanager
def browser() -> Iterator[Any]:
    """A headless Debian Chromium under Playwright; closed on the way out."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as error:
        raise BrowserMissing("playwright is not installed (pip install -e '.[dev]')") from error
    executable = chromium_path()
    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
        try:
            yield chromium
        finally:
            chromium.close()


def shown_question(page: Any) -> AskQuestion | None:
    raw = page.evaluate("window.showme && window.showme.ask")
    return AskQuestion.model_validate(raw) if raw else None


def wait_for_question(page: Any, after: str | None = None) -> AskQuestion | None:
    """The next question drawn after `after` (a correlation id); None once finished."""
    page.wait_for_function(
        """(after) => (window.showme.shown && window.showme.shown !== after
                       && document.body.dataset.correlation === window.showme.shown)
                   || document.querySelector('#session-status').dataset.status === 'finished'""",
        arg=after,
        timeout=STEP_TIMEOUT_MS,
    )
    ask = shown_question(page)
    return ask if ask is not None and ask.correlation_id != after else None


def start_session(page: Any, learner: str, game: str = "connect4", policy: str = "best") -> None:
    """Fill the form and press Start; return once the page shows the new session."""
    before = page.evaluate("location.hash")
    page.fill("#learner", learner)
    page.select_option("#game", game)
    page.select_option("#policy", policy)
    page.click("[data-testid=start]")
    page.wait_for_function(
        "(before) => location.hash && location.hash !== before",
        arg=before,
        timeout=STEP_TIMEOUT_MS,
    )


class PageTeacher:
    """Answers the page's questions with the oracle's answers, by clicking."""

    def __init__(self, page: Any, game: str, seed: int = 0, shots: Path | None = None) -> None:
        self.page = page
        self.spec = game_spec(game)
        self.oracle = SimulatedTeacher(self.spec, seed=seed)
        self.shots = shots
        self.steps = 0

    def shoot(self, name: str) -> None:
        if self.shots is not None:
            self.shots.mkdir(parents=True, exist_ok=True)
            self.page.screenshot(path=str(self.shots / f"{self.steps:02d}-{name}.png"))

    def answer(self, ask: AskQuestion) -> None:
        act = self.oracle.reply(ask.question)
        self.steps += 1
        self.shoot(f"asked-{ask.question.act.type}")
        self.give(act)

    def give(self, act: TeacherAct) -> None:
        """Click whatever gives `act` on the page."""
        page = self.page
        if isinstance(act, TeacherStart):
            page.click("[data-testid=begin]")
        elif isinstance(act, TeacherFinish):
            page.click("[data-testid=finish]")
        elif isinstance(act, Inform) and act.demonstration is not None:
            self.demonstrate(act.demonstration.board.tops(), act.demonstration.pattern)
            self.shoot("demonstration")
            page.click("[data-testid=done]")
            confirm = page.locator("[data-testid=confirm-send]")
            if confirm.count() and confirm.is_visible():
                confirm.click()  # the oracle's board has pieces under its line: meant so
        elif isinstance(act, Negate) and page.locator("[data-testid=none]").count():
            page.click("[data-testid=none]")
        else:  # the answer that affirms the claim, or the one that does not, as worded
            affirms = isinstance(act, Affirm) or (isinstance(act, Inform) and bool(act.value))
            page.click(f".answers [data-affirms={str(affirms).lower()}]")

    def demonstrate(self, pieces: dict[int, str], pattern: tuple[int, ...]) -> None:
        """Place the pieces bottom row first (columns drop, cells are clicked), then mark."""
        page = self.page
        for cell in sorted(pieces):
            page.click(f"[data-testid='piece-{pieces[cell]}']")
            if self.spec.gravity:
                page.click(f".demo [data-column='{cell % self.spec.cols}']")
            else:
                page.click(f".demo [data-cell='{cell}']")
        page.click("[data-testid=mode-mark]")
        for cell in pattern:
            page.click(f".demo [data-cell='{cell}']")

    def teach(self, first: AskQuestion | None = None) -> int:
        """Answer until the session finishes; the number of questions answered."""
        ask = first or wait_for_question(self.page)
        answered = 0
        while ask is not None:
            self.answer(ask)
            answered += 1
            ask = wait_for_question(self.page, ask.correlation_id)
        self.steps += 1
        self.shoot("finished")
        return answered
