"""Requests to dialogd that outlast a slow, busy, stalled or restarted dialogd.

Every client that teaches or plays (the simulated teacher, the terminal teacher, the web
bridge, the play link) sends its commands through one `DialogdCalls`. A command that gets
no reply is asked again, with a growing pause between tries, until an overall deadline;
when nothing serves dialogd's keys the call waits for dialogd's token to come back; the
teacher hears in one line that dialogd went away and that it is back, and at the deadline
the call ends in `DialogdGone`, whose text is the one line to show.

Asking again is safe because every command dialogd takes is idempotent or carries what
makes it so: an answer carries its question's correlation id (a second copy is taken as a
duplicate), a start carries the session id this side picked (a second copy is refused as
`session_exists`, and the session it names is then ours to resume), the reads change
nothing, and a game command is followed by a `GetGame` rather than sent twice.
"""

from __future__ import annotations

import random
import threading
import time
import uuid
from collections.abc import Callable
from typing import TypeVar

from pydantic import BaseModel

from showme.bus import Bus, BusError, wait_alive
from showme.schema.wire import ErrorReply, ResumeSession, SessionInfo, StartSession
from showme.service.daemon.dialogd import COMMAND_OF

M = TypeVar("M", bound=BaseModel)
ATTEMPT_S = 30.0
"""How long one try waits for its reply before the command is asked again."""
GIVE_UP_S = 300.0
"""How long a command is tried, in all, before the teacher is told dialogd is gone."""
FIRST_PAUSE_S = 0.5
MAX_PAUSE_S = 8.0
BUSY = "busy"
"""The refusal of a dialogd that has too much queued: asked again after a pause."""


class DialogdGone(RuntimeError):
    """No reply from dialogd until the deadline; the text is the one line for the teacher."""


class IdentityRefused(RuntimeError):
    """The router dropped the command for this identity while dialogd is up."""


def identity_refused(bus: Bus, error: BusError) -> bool:
    """Whether a request nothing heard was refused for this identity: dialogd is up, so the
    router's access control dropped it (under the TLS router, a process may use only the
    keys of its certificate's common name). The router drops such a request at once, so
    this is known at once, not after the command's timeout."""
    return error.dropped and bus.is_alive(bus.keys.alive("dialogd"), timeout=2.0)


def identity_hint(bus: Bus) -> str:
    """The one line that follows a request `identity_refused`."""
    return (
        f" (dialogd is up: under the TLS router, --identity {bus.keys.identity} "
        "must be the common name of your certificate)"
    )


def new_session_id() -> str:
    """A session id picked by the client, in dialogd's own form (`s-` and 12 hex digits),
    so that a start asked twice names one session."""
    return f"s-{uuid.uuid4().hex[:12]}"


class DialogdCalls:
    """dialogd's commands, each asked until it is answered or `give_up_s` has passed."""

    def __init__(
        self,
        bus: Bus,
        notice: Callable[[str], None],
        *,
        attempt_s: float = ATTEMPT_S,
        give_up_s: float = GIVE_UP_S,
        back: str = "dialogd is here",
    ) -> None:
        self.bus, self.notice = bus, notice
        self.attempt_s, self.give_up_s, self.back = attempt_s, give_up_s, back
        self.tries = 0
        """How many times the last command was sent (1: answered at the first try)."""
        self._present = True
        self._lock = threading.Lock()

    def presence(self, up: bool) -> None:
        """Tell the teacher, once per change, that dialogd went away or is back (from the
        liveliness watch of a link, and from a call that found nothing serving)."""
        with self._lock:
            changed, self._present = self._present != up, up
        if changed:
            self.notice(self.back if up else "dialogd went away: waiting for it to come back")

    def request(self, message: BaseModel, again: BaseModel | None = None) -> BaseModel:
        """dialogd's reply to `message`, an `ErrorReply` too (but never `busy`); `again`
        is what is sent on every later try, when sending `message` twice would not do."""
        deadline = time.monotonic() + self.give_up_s
        pause, sent, refused_once = FIRST_PAUSE_S, message, False
        self.tries = 0
        while True:
            key = self.bus.keys.dialogd(COMMAND_OF[type(sent).__name__])
            left = deadline - time.monotonic()
            self.tries += 1
            try:
                reply = self.bus.request(key, sent, max(0.1, min(self.attempt_s, left)))
                self.presence(True)
                return reply
            except BusError as error:
                if error.reply is not None and error.reply.code != BUSY:
                    self.presence(True)
                    return error.reply
                if error.dropped and identity_refused(self.bus, error):
                    if refused_once:  # twice, a moment apart: no dialogd dying just now
                        raise IdentityRefused(f"{error}{identity_hint(self.bus)}") from error
                    refused_once = True
                elif error.dropped:
                    self.presence(False)
                    self._wait_back(deadline)
                elif error.reply is None and self.tries == 1:
                    self.notice(f"{error}: asking again")
            if time.monotonic() >= deadline:
                raise DialogdGone(
                    f"dialogd has not answered for {self.give_up_s:g} s: it is gone or stalled"
                )
            time.sleep(min(pause * random.uniform(0.5, 1.0), max(0.0, deadline - time.monotonic())))
            pause = min(pause * 2, MAX_PAUSE_S)
            sent = again or sent

    def _wait_back(self, deadline: float) -> None:
        alive = self.bus.keys.alive("dialogd")
        while time.monotonic() < deadline:
            if wait_alive(self.bus, alive, min(2.0, max(0.1, deadline - time.monotonic()))):
                self.presence(True)
                return

    def expect(self, message: BaseModel, kind: type[M], again: BaseModel | None = None) -> M:
        """`request`, with a refusal raised as `BusError` (its `reply` the refusal)."""
        reply = self.request(message, again)
        key = COMMAND_OF[type(message).__name__]
        if isinstance(reply, ErrorReply):
            raise BusError(f"{key}: {reply.code}: {reply.message}", reply)
        if not isinstance(reply, kind):
            raise BusError(f"{key}: expected {kind.__name__}, got {type(reply).__name__}")
        return reply

    def start(self, start: StartSession) -> SessionInfo:
        """Start a session under an id picked here. A start asked again after its first
        copy was committed is refused as `session_exists`: that session is the one this
        call started, so it is resumed (a running one is only described)."""
        if start.session_id is None:
            start = start.model_copy(update={"session_id": new_session_id()})
        reply = self.request(start)
        if isinstance(reply, ErrorReply) and reply.code == "session_exists" and self.tries > 1:
            return self.expect(ResumeSession(session_id=start.session_id), SessionInfo)
        if isinstance(reply, ErrorReply):
            raise BusError(f"start: {reply.code}: {reply.message}", reply)
        if not isinstance(reply, SessionInfo):
            raise BusError(f"start: expected SessionInfo, got {type(reply).__name__}")
        return reply
