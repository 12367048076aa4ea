"""Commands over the event store: sessions, show, export, import, replay, db, bench store."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from showme.clients.cli.values import existing_file
from showme.clients.presentation.display import print_transcript
from showme.clients.presentation.session_report import spoken_side
from showme.clients.study.table_files import FORMATS, ExportError, write_tables
from showme.clients.study.tables import TABLES, Tables, stream_tables
from showme.schema.events import BeliefUpdated, DemonstrationObserved, Event, TurnExchanged
from showme.schema.game import game_spec
from showme.service.dialog.replay import check_log
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.report import belief_report
from showme.service.sessions.checks import CONTROL
from showme.service.sessions.learners import load_learner
from showme.service.sessions.policy_file import shipped_policies
from showme.service.sessions.writers import refuse_if_served
from showme.service.store import open_store, resolve_db_url, upgrade_database
from showme.service.store.jsonl import import_jsonl, parse_jsonl, record_to_line
from showme.service.store.rows import decode_record


def _store(args: argparse.Namespace) -> Any:
    return open_store(resolve_db_url(args.db))


def cmd_sessions(args: argparse.Namespace) -> int:
    store = _store(args)
    rows = store.sessions(learner=args.learner)
    # Whose each learner is: the identity that started its first session (`local`, the
    # default identity, for one trusted host and for every session from before identities).
    owners = {stream: load_learner(store, stream).owner for stream in {r.stream_id for r in rows}}
    questions = _questions(store, {r.stream_id for r in rows})
    store.close()
    if args.json:
        listed = [
            {**_summary(r), "owner": owners[r.stream_id], "questions": questions.get(r.session_id)}
            for r in rows
        ]
        print(json.dumps(listed, indent=2, default=str))
        return 0
    table = Table(title=f"sessions in {resolve_db_url(args.db)}")
    columns = ("session", "learner", "owner", "game", "policy", "status", "turns", "started")
    for column in (*columns, "reason"):
        table.add_column(column, no_wrap=column != "reason")
    for r in rows:
        cells = (r.session_id, r.learner, owners[r.stream_id], r.game, r.policy, r.status)
        started = r.started_at.strftime("%Y-%m-%d %H:%M:%S")
        turns = str(questions.get(r.session_id, r.turns))
        table.add_row(*map(_shown, (*cells, turns, started, r.reason or "")))
    console = Console(width=max(140, Console().width))
    console.print(table)
    console.print(
        "turns: question exchanges, Start and Finish not counted, as showme eval counts them "
        "(a game: its moves)",
        style="dim",
        markup=False,
    )
    return 0


def _shown(text: str) -> str:
    """A stored text as a terminal can show it harmlessly: control characters written as
    escapes (a store may hold an imported log dialogd never checked), markup as text."""
    return escape(CONTROL.sub(lambda found: found.group().encode("unicode_escape").decode(), text))


def _questions(store: Any, streams: set[str]) -> dict[str, int]:
    """Each session's question exchanges, every exchange but Start and Finish: the row's
    `turns` counts those two as well (a game's row counts its moves, and is left out)."""
    found: dict[str, int] = {}
    for stream in streams:
        for record in store.read(stream):
            event = record.event
            if isinstance(event, TurnExchanged):
                asked = event.agent.act.type not in ("Start", "Finish")
                found[event.session_id] = found.get(event.session_id, 0) + asked
    return found


def _summary(row: Any) -> dict[str, Any]:
    return {k: getattr(row, k) for k in row.__dataclass_fields__}


def _transcript(stream_events: list[Event], session_id: str) -> list[dict[str, Any]]:
    """Every exchange of the session with the beliefs right after it."""
    state = LearnerState()
    turns: list[dict[str, Any]] = []
    for event in stream_events:
        state = evolve(state, event)
        if event.session_id != session_id:
            continue
        if isinstance(event, TurnExchanged):
            turns.append(
                {
                    "turn": event.turn,
                    "agent": spoken_side(event.agent),
                    "teacher": spoken_side(event.teacher),
                    "boards": len(event.boards),
                }
            )
        if turns and isinstance(event, TurnExchanged | BeliefUpdated | DemonstrationObserved):
            turns[-1]["beliefs"] = belief_report(state)
    return turns


def cmd_show(args: argparse.Namespace) -> int:
    store = _store(args)
    summary = store.session(args.session)
    if summary is None:
        store.close()
        print(f"showme: no session {args.session!r} in {resolve_db_url(args.db)}", file=sys.stderr)
        return 2
    events = [r.event for r in store.read(summary.stream_id)]
    store.close()
    turns = _transcript(events, args.session)
    if args.json:
        print(json.dumps({"session": _summary(summary), "turns": turns}, indent=2, default=str))
        return 0
    console = Console()
    spec = game_spec(summary.game)
    boards = {
        e.turn: e.demonstration.board
        for e in events
        if isinstance(e, DemonstrationObserved) and e.session_id == args.session
    }
    console.rule(
        f"session {args.session}: learner {summary.learner}, {spec.title}, {summary.status}"
    )
    print_transcript(console, spec, {"turns": turns}, boards)
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    """JSON Lines (the log itself, to import or replay elsewhere) or the study tables
    (`docs/study.md`); nothing is written unless everything asked for was found."""
    store = _store(args)
    try:
        streams = _export_streams(store, args)
        if args.format == "jsonl":
            count = _export_log(store, args.output, streams, args.session)
            print(f"exported {count} events to {args.output}")
            return 0
        tables = Tables()
        for stream in streams:
            tables.extend(stream_tables(store.read(stream)))
        if args.session:
            tables = _only_session(tables, args.session)
        paths = write_tables(tables, args.output, args.format)
    except ExportError as error:
        print(f"showme export: {error}; nothing was written", file=sys.stderr)
        return 2
    finally:
        store.close()
    rows = ", ".join(f"{len(tables.rows(p.stem))} {p.stem}" for p in paths)
    print(f"exported {rows} to {args.output}/ ({', '.join(p.name for p in paths)})")
    return 0


def _export_streams(store: Any, args: argparse.Namespace) -> list[str]:
    """The learners' streams to export, or an ExportError naming what is not there."""
    where = resolve_db_url(args.db)
    if args.session:
        summary = store.session(args.session)
        if summary is None:
            raise ExportError(f"no session {args.session!r} in {where}")
        return [summary.stream_id]
    streams = sorted({r.stream_id for r in store.sessions(learner=args.learner)})
    if not streams:
        raise ExportError(
            f"no learner {args.learner!r} in {where}" if args.learner else f"no sessions in {where}"
        )
    return streams


def _export_log(store: Any, output: Path, streams: list[str], session: str | None) -> int:
    """Every record read before the file is opened, written beside it and renamed."""
    if session:
        records = store.read_records(session_id=session)
    else:
        records = [r for s in streams for r in store.read_records(stream_id=s)]
    if output.is_dir():
        raise ExportError(f"{output} is a folder: JSON Lines go into a file (-o FILE)")
    partial = output.with_name(f".{output.name}.partial")
    try:
        with partial.open("w", encoding="utf-8") as out:
            out.writelines(record_to_line(record) + "\n" for record in records)
        partial.replace(output)
    except OSError as error:
        partial.unlink(missing_ok=True)
        raise ExportError(f"cannot write {output} ({error.strerror})") from None
    return len(records)


def _only_session(tables: Tables, session: str) -> Tables:
    return Tables(**{n: [r for r in tables.rows(n) if r["session"] == session] for n in TABLES})


def cmd_import(args: argparse.Namespace) -> int:
    store = _store(args)
    try:
        refuse_if_served(store, "import")
        count = import_jsonl(store, args.file)
    finally:
        store.close()
    print(f"imported {count} events from {args.file}")
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    records = parse_jsonl(args.file.read_text().splitlines(), str(args.file))
    streams: dict[str, list[Event]] = {}
    for record in records:
        streams.setdefault(record.stream_id, []).append(decode_record(record))
    results = []
    for stream, events in streams.items():
        divergence = check_log(events, shipped_policies())
        results.append(
            {
                "stream": stream,
                "events": len(events),
                "divergence": None if divergence is None else str(divergence),
            }
        )
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        for r in results:
            verdict = (
                "reproduced exactly"
                if r["divergence"] is None
                else f"DIVERGES at {r['divergence']}"
            )
            print(f"{r['stream']}: {r['events']} events, {verdict}")
    return 1 if any(r["divergence"] for r in results) else 0


def cmd_db_upgrade(args: argparse.Namespace) -> int:
    url = resolve_db_url(args.db)
    print(f"{url} is at revision {upgrade_database(url)}")
    return 0


LONG_LOG = 100_000
"""The long log of `showme bench store --long`."""


def cmd_bench_store(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.progress import Progress

    from showme.clients.bench.store import run
    from showme.clients.bench.store_figures import print_table, steps_of

    lengths = tuple(sorted({*args.lengths, *((LONG_LOG,) if args.long else ())}))
    if min(lengths) < 1 or args.exchanges < 1:
        raise SystemExit("showme bench store: --lengths and --exchanges must be 1 or more")
    with Progress(console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task("bench store", total=steps_of(lengths, on_logs=True))
        begun: list[str] = []

        def step(what: str) -> None:
            progress.update(task, description=what, completed=len(begun))
            begun.append(what)

        result = run(lengths, args.exchanges, step)
    if args.json:
        print(json.dumps(result))
    else:
        print_table(result)
    return 0


def _db(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--db", help="database URL or SQLite path (default: $SHOWME_DB, then the user data dir)"
    )


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sessions", help="list teaching sessions and games, and whose each learner is (owner)"
    )
    _db(p)
    p.add_argument("--learner", help="only this learner's sessions")
    p.add_argument("--json", action="store_true", help="print a JSON list")
    p.set_defaults(run=cmd_sessions)
    p = sub.add_parser("show", help="one session's transcript and the beliefs after every turn")
    _db(p)
    p.add_argument("session", help="a session id (showme sessions lists them)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=cmd_show)
    p = sub.add_parser(
        "export",
        help="write events as JSON Lines, or as tables for analysis (csv, parquet)",
        description="JSON Lines: the event log, as stored, to import or replay elsewhere "
        "(-o FILE). csv or parquet: tidy tables in the folder -o DIR: exchanges, beliefs and "
        "sessions (every column in docs/study.md).",
    )
    _db(p)
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--session", help="one session (its learner's earlier knowledge counts)")
    which.add_argument("--learner", help="every session of one learner")
    which.add_argument("--all", action="store_true", help="every learner in the database")
    p.add_argument(
        "--format",
        choices=FORMATS,
        default="jsonl",
        help="jsonl (default): the log; csv or parquet: the tables (one file each)",
    )
    p.add_argument(
        "-o", "--output", type=Path, required=True, help="jsonl: a file; csv, parquet: a folder"
    )
    p.set_defaults(run=cmd_export)
    p = sub.add_parser("import", help="read a JSON Lines log into the database, all or nothing")
    _db(p)
    p.add_argument("file", type=existing_file, help="a JSON Lines log (showme export)")
    p.set_defaults(run=cmd_import)
    p = sub.add_parser(
        "replay", help="re-run a log through the current code; exit 1 on a divergence"
    )
    p.add_argument("file", type=existing_file, help="a JSON Lines log (showme export)")
    p.add_argument("--json", action="store_true", help="print a JSON list, one object per stream")
    p.set_defaults(run=cmd_replay)
    db = sub.add_parser("db", help="database maintenance")
    db_sub = db.add_subparsers(dest="db_command", required=True)
    p = db_sub.add_parser("upgrade", help="migrate the database to the newest schema")
    _db(p)
    p.set_defaults(run=cmd_db_upgrade)


def register_bench(bench_sub: Any) -> None:
    p = bench_sub.add_parser("store", help="append, resume and replay figures of the event store")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--lengths",
        type=int,
        nargs="+",
        default=[1000, 10000],
        help="log lengths (events) for the resume figures (default 1000 10000)",
    )
    p.add_argument(
        "--long",
        action="store_true",
        help=f"also a log of {LONG_LOG:,} events (a few minutes more, and more memory: "
        "resuming it without a snapshot reads it whole)",
    )
    p.add_argument(
        "--exchanges",
        type=int,
        default=1000,
        help="exchanges appended per durability mode (default 1000)",
    )
    p.set_defaults(run=cmd_bench_store)
