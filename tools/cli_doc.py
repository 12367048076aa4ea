"""Write docs/cli.md, the reference of every command and option, from the argparse parsers
themselves, so that the reference says what the commands take and cannot drift from them
(`tests/unit/test_cli_doc.py` compares the file with this output).

    python tools/cli_doc.py            # rewrite docs/cli.md
    python tools/cli_doc.py --check    # exit 1 when docs/cli.md differs
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

DOC = Path(__file__).resolve().parents[1] / "docs" / "cli.md"

HEADER = """# Command reference

Every command and option of `showme`, `dialogd` and `robotd`, generated from their parsers
by `python tools/cli_doc.py` (a test checks that this file is what the tool writes). The
guide is the [README](../README.md); what the figures are is in
[learning.md](learning.md) and [performance.md](performance.md).

Every command that prints something a program may read takes `--json`. A user error
(a bad option, a missing file, a game that cannot be won) is one line on stderr and exit
status 2; nothing is written.
"""


class _Captured(Exception):
    def __init__(self, parser: argparse.ArgumentParser) -> None:
        self.parser = parser


def captured_parser(main: Callable[[Sequence[str]], Any]) -> argparse.ArgumentParser:
    """The parser a `main` builds, stopped at its `parse_args` before it runs anything:
    dialogd builds its parser inside `main`, and the reference must read the real one."""
    original = argparse.ArgumentParser.parse_args

    def grab(self: argparse.ArgumentParser, *args: Any, **kwargs: Any) -> Any:
        raise _Captured(self)

    argparse.ArgumentParser.parse_args = grab  # type: ignore[assignment]
    try:
        main([])
    except _Captured as captured:
        return captured.parser
    finally:
        argparse.ArgumentParser.parse_args = original  # type: ignore[method-assign]
    raise RuntimeError("main returned without parsing its arguments")


def _subcommands(parser: argparse.ArgumentParser) -> Iterator[tuple[str, str, Any]]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help or "" for a in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, helps.get(name, ""), sub


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _default(action: argparse.Action) -> str:
    if action.default is None or action.default is argparse.SUPPRESS or action.nargs == 0:
        return ""
    if isinstance(action.default, list | tuple):
        return ", ".join(str(v) for v in action.default) if action.default else ""
    return f"`{action.default}`"


def _option_rows(parser: argparse.ArgumentParser) -> list[str]:
    rows = []
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction | argparse._SubParsersAction):
            continue
        if action.help == argparse.SUPPRESS:
            continue
        if action.option_strings:
            value = f" {action.metavar or action.dest.upper()}" if action.nargs != 0 else ""
            name = ", ".join(f"`{o}{value}`" for o in action.option_strings)
        else:
            name = f"`{action.metavar or action.dest}`"
        if action.choices and not isinstance(action.choices, dict):
            choices = "one of " + ", ".join(f"`{c}`" for c in action.choices) + ". "
        else:
            choices = ""
        rows.append(f"| {name} | {_cell(choices + (action.help or ''))} | {_default(action)} |")
    return rows


def _section(parser: argparse.ArgumentParser, title: str, about: str, depth: int) -> list[str]:
    out = [f"{'#' * depth} `{title}`", ""]
    text = about or parser.description or ""
    if text:
        out += [_cell(text), ""]
    usage = parser.format_usage().removeprefix("usage: ").strip()
    out += ["```", " ".join(usage.split()), "```", ""]
    rows = _option_rows(parser)
    if rows:
        out += ["| option | what | default |", "|---|---|---|", *rows, ""]
    for name, helped, sub in _subcommands(parser):
        out += _section(sub, f"{title} {name}", helped, min(depth + 1, 4))
    return out


def parsers() -> list[tuple[str, argparse.ArgumentParser]]:
    from showme.clients.cli.main import build_parser
    from showme.robotd.cli import build_parser as robotd_parser
    from showme.robotd.daemon import main as robotd_daemon
    from showme.service.daemon.dialogd import main as dialogd_main

    # `robotd` with no tool's name (or `robotd serve`) is the daemon, a parser of its own.
    return [
        ("showme", build_parser()),
        ("dialogd", captured_parser(dialogd_main)),
        ("robotd", robotd_parser()),
        ("robotd serve", captured_parser(robotd_daemon)),
    ]


def render() -> str:
    # A fixed width keeps argparse's usage lines the same on every terminal.
    import os

    os.environ["COLUMNS"] = "100"
    os.environ.pop("SHOWME_IDENTITY", None)  # defaults read from the environment: its absence
    out = [HEADER]
    for title, parser in parsers():
        out += _section(parser, title, "", 2)
    return "\n".join(out).rstrip() + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--check", action="store_true", help="exit 1 if docs/cli.md differs")
    options = args.parse_args(argv)
    text = render()
    if options.check:
        if DOC.read_text() != text:
            print("docs/cli.md is stale: run python tools/cli_doc.py", file=sys.stderr)
            return 1
        return 0
    DOC.write_text(text)
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
