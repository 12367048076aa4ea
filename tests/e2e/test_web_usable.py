"""The page used as a person finds it, without the README: Debian's Chromium under
Playwright, real dialogd and `showme web` on loopback, a whole Connect Four session taught
by the screen-reading teacher. On every kind of screen, at 1280x800 and at a phone's
390x844: axe-core finds no serious or critical violation, the question and its board come
first and fit the width, focus is on the new question, the formal claim is folded away,
move numbers are readable, the way to win asked about is ringed on its boards, and the
beliefs say what they mean. With dialogd away, Start is
disabled and the page says how to start it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from conftest import Processes
from page_screen_teacher import ScreenTeacher, Shown
from test_web_teacher import STEP_MS, chromium, start_web
from web_checks import audit, shoot, table

from showme.clients.bench.web_page import start_session

__all__ = ["chromium"]
DESKTOP = {"width": 1280, "height": 800}
PHONE = {"width": 390, "height": 844}


def kind_of(shown: Shown) -> str:
    if shown.buttons in (["Begin"], ["Finish"]):
        return shown.buttons[0].lower()
    if not shown.buttons or "There is no other way to win" in shown.buttons:
        return "demonstration"
    if shown.games:
        return "order"
    return "question"


def check_screen(page: Any, name: str, figures: Path) -> None:
    """axe and a screenshot at both sizes; at the phone's, nothing wider than the screen
    and the question's card where the screen begins."""
    for size, viewport in (("1280x800", DESKTOP), ("390x844", PHONE)):
        page.set_viewport_size(viewport)
        page.evaluate("window.scrollTo(0, 0)")
        audit(page, f"{name} ({size})")
        shoot(page, f"web-{name}-{size}", figures)
        if viewport is PHONE:
            assert page.evaluate("document.documentElement.scrollWidth") <= PHONE["width"]
            top = page.evaluate("document.querySelector('#question').getBoundingClientRect().top")
            assert top < PHONE["height"] / 2, f"{name}: the question starts at {top} px"
    page.set_viewport_size(DESKTOP)


def test_the_page_is_usable_without_help_on_a_phone_and_by_keyboard(
    procs: Processes, chromium: Any, tmp_path: Path
) -> None:
    figures = tmp_path / "figures"
    page = chromium.new_page(viewport=DESKTOP)
    page.set_default_timeout(STEP_MS)
    page.goto(start_web(procs))  # no dialogd yet
    page.wait_for_selector("#banners [data-key=dialogd]")
    assert "dialogd is not running (start it with `showme dialogd` or use `showme teach`)" in (
        page.text_content("#banners") or ""
    )
    assert page.is_disabled("[data-testid=start]")
    check_screen(page, "dialogd-away", figures)
    procs.dialogd("--no-robot")
    page.wait_for_selector("#alive-dialogd.up")
    assert page.is_enabled("[data-testid=start]")
    check_screen(page, "start", figures)
    start_session(page, "ux")
    teacher = ScreenTeacher(page, "connect4")
    seen: set[str] = set()

    def focused() -> None:
        assert page.evaluate("document.activeElement.id") == "question-words", teacher.log

    shown = teacher.next_question(None, focused)
    while shown is not None:
        kind = kind_of(shown)
        assert not page.locator(".question .claim").is_visible()  # folded away, still there
        assert page.locator(".question details.formal code").count() == 1
        if shown.boards:  # the way to win it asks about is ringed on its boards
            page.wait_for_selector(".question .board-item svg[aria-label*=ringed]")
            ringed = page.evaluate(
                """() => [...document.querySelectorAll('.question .board-item svg')]
                    .map((svg) => svg.getAttribute('aria-label').split('ringed').length - 1)"""
            )
            assert min(ringed) >= 3, (shown.sentence, ringed)
        if kind == "order":
            sizes = page.evaluate(
                """() => [...document.querySelectorAll('.order .move-number')]
                    .map((n) => n.getBoundingClientRect().height)"""
            )
            assert sizes and min(sizes) >= 11, sizes
        if kind not in seen:
            seen.add(kind)
            check_screen(page, kind, figures)
        teacher.answer(shown)
        shown = teacher.next_question(shown.turn, focused)
    assert seen == {"begin", "demonstration", "question", "order", "finish"}, seen
    page.wait_for_selector("#beliefs .rule")
    beliefs = page.inner_text("#beliefs")
    assert "every piece is needed" in beliefs and "Property" not in beliefs, beliefs
    check_screen(page, "finished", figures)
    print("\naxe-core violations (nodes) by impact\n" + table())
