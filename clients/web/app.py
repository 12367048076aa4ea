"""The web teacher's ASGI app: the page, its static files, and one WebSocket per tab.

The page is served from the package (`static/`): it loads nothing from elsewhere, so it
works offline. Each WebSocket carries JSON both ways: commands from the page (`op`), and
what the bridge hears from dialogd (`kind`). Bridge calls block on Zenoh, so they run in a
worker thread; what Zenoh delivers on its own threads comes back onto the event loop.

Serving a study (`desk`), every request carries its link's token (`?token=`): the page and
its socket open for a participant's, the progress page for the experimenter's, and a
missing, forged or expired token is refused with a 403 and one line, the socket at its
handshake; each message is checked again (a token can expire while its tab is open).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import anyio.to_thread
from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from showme.clients.web.answering import Refused
from showme.clients.web.bridge import WebBridge, whole
from showme.clients.web.tokens import Grant, Role, TokenRefused
from showme.clients.web.watched import Listener
from showme.schema.game import UnknownGameError, builtin_games, game_spec
from showme.service.dialog.policies import POLICIES, UnknownPolicyError


class StudyAccess(Protocol):
    def grant(self, token: str | None, role: Role | None = None) -> Grant: ...


class Desk(Protocol):
    """What the page asks of a study being served (`clients/study/desk.py`): the study
    builds on the page, so the page names only this much of it."""

    @property
    def access(self) -> StudyAccess: ...

    def hello(self, grant: Grant) -> dict[str, Any]: ...

    def progress(self) -> dict[str, Any]: ...

    def run(
        self,
        grant: Grant,
        command: dict[str, Any],
        listener: Listener,
        run_command: Callable[[dict[str, Any]], dict[str, Any]],
    ) -> dict[str, Any]: ...


log = logging.getLogger("web")
STATIC = Path(__file__).parent / "static"


def hello() -> dict[str, Any]:
    """What the page needs before anything else: the games and policies to choose from."""
    return {
        "kind": "hello",
        "games": [{"name": n, "title": game_spec(n).title} for n in builtin_games()],
        "policies": list(POLICIES),
    }


def run_command(bridge: WebBridge, command: dict[str, Any], listener: Listener) -> dict[str, Any]:
    """One command of the page; the reply goes back to the tab that sent it."""
    op = command.get("op")
    session = str(command.get("session", ""))
    try:
        if op == "list":
            return {"kind": "sessions", "sessions": bridge.sessions()}
        if op == "start":
            info = bridge.start(
                str(command.get("learner", "")),
                str(command.get("game", "connect4")),
                str(command.get("policy", "best")),
                whole(command, "seed", 0),
            )
            bridge.watch(info.session_id, listener)
            return {"kind": "started", "session": info.session_id}
        if op == "watch":
            bridge.watch(session, listener)
            return {"kind": "watching", "session": session}
        if op == "resume":
            bridge.resume(session)
            bridge.watch(session, listener)
            return {"kind": "watching", "session": session}
        if op == "pause":
            bridge.pause(session)
            return {"kind": "paused", "session": session}
        if op in ("play", "game", "game-move", "game-judge"):
            return bridge.game(op, command)
        if op == "answer":
            return bridge.answer(session, str(command.get("correlation_id")), command.get("answer"))
        raise Refused(f"the page sent an unknown command {op!r}")
    except (Refused, UnknownGameError, UnknownPolicyError, ValueError) as error:
        return {"kind": "refused", "op": op, "message": str(error)}
    except Exception as error:  # a command nobody foresaw: refused, and the socket stays up
        log.exception("command %r", command)
        message = f"the web server could not do that: {error}"
        return {"kind": "refused", "op": op, "message": message}


async def _pump(websocket: WebSocket, outbox: asyncio.Queue[dict[str, Any]]) -> None:
    while True:
        await websocket.send_json(await outbox.get())


def _refused(reason: str) -> Response:
    return PlainTextResponse(f"refused: {reason}\n", status_code=403)


def build_app(bridge: WebBridge, desk: Desk | None = None) -> Starlette:
    def grant_of(token: str | None, role: Role | None = None) -> Grant | None:
        """The grant of a request's token when serving a study (None: no study)."""
        if desk is None:
            return None
        return desk.access.grant(token, role)

    async def page(request: Request) -> Response:
        try:
            grant = grant_of(request.query_params.get("token"))
        except TokenRefused as error:
            return _refused(str(error))
        name = (
            "progress.html" if grant is not None and grant.role == "experimenter" else "index.html"
        )
        return FileResponse(STATIC / name, headers={"Cache-Control": "no-cache"})

    async def progress(request: Request) -> Response:
        try:
            grant_of(request.query_params.get("token"), "experimenter")
        except TokenRefused as error:
            return _refused(str(error))
        if desk is None:
            return _refused("no study is served here")
        return JSONResponse(await anyio.to_thread.run_sync(desk.progress))

    async def teacher_socket(websocket: WebSocket) -> None:
        token = websocket.query_params.get("token")
        try:
            grant = grant_of(token, "participant")
        except TokenRefused as error:
            await websocket.send_denial_response(_refused(str(error)))
            return
        await websocket.accept()
        loop = asyncio.get_running_loop()
        outbox: asyncio.Queue[dict[str, Any]] = asyncio.Queue()

        def listener(payload: dict[str, Any]) -> None:
            with contextlib.suppress(RuntimeError):  # the loop closed under a late message
                loop.call_soon_threadsafe(outbox.put_nowait, payload)

        def one(command: dict[str, Any]) -> dict[str, Any]:
            if desk is None or grant is None:
                return run_command(bridge, command, listener)
            try:
                desk.access.grant(token, "participant")  # still valid: not expired since
            except TokenRefused as error:
                return {"kind": "refused", "op": command.get("op"), "message": str(error)}
            return desk.run(grant, command, listener, lambda c: run_command(bridge, c, listener))

        greeting = hello()
        if desk is not None and grant is not None:
            greeting["study"] = desk.hello(grant)
        outbox.put_nowait(greeting)
        bridge.join(listener)
        sender = asyncio.create_task(_pump(websocket, outbox))
        try:
            while True:
                try:
                    command = await websocket.receive_json()
                except (ValueError, KeyError):
                    outbox.put_nowait({"kind": "refused", "message": "the page sent no JSON"})
                    continue
                if not isinstance(command, dict):
                    outbox.put_nowait({"kind": "refused", "message": "the page sent no command"})
                    continue
                reply = await anyio.to_thread.run_sync(one, command)
                outbox.put_nowait(reply)
        except WebSocketDisconnect:
            pass
        finally:
            bridge.leave(listener)
            sender.cancel()

    return Starlette(
        routes=[
            Route("/", page),
            Route("/study/progress.json", progress),
            WebSocketRoute("/ws", teacher_socket),
            Mount("/static", StaticFiles(directory=STATIC), name="static"),
        ]
    )
