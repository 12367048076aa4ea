"""Every Zenoh key expression showme uses, under one configurable prefix.

One module so that the ACL rules in deploy/ and the code can never disagree about what a
process may touch. The prefix (default `showme`) lets two deployments share one network.

Layout (with the default prefix):

    showme/dialogd/{start,resume,list,pause,pending,answer,stream}   queryables of dialogd
    showme/session/<session>/question                                questions, published
    showme/session/<session>/status                                  running/paused/finished
    showme/events/<learner>/<session>                                committed events
    showme/robot/{observe,place,render,reset}                        queryables of robotd
    showme/alive/{dialogd,robotd,teacher/<session>/<id>}             liveliness tokens
"""

from __future__ import annotations

from dataclasses import dataclass

DEFAULT_PREFIX = "showme"
SESSION_COMMANDS = ("start", "resume", "list", "pause", "pending", "answer", "stream")
ROBOT_SERVICES = ("observe", "place", "render", "reset")


def _chunk(name: str) -> str:
    """A name made safe as one key chunk: no separators or wildcards inside it."""
    if not name or any(c in name for c in "/*$?#"):
        raise ValueError(f"{name!r} cannot be part of a key expression")
    return name


@dataclass(frozen=True)
class Keys:
    prefix: str = DEFAULT_PREFIX

    def __post_init__(self) -> None:
        object.__setattr__(self, "prefix", self.prefix.strip("/") or DEFAULT_PREFIX)

    def dialogd(self, command: str) -> str:
        if command not in SESSION_COMMANDS:
            raise ValueError(f"no dialogd command {command!r}")
        return f"{self.prefix}/dialogd/{command}"

    def question(self, session_id: str) -> str:
        return f"{self.prefix}/session/{_chunk(session_id)}/question"

    def status(self, session_id: str) -> str:
        return f"{self.prefix}/session/{_chunk(session_id)}/status"

    def session_all(self, session_id: str) -> str:
        return f"{self.prefix}/session/{_chunk(session_id)}/*"

    def events(self, learner: str, session_id: str) -> str:
        return f"{self.prefix}/events/{_chunk(learner)}/{_chunk(session_id)}"

    def events_of(self, learner: str = "*") -> str:
        return f"{self.prefix}/events/{learner}/*"

    def robot(self, service: str) -> str:
        if service not in ROBOT_SERVICES:
            raise ValueError(f"no robot service {service!r}")
        return f"{self.prefix}/robot/{service}"

    def alive(self, process: str) -> str:
        return f"{self.prefix}/alive/{process}"

    def teacher_alive(self, session_id: str, teacher_id: str) -> str:
        return f"{self.prefix}/alive/teacher/{_chunk(session_id)}/{_chunk(teacher_id)}"

    def alive_all(self) -> str:
        return f"{self.prefix}/alive/**"
