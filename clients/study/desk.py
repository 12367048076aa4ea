"""A served study's side of the web server: each participant's commands, and the progress
the experimenter reads.

A participant's tab sends what the teacher's page sends, and more is refused: they list and
open only the sessions of their own plan's learners (`access.py`), and instead of choosing
a learner, a game and a policy they press Begin, which goes on with the unfinished session
of their plan's current game, or starts the next game of their plan under their condition
(`starts.py`), or says that every game is taught. So a participant never names another's
learner, and a link closed and opened again comes back to where it was. Nothing refused
here reaches dialogd.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from showme.clients.study.access import Access
from showme.clients.study.starts import start_request
from showme.clients.web.answering import Refused
from showme.clients.web.bridge import WebBridge
from showme.clients.web.tokens import Grant
from showme.clients.web.watched import Listener

UNFINISHED = ("running", "paused")
SESSION_OPS = ("watch", "resume", "pause", "answer")


class Desk:
    def __init__(self, access: Access, bridge: WebBridge) -> None:
        self.access = access
        self.bridge = bridge
        self.owned: dict[str, set[str]] = {}
        """Session ids known to be each participant's: a session's learner never changes,
        so an answer is checked without asking dialogd again."""

    def hello(self, grant: Grant) -> dict[str, Any]:
        """What a participant's page shows before anything else: who, and what to read."""
        plan = self.access.plan(grant)
        condition = self.access.study.condition(plan.condition)
        return {
            "name": self.access.study.name,
            "title": self.access.study.title or "",
            "participant": plan.participant,
            "instructions": condition.instructions,
            "games": list(plan.games),
        }

    # --- a participant's commands -----------------------------------------------------

    def run(
        self,
        grant: Grant,
        command: dict[str, Any],
        listener: Listener,
        run_command: Callable[[dict[str, Any]], dict[str, Any]],
    ) -> dict[str, Any]:
        """One command of a participant's tab: checked against their plan, then run as the
        teacher's page runs it (`run_command`) or, for Begin, here."""
        op = command.get("op")
        try:
            if op == "list":
                rows = self._own_sessions(grant)
                return {
                    "kind": "sessions",
                    "sessions": rows,
                    "study": self._plan_progress(grant, rows),
                }
            if op == "begin":
                return self._begin(grant, listener)
            if op in SESSION_OPS:
                self._own_session(grant, str(command.get("session", "")))
                return run_command(command)
            raise Refused(f"{op!r} is not part of this study: press Begin to teach the robot")
        except Refused as error:
            return {"kind": "refused", "op": op, "message": str(error)}

    def _own_sessions(self, grant: Grant) -> list[dict[str, Any]]:
        rows: list[dict[str, Any]] = []
        for learner in self.access.learners(grant):
            rows.extend(self.bridge.sessions(learner))
        self._owned(grant).update(str(row["session_id"]) for row in rows)
        return rows

    def _owned(self, grant: Grant) -> set[str]:
        return self.owned.setdefault(str(grant.participant), set())

    def _own_session(self, grant: Grant, session_id: str) -> None:
        """Refused unless `session_id` is a session of one of the participant's learners."""
        if session_id in self._owned(grant):
            return
        if not any(row["session_id"] == session_id for row in self._own_sessions(grant)):
            raise Refused(f"session {session_id or '(none)'} is not yours: press Begin")

    def _begin(self, grant: Grant, listener: Listener) -> dict[str, Any]:
        """Go on with the plan: the current game's unfinished session, else the next game."""
        plan = self.access.plan(grant)
        rows = self._own_sessions(grant)
        for index, learner in enumerate(self.access.learners(grant)):
            mine = [r for r in rows if r["learner"] == learner]
            unfinished = next((r for r in reversed(mine) if r["status"] in UNFINISHED), None)
            if unfinished is not None:
                session_id = str(unfinished["session_id"])
                if unfinished["status"] == "paused":
                    self.bridge.resume(session_id)
                self.bridge.watch(session_id, listener)
                return {"kind": "watching", "session": session_id}
            if any(r["status"] == "finished" for r in mine):
                continue
            info = self.bridge.open_session(start_request(self.access.study, plan, index))
            self._owned(grant).add(info.session_id)
            self.bridge.watch(info.session_id, listener)
            return {"kind": "started", "session": info.session_id}
        return {"kind": "study-done"}

    # --- progress ---------------------------------------------------------------------

    def _plan_progress(self, grant: Grant, rows: list[dict[str, Any]]) -> dict[str, Any]:
        plan = self.access.plan(grant)
        games = _games_progress(self.access.learners(grant), plan.games, rows)
        return {"games": games, "done": all(g["status"] == "finished" for g in games)}

    def progress(self) -> dict[str, Any]:
        """Every participant's progress, for the experimenter's page: one dialogd listing."""
        rows = self.bridge.sessions()
        study = self.access.study
        participants = []
        for participant, plan in self.access.plans.items():
            learners = tuple(plan.learner(study.name, n) for n in range(len(plan.games)))
            games = _games_progress(learners, plan.games, rows)
            participants.append(
                {
                    "participant": participant,
                    "condition": plan.condition,
                    "games": games,
                    "finished": sum(g["status"] == "finished" for g in games),
                }
            )
        return {"kind": "progress", "study": study.name, "participants": participants}


def _games_progress(
    learners: tuple[str, ...], games: tuple[str, ...], rows: list[dict[str, Any]]
) -> list[dict[str, Any]]:
    """Each game of a plan: its learner, and the status and turn of its latest session."""
    out = []
    for learner, game in zip(learners, games, strict=True):
        mine = [r for r in rows if r["learner"] == learner and ".game-" not in r["session_id"]]
        finished = any(r["status"] == "finished" for r in mine)
        latest = mine[-1] if mine else None
        status = "finished" if finished else (latest["status"] if latest else "not started")
        out.append(
            {
                "game": game,
                "learner": learner,
                "status": status,
                "turn": latest["turn"] if latest else 0,
                "session": latest["session_id"] if latest else None,
            }
        )
    return out
