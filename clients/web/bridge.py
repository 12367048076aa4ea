"""The web teacher's side of the wire: dialogd's teacher protocol, shared by browser tabs.

The web server holds one Zenoh session. A tab watches one teaching session; the bridge
subscribes to that session's questions, status and committed events once, however many tabs
watch it, and hands every message to each of them, so two tabs on one session always show
the same question. A tab's commands become the requests every teacher makes
(`clients/teachers/link.py`): start, resume, pause, the pending question, and the answer,
with a demonstration dropped onto the robot's board first when dialogd will read it with
the camera. Nothing here decides anything about the dialog, and nothing times out on the
person: a question stays on the page until it is answered.

Zenoh calls back on its own threads and the requests block, so the bridge is plain
threaded code; the ASGI app runs it off its event loop (`clients/web/app.py`).
"""

from __future__ import annotations

import logging
import re
import threading
from functools import partial
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel

from showme.bus import Bus, BusError
from showme.clients.teachers.dialogd_calls import (
    ATTEMPT_S,
    DialogdCalls,
    DialogdGone,
    IdentityRefused,
)
from showme.clients.web.answering import (
    Refused,
    check_demonstration,
    parse_answer,
    set_up_on_robot,
)
from showme.clients.web.knowledge_view import LearnerView
from showme.clients.web.watched import Listener, Watched
from showme.schema.acts import Inform
from showme.schema.events import SessionStarted
from showme.schema.game import game_spec
from showme.schema.keys import name_problem
from showme.schema.wire import (
    AnswerAccepted,
    AnswerQuestion,
    AskQuestion,
    CommittedEvent,
    ErrorReply,
    GameView,
    GetGame,
    GetPending,
    JudgeClaim,
    ListSessions,
    Message,
    PauseSession,
    PendingQuestion,
    PlayMove,
    ReadStream,
    ResumeSession,
    SessionInfo,
    SessionList,
    SessionStatus,
    StartGame,
    StartSession,
    StreamEvents,
)

log = logging.getLogger("web")
M = TypeVar("M", bound=BaseModel)
GAME_ID = re.compile(r"\.game-\d+$")
DIALOGD_AWAY = "dialogd is not running (start it with `showme dialogd` or use `showme teach`)"


def whole(command: dict[str, Any], name: str, default: int) -> int:
    """A whole number the page sent, or a refusal that names it (not a TypeError)."""
    value = command.get(name, default)
    if isinstance(value, bool) or not isinstance(value, int | str):
        raise Refused(f"{name} must be a whole number, not {value!r}")
    try:
        return int(value)
    except ValueError:
        raise Refused(f"{name} must be a whole number, not {value!r}") from None


def yes_or_no(command: dict[str, Any], name: str) -> bool:
    """true or false as the page sent it (absent: false), never a string read as true."""
    value = command.get(name, False)
    if not isinstance(value, bool):
        raise Refused(f"{name} must be true or false, not {value!r}")
    return value


