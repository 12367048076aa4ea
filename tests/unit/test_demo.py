"""The paper's example (section 4.3) comes out of the general mechanism."""

import json

from showme.clients.cli import main
from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.clients.presentation.session_report import describe

PAPER_ACTS = [
    "Start()",
    "RequestNewWinCondition()",
    "RequestInfo(1, Permute(), WinValue=None)",
    "RequestInfo(1, Translate(All), WinValue=None)",
    "RequestOtherPlayer()",
    "RequestNewWinCondition()",
    "RequestInfo(1, Rotate(All), WinValue=True)",
    "RequestInfo(1, WinProperty(quantity), WinValue=None)",
    "Finish()",
]


def _paper() -> dict:  # type: ignore[type-arg]
    return describe(run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS))


def test_scripted_demo_asks_the_papers_questions_in_order() -> None:
    turns = _paper()["turns"]
    assert [t["agent"]["formal"] for t in turns] == PAPER_ACTS
    assert [t["teacher"]["act"] for t in turns] == [
        "Start",
        "Inform",
        "Inform",
        "Inform",
        "Inform",
        "Inform",
        "Affirm",
        "Inform",
        "Finish",
    ]


def test_scripted_demo_learns_26_lines_with_precision_one() -> None:
    knowledge = _paper()["knowledge"]
    horizontals = [[r * 7 + c + i for i in range(4)] for r in range(6) for c in range(4)]
    expected = sorted([*horizontals, [6, 13, 20, 27], [6, 12, 18, 24]])
    assert knowledge["win_lines"] == expected
    assert len(knowledge["win_lines"]) == 26
    assert knowledge["precision"] == 1.0
    assert round(knowledge["coverage"] * 69) == 26
    properties = knowledge["properties"]
    assert all(properties[name]["right"] for name in ("order", "quantity", "other_player"))
    # the paper's seven questions never ask whether a longer line wins (it does)
    assert properties["longer"] == {"believed": None, "truth": True, "right": False}


def test_beliefs_start_on_none_and_tree_has_the_three_branches() -> None:
    paper = _paper()
    initial = paper["beliefs"]["initial"]
    assert initial["coordinate"] == {}
    assert all(v == {"None": 1.0} for k, v in initial.items() if k != "coordinate")
    rule1, rule2 = paper["beliefs"]["final"]
    assert rule1["vectors"]["translate"]["All"] == 1.0
    assert rule2["vectors"]["rotate"]["All"] == 1.0
    assert "All" not in rule2["vectors"]["translate"]
    branches = paper["tree"]["root"]["branches"]
    kinds = sorted((b["kind"], b["shape"]) for b in branches)
    assert kinds == [
        ("abstract", "horizontal line of 4"),
        ("specific", "anti-diagonal line of 4"),
        ("specific", "vertical line of 4"),
    ]


def test_demo_command_prints_the_json_object(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["demo", "--in-process", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert {"turns", "beliefs", "knowledge"} <= printed.keys()
    assert {"rules", "win_lines", "coverage", "precision"} <= printed["knowledge"].keys()
    assert printed["turns"][0]["agent"] == {
        "act": "Start",
        "formal": "Start()",
        "nl": printed["turns"][0]["agent"]["nl"],
    }


def test_demo_ends_saying_its_coverage_is_the_papers(capsys) -> None:  # type: ignore[no-untyped-def]
    """The summary's coverage 0.377 and "full knowledge: no" are the paper's own result, and
    the last line says so; the JSON a program reads carries no such sentence."""
    assert main(["demo", "--in-process"]) == 0
    out = capsys.readouterr().out.rstrip().splitlines()
    assert "coverage 0.377" in " ".join(out[-5:])
    assert out[-1].startswith("This is the paper's expected result")
    assert main(["demo", "--in-process", "--json"]) == 0
    assert "expected result" not in capsys.readouterr().out


def test_schema_command_exports_every_document(tmp_path) -> None:  # type: ignore[no-untyped-def]
    assert main(["schema", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert {"event.schema.json", "question.schema.json", "wire-message.schema.json"} <= set(names)
    event = json.loads((tmp_path / "event.schema.json").read_text())
    assert "TurnExchanged" in json.dumps(event)


def test_teach_in_process_shows_the_scripted_demonstrations(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    """`--script paper` holds in this process as over the wire: the teacher shows the
    paper's two demonstrations (a bottom row from column 1, then column 6 upwards), in a
    fresh session (what it says) and for a learner in a store (what the store holds)."""
    from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS
    from showme.schema.events import DemonstrationObserved
    from showme.service.store import open_store

    said = [f"cells {', '.join(map(str, cells))}" for cells in PAPER_DEMONSTRATIONS]
    base = ["teach", "--in-process", "--policy", "scripted", "--script", "paper", "--seed", "3"]
    assert main([*base, "--json"]) == 0
    spoken = [t["teacher"]["nl"] for t in json.loads(capsys.readouterr().out)["turns"]]
    shown = [s for s in said if any(s in nl for nl in spoken)]
    assert shown == said, spoken
    db = tmp_path / "l.db"
    assert main([*base, "--learner", "paper", "--db", str(db), "--json"]) == 0
    store = open_store(f"sqlite:///{db}")
    try:
        demos = [r.event.demonstration.pattern for r in store.read("paper")
                 if isinstance(r.event, DemonstrationObserved)]  # fmt: skip
    finally:
        store.close()
    assert tuple(demos) == PAPER_DEMONSTRATIONS
