"""Commands over the event store: sessions, show, export, import, replay, db, bench store."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from showme.clients.cli.values import existing_file
from showme.clients.presentation.display import print_transcript
from showme.clients.presentation.session_report import spoken_side
from showme.schema.events import BeliefUpdated, DemonstrationObserved, Event, TurnExchanged
from showme.schema.game import game_spec
from showme.service.dialog.replay import check_log
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.report import belief_report
from showme.service.sessions.learners import load_learner
from showme.service.sessions.writers import refuse_if_served
from showme.service.store import open_store, resolve_db_url, upgrade_database
from showme.service.store.jsonl import export_jsonl, import_jsonl, parse_jsonl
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
        table.add_row(
            r.session_id,
            r.learner,
            owners[r.stream_id],
            r.game,
            r.policy,
            r.status,
            str(questions.get(r.session_id, r.turns)),
            r.started_at.strftime("%Y-%m-%d %H:%M:%S"),
            r.reason or "",
        )
    console = Console(width=max(140, Console().width))
    console.print(table)
    console.print(
        "turns: question exchanges, Start and Finish not counted, as showme eval counts them "
        "(a game: its moves)",
        style="dim",
        markup=False,
    )
    return 0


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
    store = _store(args)
    try:
        # What is asked for must exist before the file is opened: a mistyped name leaves
        # no empty log behind to be imported or replayed later as if it said something.
        if args.session:
            if store.session(args.session) is None:
                return _nothing_to_export(f"no session {args.session!r}", args.db)
        else:
            streams = sorted({r.stream_id for r in store.sessions(learner=args.learner)})
            if not streams:
                return _nothing_to_export(f"no learner {args.learner!r}", args.db)
        with args.output.open("w") as out:
            if args.session:
                count = export_jsonl(store, out, session_id=args.session)
            else:
                count = sum(export_jsonl(store, out, stream_id=s) for s in streams)
    finally:
        store.close()
    print(f"exported {count} events to {args.output}")
    return 0


def _nothing_to_export(what: str, db: str | None) -> int:
    print(f"showme export: {what} in {resolve_db_url(db)}; nothing was written", file=sys.stderr)
    return 2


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
        divergence = check_log(events)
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


def cmd_bench_store(args: argparse.Namespace) -> int:
    from showme.clients.bench.store import run
    from showme.clients.bench.store_figures import print_table

    result = run(tuple(args.lengths), args.exchanges)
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
    p = sub.add_parser("export", help="write a session's or a learner's events as JSON Lines")
    _db(p)
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--session", help="one session's events")
    which.add_argument("--learner", help="every event of this learner's stream")
    p.add_argument("-o", "--output", type=Path, required=True, help="the JSON Lines file to write")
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
        default=[1000, 10000, 100000],
        help="log lengths (events) for the resume figures",
    )
    p.add_argument(
        "--exchanges", type=int, default=2000, help="exchanges appended per durability mode"
    )
    p.set_defaults(run=cmd_bench_store)
