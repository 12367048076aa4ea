"""`showme study serve STUDY`: the web server a study's participants and experimenter open.

It loads the study and its plans, keeps the secret that signs the links (a file of 32
random bytes, mode 0600, made on the first start and read on every later one, so the links
survive a restart; a new file revokes every link), serves the teacher's page
(`clients/web`), attached to dialogd or with dialogd and robotd of its own, and once the
page listens prints (and with `--links` writes) one link per participant and one for the
experimenter.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import secrets
import sys
import time
from pathlib import Path
from urllib.parse import urlsplit

from showme.bus import add_bus_options, bus_from_args
from showme.clients.study.access import Access
from showme.clients.study.study_file import StudyFile, StudyFileError, load_study
from showme.clients.web.daemons import DEFAULT_ENDPOINT, add_daemon_options, daemons
from showme.clients.web.tokens import MIN_SECRET_BYTES
from showme.schema.game import builtin_games

DAY_S = 86_400


def secret_path(args: argparse.Namespace, study: StudyFile) -> Path:
    """`--secret`, else beside the database (a SQLite file), else in the user data dir."""
    if args.secret:
        return Path(args.secret)
    import platformdirs

    from showme.service.store import resolve_db_url

    url = resolve_db_url(args.db)
    if url.startswith("sqlite:///"):
        return Path(urlsplit(url).path).with_name(f"{study.name}.study-secret")
    return platformdirs.user_data_path("showme") / f"{study.name}.study-secret"


def load_secret(path: Path) -> bytes:
    """The secret in `path`, made (mode 0600) when there is none yet."""
    if path.exists():
        secret = path.read_bytes()
        if len(secret) < MIN_SECRET_BYTES:
            raise StudyFileError(
                f"{path}: a study secret has at least {MIN_SECRET_BYTES} bytes; delete the file "
                "to make a new one (which revokes every link)"
            )
        return secret
    path.parent.mkdir(parents=True, exist_ok=True)
    secret = secrets.token_bytes(MIN_SECRET_BYTES)
    descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(descriptor, "wb") as out:
        out.write(secret)
    return secret


def links(access: Access, base: str, expires: int) -> list[dict[str, str]]:
    """One row per participant (id, condition, link) and the experimenter's, last."""
    rows = [
        {
            "participant": pid,
            "condition": plan.condition,
            "link": f"{base}/?token={access.link_token(pid, expires)}",
        }
        for pid, plan in access.plans.items()
    ]
    token = access.link_token(None, expires)
    rows.append({"participant": "experimenter", "condition": "", "link": f"{base}/?token={token}"})
    return rows


def link_base(args: argparse.Namespace, served: str) -> str:
    """Where participants reach the server: the first `--allow-origin` when given (a proxy
    in front, or this host's name on its network), else the address served."""
    from showme.clients.web.guard import origin_of

    given = [origin_of(o) for o in args.allow_origin or ()]
    return next((o for o in given if o), served)


def _write_links(path: Path, rows: list[dict[str, str]]) -> None:
    partial = path.with_name(path.name + ".partial")
    with partial.open("w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=["participant", "condition", "link"])
        writer.writeheader()
        writer.writerows(rows)
    partial.chmod(0o600)  # a link is a participant's key
    partial.replace(path)


def cmd_serve(args: argparse.Namespace) -> int:
    from showme.clients.study.desk import Desk
    from showme.clients.web.app import build_app
    from showme.clients.web.bridge import WebBridge
    from showme.clients.web.command import page_address, serve, serving_problem

    study = load_study(args.file)
    files = [g for g in study.games if g not in builtin_games()]
    if files:
        raise StudyFileError(
            f"{args.file}: study serve teaches shipped games (`showme games`); {files[0]} is a "
            "game file, which the dialogd it talks to does not know by name"
        )
    if args.days <= 0:
        raise StudyFileError(f"--days wants a number of days above 0, not {args.days:g}")
    problem = serving_problem(args, participants=True)
    if problem:
        print(f"showme study serve: {problem}", file=sys.stderr)
        return 2
    access = Access(study, load_secret(secret_path(args, study)))
    expires = int(time.time() + args.days * DAY_S)
    rows = links(access, link_base(args, page_address(args)), expires)
    with daemons(args, "showme study serve") as where:
        bus = bus_from_args(
            args, default_connect=DEFAULT_ENDPOINT, mode="peer", who="showme study serve"
        )
        try:
            bridge = WebBridge(bus)
            bridge.open()
            serve(
                build_app(bridge, Desk(access, bridge)),
                args,
                on_listening=lambda: _announce(args, study, rows, where, expires),
            )
        finally:
            bus.close()
    return 0


def _announce(
    args: argparse.Namespace, study: StudyFile, rows: list[dict[str, str]], where: str, exp: int
) -> None:
    """The links, printed and written once the page answers them."""
    if args.links:
        _write_links(args.links, rows)
    until = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(exp))
    if args.json:
        print(json.dumps({"study": study.name, "expires": exp, "links": rows}), flush=True)
    else:
        print(f"study {study.name}: {len(rows) - 1} participants; links valid until {until}")
        for row in rows:
            print(f"  {row['participant']:<12} {row['condition']:<12} {row['link']}")
        print(flush=True)
    wrote = f"; links in {args.links}" if args.links else ""
    print(f"showme study serve: dialogd at {where}{wrote}", file=sys.stderr, flush=True)


def add_serve_command(study_sub: argparse._SubParsersAction) -> argparse.ArgumentParser:  # type: ignore[type-arg]
    from showme.clients.web.command import add_serving_options

    p: argparse.ArgumentParser = study_sub.add_parser(
        "serve",
        help="serve the study: a link for each participant and one for the experimenter",
        description="Serves the teacher's page to the study's participants. Each link "
        "carries a token signed with the server's secret: a participant's opens only their "
        "own learners and sessions, taught in their plan's order under their condition; "
        "the experimenter's shows every participant's progress. docs/study.md has more.",
    )
    p.add_argument("file", type=Path, help="the study file")
    p.add_argument(
        "--links", type=Path, metavar="FILE", help="also write the links as CSV (mode 0600)"
    )
    p.add_argument(
        "--days", type=float, default=30.0, help="how long the links are valid (30 days)"
    )
    p.add_argument(
        "--secret",
        metavar="FILE",
        help="the secret that signs the links (default: <study>.study-secret beside a SQLite "
        "--db, else in the user data dir); made when missing",
    )
    p.add_argument("--json", action="store_true", help="print the links as one JSON object")
    add_bus_options(p)
    add_serving_options(p)
    add_daemon_options(p)
    return p
