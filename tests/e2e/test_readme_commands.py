"""The README's commands work as written, so the guide cannot go stale: every `showme`,
`dialogd` and `robotd` line of its code blocks parses with the real parsers, and the ones
that run in this process in seconds (the game of one's own, evaluating, keeping a learner,
resuming and replaying it) are run, in the README's order, through the real command, and
say what the README says they print."""

from __future__ import annotations

import argparse
import importlib.util
import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
SHOWME = [sys.executable, "-m", "showme.clients.cli"]
#: Lines run for real: in this process, seconds each. The rest start daemons or wait for a
#: person (a terminal teacher, a browser, a game against you), so they are parsed only.
RUN = re.compile(
    r"^showme (games|sessions|export|replay|show|eval --game tictactoe)\b|--in-process"
)


def commands() -> list[str]:
    lines = []
    for block in re.findall(r"```(\w*)\n(.*?)```", README, flags=re.S):
        if block[0] in ("toml", "json"):
            continue
        for line in block[1].splitlines():
            line = line.split(" # ")[0].strip().removesuffix("&").strip()
            if re.match(r"(showme|dialogd|robotd) ", line):
                lines.append(line)
    return lines


def _parsers() -> dict[str, argparse.ArgumentParser]:
    spec = importlib.util.spec_from_file_location("cli_doc", ROOT / "tools" / "cli_doc.py")
    assert spec and spec.loader
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return dict(tool.parsers())


def test_the_readme_has_its_commands() -> None:
    found = commands()
    assert len(found) >= 15
    assert any(c.startswith("dialogd ") for c in found) and any("robotd" in c for c in found)


def test_every_readme_command_parses(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "four.toml").write_text(re.findall(r"```toml\n(.*?)```", README, flags=re.S)[0])
    (tmp_path / "ada.jsonl").write_text("")
    parsers = _parsers()
    for line in commands():
        program, *argv = shlex.split(line)
        if program == "robotd" and argv[:1] not in (["render"], ["perceive"], ["bench"]):
            program = "robotd serve"  # the daemon: robotd [serve] --connect ...
        try:
            parsers[program].parse_args(argv)
        except SystemExit as error:  # argparse's way to refuse
            raise AssertionError(f"README: {line!r} does not parse") from error


def test_the_readme_commands_that_run_in_seconds_print_what_it_says(tmp_path: Path) -> None:
    (tmp_path / "four.toml").write_text(re.findall(r"```toml\n(.*?)```", README, flags=re.S)[0])
    printed = {}
    for line in commands():
        if not RUN.search(line):
            continue
        _, *argv = shlex.split(line)
        done = subprocess.run(
            [*SHOWME, *argv], cwd=tmp_path, capture_output=True, text=True, timeout=300
        )
        assert done.returncode == 0, (line, done.stderr)
        printed[line] = done.stdout
    runs = " ".join(printed)
    assert "games four.toml" in runs and "replay ada.jsonl" in runs and "eval" in runs
    assert "20 winning patterns" in printed["showme games four.toml"]
    assert re.search(r"ada: \d+ events, reproduced exactly", printed["showme replay ada.jsonl"])
    exported = printed["showme export --learner ada --db ada.db -o ada.jsonl"]
    assert re.match(r"exported \d+ events to ada.jsonl", exported)
    # The second teach starts from the first and ends in full knowledge, as the README says.
    second = printed["showme teach --in-process --game connect4 --learner ada --db ada.db"]
    assert "full knowledge: yes" in " ".join(second.split())
    sessions = subprocess.run(
        [*SHOWME, "sessions", "--db", "ada.db", "--json"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    listed = json.loads(sessions.stdout)
    assert len(listed) == 2
    # `--max-turns 3` is three questions, counted as `eval` counts them; the stored row's
    # turns count Start and Finish too.
    first = min(listed, key=lambda r: r["started_at"])
    assert first["questions"] == 3 and first["turns"] == 5
