"""The report of one teaching session, however it was run: the object `showme demo
--json` and `showme teach --json` print, and the transcript, beliefs and tree on screen."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from rich.console import Console

from showme.clients.presentation.display import belief_table, knowledge_summary, print_transcript
from showme.clients.presentation.pictures import tree_svg
from showme.clients.simulated.measure import knowledge_report
from showme.clients.simulated.result import SessionResult
from showme.schema.events import DemonstrationObserved, SpokenAct
from showme.schema.game import game_spec
from showme.service.knowledge.report import belief_report, empty_vector
from showme.service.knowledge.tree import knowledge_tree, tree_text


def spoken_side(spoken: SpokenAct) -> dict[str, str]:
    """One side of an exchange as the JSON output shows it (`act`, `formal`, `nl`)."""
    return {"act": spoken.act.type.replace("Teacher", ""), "formal": spoken.formal, "nl": spoken.nl}


def describe(result: SessionResult) -> dict[str, Any]:
    """The one object `showme demo --json` and `showme teach --json` print."""
    state = result.state
    knowledge = knowledge_report(state)
    knowledge["rules"] = belief_report(state)
    return {
        "game": state.game,
        "policy": state.policy,
        "seed": state.seed,
        "turns": [
            {
                "turn": e.turn,
                "agent": spoken_side(e.agent),
                "teacher": spoken_side(e.teacher),
                "boards": len(e.boards),
            }
            for e in result.exchanges
        ],
        "question_turns": result.question_turns,
        "beliefs": {"initial": empty_vector(), "final": belief_report(state)},
        "knowledge": knowledge,
        "tree": knowledge_tree(state),
    }


def print_session(result: SessionResult, as_json: bool, svg: Path | None = None) -> None:
    description = describe(result)
    if svg is not None:
        svg.write_text(tree_svg(game_spec(result.state.game), description["tree"]))
    if as_json:
        print(json.dumps(description, indent=2))
        return
    console = Console()
    spec = game_spec(result.state.game)
    boards = {
        e.turn: e.demonstration.board for e in result.events if isinstance(e, DemonstrationObserved)
    }
    console.rule(f"[bold]{spec.title}: {result.state.policy} policy, seed {result.state.seed}")
    print_transcript(console, spec, description, boards)
    console.print(belief_table(description))
    console.print("[bold]Learned extensive-form tree[/bold]")
    console.print(tree_text(description["tree"]), markup=False, highlight=False)
    console.print(knowledge_summary(description))
    if svg is not None:
        console.print(f"learned tree drawn in {svg}")