class WebBridge:
    def __init__(self, bus: Bus) -> None:
        self.bus = bus
        # A page waits on each command: it is asked again for a while, then refused in a line.
        self.calls = DialogdCalls(bus, log.warning, attempt_s=ATTEMPT_S / 3, give_up_s=ATTEMPT_S)
        self.lock = threading.RLock()
        self.watching = threading.Lock()
        self.watched: dict[str, Watched] = {}
        self.everyone: set[Listener] = set()
        self.presence = {"dialogd": False, "robotd": False}
        self.games: dict[str, str] = {}

    # --- presence -------------------------------------------------------------------

    def open(self) -> None:
        for process in ("dialogd", "robotd"):
            self.bus.watch_alive(self.bus.keys.alive(process), partial(self._token, process))

    def _token(self, process: str, key: str, up: bool) -> None:
        """A daemon's token came or went. A removal is confirmed first (off the Zenoh
        thread): a restarted daemon's new token may be seen before its old one's end."""
        if up:
            self._presence(process, True)
        else:
            threading.Thread(target=self._confirm_gone, args=(process, key), daemon=True).start()

    def _confirm_gone(self, process: str, key: str) -> None:
        if not self.bus.is_alive(key, timeout=1.0):
            self._presence(process, False)

    def _presence(self, process: str, up: bool) -> None:
        with self.lock:
            changed = self.presence[process] != up
            self.presence[process] = up
            listeners = set(self.everyone)
        if changed:
            self._send(listeners, {"kind": "presence", **self.presence})
        if process == "dialogd" and up and changed:
            threading.Thread(target=self._refetch_all, daemon=True).start()

    def _refetch_all(self) -> None:
        """dialogd is back (perhaps restarted from its store): ask it again what it waits on."""
        for session_id in list(self.watched):
            try:
                self._fetch_pending(session_id)
            except Refused as error:
                log.warning("pending of %s: %s", session_id, error)
                self._fan(session_id, {"kind": "refused", "message": f"dialogd: {error}"})

    def join(self, listener: Listener) -> None:
        with self.lock:
            self.everyone.add(listener)
        listener({"kind": "presence", **self.presence})

    def leave(self, listener: Listener) -> None:
        with self.lock:
            self.everyone.discard(listener)
            for watched in self.watched.values():
                watched.listeners.discard(listener)
        self._present()

    def _present(self) -> None:
        """A teacher's token for each session some tab shows, and for no other."""
        with self.lock:
            wanted = [(w, bool(w.listeners)) for w in self.watched.values()]
        for watched, shown in wanted:
            watched.hold_token(self.bus, shown)

    # --- sessions -------------------------------------------------------------------

    def sessions(self, learner: str | None = None) -> list[dict[str, Any]]:
        """The sessions dialogd lists (of `learner` alone when given), each with its game."""
        listing = self._expect("list", ListSessions(learner=learner), SessionList)
        rows = []
        for info in listing.sessions:
            row = info.model_dump()
            row["game"] = info.game or self._game_of(info.learner)
            rows.append(row)
        self._game_status(rows)
        return rows

    def _game_status(self, rows: list[dict[str, Any]]) -> None:
        """A game is listed as a session of its own, whose row says nothing of its end:
        every game but a learner's latest is over, and dialogd says whether that one is."""
        latest: dict[str, dict[str, Any]] = {}
        for row in rows:
            if GAME_ID.search(row["session_id"]):
                row["status"] = "finished"
                latest[row["learner"]] = row
        for learner, row in latest.items():
            try:
                view = self._expect("game", GetGame(learner=learner), GameView)
            except Refused:
                continue
            if view.game_id == row["session_id"] and view.waiting != "over":
                row["status"] = "running"

    def _game_of(self, learner: str) -> str:
        """dialogd lists sessions it is not driving without their game: read it once."""
        if learner not in self.games:
            events = self._expect("stream", ReadStream(learner=learner), StreamEvents).events
            started = next((e for e in events if isinstance(e, SessionStarted)), None)
            self.games[learner] = started.game if started else ""
        return self.games[learner]

    def start(self, learner: str, game: str, policy: str, seed: int) -> SessionInfo:
        problem = name_problem(learner.strip())
        if problem:
            raise Refused(f"learner {problem}")
        learner = learner.strip()
        game_spec(game)
        request = StartSession(learner=learner, game=game, policy=policy, seed=seed, teacher="web")
        return self.open_session(request)

    def open_session(self, request: StartSession) -> SessionInfo:
        """Start the session `request` asks for (a study's start names its params)."""
        try:
            return self.calls.start(request)
        except BusError as error:
            raise Refused(error.reply.message if error.reply else str(error)) from error
        except (DialogdGone, IdentityRefused) as error:
            raise Refused(str(error)) from error

    def resume(self, session_id: str) -> SessionInfo:
        return self._expect("resume", ResumeSession(session_id=session_id), SessionInfo)

    def pause(self, session_id: str) -> SessionInfo:
        return self._expect("pause", PauseSession(session_id=session_id), SessionInfo)

    # --- a game against the robot, hosted by dialogd ---------------------------------

    def game(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        """One game command of the page (`showme play --connect` sends the same)."""
        learner = str(command.get("learner", "")).strip()
        problem = name_problem(learner)
        if problem:
            raise Refused(f"learner {problem}")
        ply = whole(command, "ply", 0)
        message: BaseModel
        if op == "play":
            key = "game-start"
            chosen = str(command.get("game") or "")
            game = Path(chosen or self._game_of(learner) or "connect4").stem  # dialogd takes names
            game_spec(game)
            message = StartGame(learner=learner, game=game,
                                depth=whole(command, "depth", 4), opponent="web")  # fmt: skip
        elif op == "game":
            key, message = "game", GetGame(learner=learner)
        elif op == "game-move":
            raw = command.get("cells", [])
            if not isinstance(raw, list):
                raise Refused("the cells of the winning line come as a list of cell numbers")
            cells = tuple(whole({"cell": c}, "cell", -1) for c in raw)
            key = "game-move"
            message = PlayMove(learner=learner, ply=ply, cell=whole(command, "cell", -1),
                               won=yes_or_no(command, "won"), cells=cells)  # fmt: skip
        else:
            key = "game-judge"
            message = JudgeClaim(learner=learner, ply=ply, verdict=yes_or_no(command, "verdict"))
        view = self._expect(key, message, GameView)
        spec = game_spec(view.game).model_dump(mode="json")
        return {"kind": "game", "view": view.model_dump(mode="json"), "spec": spec}

    def _expect(self, command: str, message: BaseModel, kind: type[M]) -> M:
        """`message` to dialogd's `command` key (the one `COMMAND_OF` names)."""
        try:
            return self.calls.expect(message, kind)
        except BusError as error:
            reply = error.reply
            if isinstance(reply, ErrorReply):
                raise Refused(reply.message) from error
            raise Refused(str(error)) from error
        except IdentityRefused as error:
            raise Refused(str(error)) from error
        except DialogdGone as error:
            # A person reads what to start, not how long a request went unheard.
            raise Refused(DIALOGD_AWAY if not self.presence["dialogd"] else str(error)) from error

    # --- watching one session ---------------------------------------------------------

    def watch(self, session_id: str, listener: Listener) -> None:
        """Show `session_id` to `listener`: its info, its knowledge, the question it waits on.
        No lock is held over a Zenoh request, so Zenoh's callbacks never wait on one."""
        pending = self._expect("pending", GetPending(session_id=session_id), PendingQuestion)
        with self.watching:  # one watch at a time, so that a session is subscribed once
            with self.lock:
                for other in self.watched.values():
                    other.listeners.discard(listener)
                watched = self.watched.get(session_id)
            if watched is None:
                watched = self._subscribe(pending.session)
            with self.lock:
                watched.listeners.add(listener)
            self._present()
        self._pending(session_id, pending)

    def _subscribe(self, info: SessionInfo) -> Watched:
        """Subscribe first, then read the stream: an event committed in between is both read
        and published, and the fold takes it once."""
        session_id, learner = info.session_id, info.learner
        watched = Watched(info=info, view=LearnerView())
        with self.lock:
            self.watched[session_id] = watched
        keys = self.bus.keys
        self.bus.subscribe(keys.session_all(session_id), lambda _k, m: self._on(session_id, m))
        self.bus.subscribe(keys.events(learner, session_id), lambda _k, m: self._on(session_id, m))
        self._reread(watched)
        return watched

    def _reread(self, watched: Watched) -> None:
        events = self._expect("stream", ReadStream(learner=watched.info.learner), StreamEvents)
        view = LearnerView(events.events)
        with self.lock:
            watched.view = view

    def _fetch_pending(self, session_id: str) -> None:
        pending = self._expect("pending", GetPending(session_id=session_id), PendingQuestion)
        self._pending(session_id, pending)

    def _pending(self, session_id: str, pending: PendingQuestion) -> None:
        watched = self.watched[session_id]
        watched.info = pending.session
        self._fan(session_id, self._session_payload(watched))
        self._fan(session_id, watched.view.payload())
        if pending.question is not None:
            self._on(session_id, pending.question)

    def _session_payload(self, watched: Watched) -> dict[str, Any]:
        info = watched.info
        game = info.game or watched.view.state.game or self._game_of(info.learner)
        spec = game_spec(game).model_dump(mode="json") if game else None
        return {"kind": "session", "info": info.model_dump(mode="json"), "spec": spec}

    def _on(self, session_id: str, message: Message) -> None:
        """A message of a watched session, from Zenoh or from a pending-question reply."""
        watched = self.watched[session_id]
        if isinstance(message, AskQuestion):
            with self.lock:
                if watched.ask is not None and watched.ask.turn > message.turn:
                    return  # a late copy of a question already answered
                watched.ask = message
                watched.info = watched.info.model_copy(
                    update={"status": "running", "turn": message.turn}
                )
            self._fan(session_id, {"kind": "question", "ask": message.model_dump(mode="json")})
            with self.lock:
                watched.after_question(partial(self._flush, session_id))
        elif isinstance(message, SessionStatus):
            watched.info = watched.info.model_copy(
                update={"status": message.status, "reason": message.reason}
            )
            if message.status != "running":
                watched.ask = None
            self._fan(session_id, {"kind": "status", **message.model_dump(mode="json")})
            with self.lock:
                watched.after_question(partial(self._flush, session_id))
        elif isinstance(message, CommittedEvent):
            with self.lock:
                folded = watched.view.add(message.stream_version, message.event)
                if folded:
                    watched.mark_stale(partial(self._flush, session_id))
                refold = not folded and not watched.refolding
                watched.refolding = watched.refolding or refold
            if refold:  # an event was missed: read the stream again, off the Zenoh thread
                threading.Thread(target=self._refold, args=(session_id,), daemon=True).start()

    def _flush(self, session_id: str) -> None:
        with self.lock:
            watched = self.watched[session_id]
            if not watched.take_stale():
                return
        self._fan(session_id, watched.view.payload())

    def _refold(self, session_id: str) -> None:
        watched = self.watched[session_id]
        try:
            self._reread(watched)
        except Refused as error:
            log.warning("could not re-read %s: %s", watched.info.learner, error)
            return
        finally:
            watched.refolding = False
        self._fan(session_id, watched.view.payload())

    def _fan(self, session_id: str, payload: dict[str, Any]) -> None:
        with self.lock:
            listeners = set(self.watched[session_id].listeners)
        self._send(listeners, payload)

    @staticmethod
    def _send(listeners: set[Listener], payload: dict[str, Any]) -> None:
        for listener in listeners:
            listener(payload)

    # --- answering --------------------------------------------------------------------

    def answer(self, session_id: str, correlation_id: str, raw_answer: Any) -> dict[str, Any]:
        """Send one answer; a wrong one is refused here or by dialogd, in one line."""
        act = parse_answer(raw_answer)
        watched = self.watched.get(session_id)
        if watched is None:
            raise Refused(f"session {session_id} is not open on this page")
        with watched.answering:
            ask = watched.ask
            if ask is None or ask.correlation_id != correlation_id:
                return {"kind": "accepted", "duplicate": True, "correlation_id": correlation_id}
            check_demonstration(ask, act)
            if ask.robot_observes and isinstance(act, Inform) and act.demonstration:
                set_up_on_robot(self.bus, act.demonstration.board, correlation_id)
            request = AnswerQuestion(
                correlation_id=correlation_id, session_id=session_id, answer=act
            )
            reply = self._expect("answer", request, AnswerAccepted)
        return {"kind": "accepted", "duplicate": reply.duplicate, "correlation_id": correlation_id}
