"""A session some browser tab shows, as the web server keeps it: its latest info and
question, the learner's fold for the figures, the tabs that show it, and this server's
liveliness token as the session's teacher while at least one tab is open on it.

The caller (`WebBridge`) holds its lock around the plain fields; the token and the
timer are Zenoh and thread handles, set and cleared only here.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from showme.bus import Bus
from showme.clients.web.knowledge_view import LearnerView
from showme.schema.wire import AskQuestion, SessionInfo

Listener = Callable[[dict[str, Any]], None]
FLUSH_S = 0.25
AFTER_QUESTION_S = 0.02


@dataclass
class Watched:
    info: SessionInfo
    view: LearnerView
    listeners: set[Listener] = field(default_factory=set)
    ask: AskQuestion | None = None
    answering: threading.Lock = field(default_factory=threading.Lock)
    refolding: bool = False
    stale: bool = False
    timer: threading.Timer | None = None
    token: Any = None

    def mark_stale(self, flush: Callable[[], None]) -> None:
        """The knowledge changed. dialogd commits an exchange's events, then publishes the
        next question (or a status): the page gets that first and the pictures once after
        it, not once per event ahead of it; `FLUSH_S` later if nothing follows."""
        self.stale = True
        if self.timer is None:
            self._arm(flush, FLUSH_S)

    def after_question(self, flush: Callable[[], None]) -> None:
        """A question (or status) went out: the pictures follow `AFTER_QUESTION_S` later,
        computed on a thread of their own, so that folding them never holds the
        interpreter while the question is on its way to the page."""
        if self.stale:
            if self.timer is not None:
                self.timer.cancel()
            self._arm(flush, AFTER_QUESTION_S)

    def _arm(self, flush: Callable[[], None], delay: float) -> None:
        self.timer = threading.Timer(delay, flush)
        self.timer.daemon = True
        self.timer.start()

    def take_stale(self) -> bool:
        """Whether the figures are to be sent now (and from now on, they are not stale)."""
        if self.timer is not None:
            self.timer.cancel()
            self.timer = None
        stale, self.stale = self.stale, False
        return stale

    def hold_token(self, bus: Bus, wanted: bool) -> None:
        """Declare the teacher's token while a tab shows the session, undeclare it when the
        last one closes: dialogd then sees the teacher go (and pauses the session after
        its grace period), and come back on a reload."""
        if wanted and self.token is None:
            key = bus.keys.teacher_alive(self.info.session_id, bus.zid)
            self.token = bus.session.liveliness().declare_token(key)
        elif not wanted and self.token is not None:
            self.token.undeclare()
            self.token = None
