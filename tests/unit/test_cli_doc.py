"""docs/cli.md is what `tools/cli_doc.py` writes from the parsers, so the command reference
cannot drift from the commands: an option added, renamed or re-helped fails here until
`python tools/cli_doc.py` is run again."""

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _tool():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("cli_doc", ROOT / "tools" / "cli_doc.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules["cli_doc"] = module
    spec.loader.exec_module(module)
    return module


def test_docs_cli_is_generated_from_the_parsers() -> None:
    tool = _tool()
    assert (ROOT / "docs" / "cli.md").read_text() == tool.render(), (
        "docs/cli.md is stale: run python tools/cli_doc.py"
    )


def test_every_subcommand_and_option_is_in_the_reference() -> None:
    from showme.clients.cli.main import build_parser

    text = (ROOT / "docs" / "cli.md").read_text()
    tool = _tool()
    for name, _, sub in tool._subcommands(build_parser()):
        assert f"### `showme {name}`" in text
        for action in sub._actions:
            for option in action.option_strings:
                if option not in ("-h", "--help"):
                    assert f"`{option}" in text


def test_help_says_the_defaults(capsys) -> None:  # type: ignore[no-untyped-def]
    import pytest

    from showme.clients.cli.main import main

    with pytest.raises(SystemExit):
        main(["eval", "--help"])
    shown = " ".join(capsys.readouterr().out.split())
    assert "(default: 100)" in shown and "(default: 0)" in shown  # --episodes, --seed
    assert "--json print one JSON object instead of the transcript --policy" in shown
