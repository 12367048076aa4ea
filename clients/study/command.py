"""`showme study`: write a study file, check it (with its assignment), report its results.

`init` writes the commented template; `check` validates a study file and shows who is
assigned to what; `serve` serves it to its participants (`serve.py`); `report` reads the
study's sessions from the event store (or the tables that `showme export` wrote) and gives
the figures of each condition (docs/study.md).
"""

from __future__ import annotations

import argparse
import json
import sys
from importlib.resources import files
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from showme.clients.study.assignment import Plan, assign, full_rotation
from showme.clients.study.study_file import StudyFile, StudyFileError, load_study


def template_text() -> str:
    return (files("showme.clients.study") / "template.toml").read_text()


def cmd_init(args: argparse.Namespace) -> int:
    path: Path = args.file
    if path.exists():
        print(f"showme study init: {path} exists: give another file name", file=sys.stderr)
        return 2
    try:
        path.write_text(template_text())
    except OSError as error:
        print(f"showme study init: cannot write {path} ({error.strerror})", file=sys.stderr)
        return 2
    print(f"wrote {path}: edit it, then run showme study check {path}")
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    study = load_study(args.file)
    plans = assign(study)
    if args.json:
        document = {
            "study": study.model_dump(mode="json"),
            "plans": [_plan_row(study, p) for p in plans],
        }
        print(json.dumps(document, indent=2))
        return 0
    console = Console()
    console.print(
        f"{args.file}: study {study.name!r}, {study.participants} participants, "
        f"{len(study.conditions)} conditions, {len(study.games)} games, "
        f"{study.assignment.method} assignment"
    )
    rotation = full_rotation(study)
    if study.assignment.method == "counterbalanced" and study.participants % rotation:
        console.print(
            f"note: one full counterbalanced rotation takes {rotation} participants; "
            f"{study.participants} is not a multiple of it, so the last are not balanced"
        )
    table = Table(title="who teaches what")
    for column in ("participant", "condition", "policy", "games, in order", "learners"):
        table.add_column(column)
    for plan in plans:
        row = _plan_row(study, plan)
        table.add_row(
            plan.participant,
            plan.condition,
            row["policy"],
            ", ".join(plan.games),
            ", ".join(row["learners"]),
        )
    console.print(table)
    return 0


def _plan_row(study: StudyFile, plan: Plan) -> dict[str, Any]:
    return {
        "participant": plan.participant,
        "condition": plan.condition,
        "policy": study.condition(plan.condition).policy,
        "games": list(plan.games),
        "learners": [plan.learner(study.name, i) for i in range(len(plan.games))],
    }


def cmd_report(args: argparse.Namespace) -> int:
    from showme.clients.study.report import FIGURES, condition_figures, study_sessions
    from showme.clients.study.table_files import ExportError, read_table
    from showme.service.store import resolve_db_url

    study = load_study(args.file)
    if args.tables:
        source = f"{args.tables}/"
        try:
            recorded = read_table(args.tables, "sessions")
        except ExportError as error:
            raise StudyFileError(str(error)) from None
    else:
        source = resolve_db_url(args.db)
        recorded = _stored_sessions(study, source, args.any_learner)
    sessions = study_sessions(study, recorded)
    figures = condition_figures(study, sessions, by_game=args.by_game)
    if args.output:
        _plot(study, figures, args.output)
    if args.json:
        print(json.dumps({"study": study.name, "source": source, "conditions": figures}, indent=2))
        return 0
    table = Table(
        title=f"study {study.name}: {len(sessions)} sessions in {source} "
        "(turns, coverage, precision, duration: means per session)"
    )
    columns = ("condition", *(("game",) if args.by_game else ()), "policy", *FIGURES)
    for column in columns:
        name = column in ("condition", "game", "policy")
        table.add_column(
            _LABELS.get(column, column), justify="left" if name else "right", no_wrap=name
        )
    for row in figures:
        table.add_row(*(_cell(row[c]) for c in columns))
    Console(width=max(140, Console().width)).print(table)
    if args.output:
        print(f"wrote {args.output}")
    return 0


_LABELS = {
    "turns_mean": "turns",
    "coverage_mean": "coverage",
    "precision_mean": "precision",
    "full_knowledge_rate": "full knowledge",
    "duration_s_mean": "duration s",
}


def _stored_sessions(study: StudyFile, url: str, any_learner: bool) -> list[dict[str, Any]]:
    from showme.clients.study.tables import Tables, stream_tables
    from showme.service.store import open_store

    store = open_store(url)
    try:
        tables = Tables()
        for stream in sorted({r.stream_id for r in store.sessions()}):
            if stream.startswith(f"{study.name}-") or any_learner:
                tables.extend(stream_tables(store.read(stream)))
    finally:
        store.close()
    return tables.sessions


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def _plot(study: StudyFile, figures: list[dict[str, Any]], output: Path) -> None:
    from showme.clients.study.report import figures_plot

    if output.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise StudyFileError(f"-o {output}: the plot's file must end in .png, .svg or .pdf")
    output.parent.mkdir(parents=True, exist_ok=True)
    figures_plot(study, figures).savefig(output, dpi=150)


def _run(command: Any) -> Any:
    """A study file's problem is one line and exit 2, whatever the subcommand."""

    def run(args: argparse.Namespace) -> int:
        try:
            return int(command(args))
        except StudyFileError as error:
            print(f"showme study: {error}", file=sys.stderr)
            return 2

    return run


def register(sub: Any) -> None:
    study = sub.add_parser(
        "study",
        help="studies with many participants: write and check a study file, report results",
        description="A study file (TOML) names the games, the conditions compared and how "
        "participants are assigned; docs/study.md describes every field.",
    )
    study_sub = study.add_subparsers(dest="study_command", required=True)
    p = study_sub.add_parser("init", help="write a commented study file to edit")
    p.add_argument("file", nargs="?", type=Path, default=Path("study.toml"))
    p.set_defaults(run=_run(cmd_init))
    p = study_sub.add_parser("check", help="validate a study file and show the assignment")
    p.add_argument("file", type=Path)
    p.add_argument("--json", action="store_true", help="the study and every plan as JSON")
    p.set_defaults(run=_run(cmd_check))
    p = study_sub.add_parser(
        "report",
        help="the figures of each condition from the study's recorded sessions",
        description="Reads the sessions recorded with this study's name (params.study) "
        "from the event store, or from the sessions table of showme export (--tables): "
        "per condition the participants, sessions, mean question "
        "turns, mean coverage and precision by the true rules, the share of sessions that "
        "ended in full knowledge, and the mean duration.",
    )
    p.add_argument("file", type=Path, help="the study file")
    p.add_argument(
        "--db", help="database URL or SQLite path (default: $SHOWME_DB, then the user data dir)"
    )
    p.add_argument(
        "--tables",
        type=Path,
        help="read the sessions table that showme export wrote in this folder, not the store",
    )
    p.add_argument("--by-game", action="store_true", help="one row per condition and game")
    p.add_argument(
        "--any-learner",
        action="store_true",
        help="look in every learner, not only those named <study>-<participant>-<n>",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("-o", "--output", type=Path, help="also plot the figures (.png, .svg, .pdf)")
    p.set_defaults(run=_run(cmd_report))
    from showme.clients.study.serve import add_serve_command, cmd_serve

    add_serve_command(study_sub).set_defaults(run=_run(cmd_serve))
