"""What the page shows of a learner's knowledge: the belief vectors (Figure 3) and the
learned tree (Figure 4), refolded as each committed event arrives.

The view is the learner's own fold (`evolve`) over the events dialogd publishes after each
commit, so the page shows what the robot believes, never a second opinion: no true rules
are read here, so nothing is scored (a person teaching does not need the oracle's verdict).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from showme.clients.presentation.pictures import tree_svg
from showme.schema.events import Event
from showme.schema.game import game_spec
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.report import belief_report
from showme.service.knowledge.tree import knowledge_tree


class LearnerView:
    """A learner folded from its stream; `add` takes events in stream order."""

    def __init__(self, events: Iterable[Event] = ()) -> None:
        self.state = LearnerState()
        for event in events:
            self.state = evolve(self.state, event)

    @property
    def version(self) -> int:
        return self.state.version

    def add(self, stream_version: int, event: Event) -> bool:
        """Fold the event if it is the next one; False when one was missed (re-read then)."""
        if stream_version <= self.state.version:
            return True  # already folded (read with the stream, then published)
        if stream_version != self.state.version + 1:
            return False
        self.state = evolve(self.state, event)
        return True

    def payload(self) -> dict[str, Any]:
        """The page's `knowledge` message."""
        state = self.state
        if not state.game:
            return {"kind": "knowledge", "beliefs": [], "tree_svg": "", "recognised": 0}
        tree = knowledge_tree(state)
        return {
            "kind": "knowledge",
            "beliefs": belief_report(state),
            "tree_svg": tree_svg(game_spec(state.game), tree),
            "branches": len(tree["root"]["branches"]),
            "recognised": len(state.recognised()),
            "turn": state.turn,
        }
