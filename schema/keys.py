"""Every Zenoh key expression showme uses, under one configurable prefix.

One module so that the ACL rules in deploy/ and the code can never disagree about what a
process may touch. The prefix (default `showme`) lets two deployments share one network.

A teacher's identity (the common name of its certificate under the TLS router, `local`
on one trusted host) is a chunk of every key it uses, so the router's ACL confines each
teacher to its own keys and dialogd reads the caller's identity off the key it was asked
on. Layout (with the default prefix):

    showme/dialogd/<identity>/{start,resume,list,pause,pending,answer,stream}  dialogd's queryables
    showme/dialogd/<identity>/{game-start,game,game-move,game-judge}          its hosted games
    showme/dialogd/<identity>/place                   a teacher's disc on the robot's board
    showme/session/<owner>/<session>/{question,status}                         published per session
    showme/events/<owner>/<learner>/<session>                                  committed events
    showme/robot/{observe,place,render,reset}                  robotd's queryables (dialogd's only)
    showme/alive/{dialogd,robotd}                                              the daemons' tokens
    showme/alive/teacher/<identity>/<session>/<zid>                            a teacher's token

Names that become chunks (identities, learners, session ids) are 1-64 characters of
letters, digits, `.`, `_` and `-`, starting with a letter or digit (`NAME_PATTERN`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

DEFAULT_PREFIX = "showme"
DEFAULT_IDENTITY = "local"
SESSION_COMMANDS = (
    "start", "resume", "list", "pause", "pending", "answer", "stream",
    "game-start", "game", "game-move", "game-judge", "place",
)  # fmt: skip
ROBOT_SERVICES = ("observe", "place", "render", "reset")
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,63}")
NAME_RULE = "1-64 letters, digits, '.', '_' or '-', starting with a letter or digit"


def name_problem(name: str) -> str | None:
    """Why `name` cannot be a learner, session or identity (None: it can)."""
    if NAME_PATTERN.fullmatch(name):
        return None
    shown = name if len(name) <= 40 else name[:40] + "..."
    return f"{shown!r} is not a usable name: {NAME_RULE}"


def _chunk(name: str) -> str:
    """A name made safe as one key chunk: no separators or wildcards inside it."""
    problem = name_problem(name)
    if problem:
        raise ValueError(problem)
    return name


@dataclass(frozen=True)
class Keys:
    prefix: str = DEFAULT_PREFIX
    identity: str = DEFAULT_IDENTITY
    """Whose keys these are: the teacher (or daemon) that asks, and subscribes."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "prefix", self.prefix.strip("/") or DEFAULT_PREFIX)
        _chunk(self.identity)

    def dialogd(self, command: str) -> str:
        """Where this identity sends a session command."""
        if command not in SESSION_COMMANDS:
            raise ValueError(f"no dialogd command {command!r}")
        return f"{self.prefix}/dialogd/{self.identity}/{command}"

    def dialogd_served(self, command: str) -> str:
        """What dialogd serves: the command, from any identity."""
        if command not in SESSION_COMMANDS:
            raise ValueError(f"no dialogd command {command!r}")
        return f"{self.prefix}/dialogd/*/{command}"

    def caller_of(self, key: str) -> str:
        """The identity a dialogd command was sent by (the chunk after `dialogd/`)."""
        parts = str(key).split("/")
        base = self.prefix.count("/") + 1
        return parts[base + 1] if len(parts) > base + 2 else DEFAULT_IDENTITY

    def question(self, session_id: str, owner: str | None = None) -> str:
        return (
            f"{self.prefix}/session/{_chunk(owner or self.identity)}/{_chunk(session_id)}/question"
        )

    def status(self, session_id: str, owner: str | None = None) -> str:
        return f"{self.prefix}/session/{_chunk(owner or self.identity)}/{_chunk(session_id)}/status"

    def session_all(self, session_id: str) -> str:
        return f"{self.prefix}/session/{self.identity}/{_chunk(session_id)}/*"

    def events(self, learner: str, session_id: str, owner: str | None = None) -> str:
        who = _chunk(owner or self.identity)
        return f"{self.prefix}/events/{who}/{_chunk(learner)}/{_chunk(session_id)}"

    def events_of(self, learner: str = "*") -> str:
        return f"{self.prefix}/events/{self.identity}/{learner}/*"

    def robot(self, service: str) -> str:
        if service not in ROBOT_SERVICES:
            raise ValueError(f"no robot service {service!r}")
        return f"{self.prefix}/robot/{service}"

    def alive(self, process: str) -> str:
        return f"{self.prefix}/alive/{process}"

    def teacher_alive(self, session_id: str, teacher_id: str) -> str:
        who, sid = self.identity, _chunk(session_id)
        return f"{self.prefix}/alive/teacher/{who}/{sid}/{_chunk(teacher_id)}"

    def teachers_alive(self) -> str:
        return f"{self.prefix}/alive/teacher/**"

    def session_of_teacher(self, key: str) -> tuple[str, str] | None:
        """(identity, session) of a teacher's liveliness key."""
        parts = str(key).split("/")
        base = self.prefix.count("/") + 1
        if len(parts) != base + 5 or parts[base : base + 2] != ["alive", "teacher"]:
            return None
        return parts[base + 2], parts[base + 3]

    def alive_all(self) -> str:
        return f"{self.prefix}/alive/**"
