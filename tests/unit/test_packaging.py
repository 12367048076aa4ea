"""The package says what it is: one version (`showme --version`, the metadata), the
license its metadata names shipped as a file, and every file of the web page matched by
the package data, so that an installed wheel serves the whole page."""

import fnmatch
import tomllib
from importlib.metadata import version
from pathlib import Path

import pytest

import showme
from showme.clients.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_version_is_one_number(capsys) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out.strip() == f"showme {showme.__version__}"
    assert version("showme") == showme.__version__


def test_the_license_named_is_the_license_shipped() -> None:
    assert PROJECT["project"]["license"] == "MIT"
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert PROJECT["project"]["readme"] == "README.md"
    assert PROJECT["project"]["classifiers"] and PROJECT["project"]["keywords"]


def test_every_file_of_the_page_is_package_data() -> None:
    setuptools = PROJECT["tool"]["setuptools"]
    assert "showme.clients.web.static" in setuptools["packages"]
    globs = setuptools["package-data"]["showme.clients.web.static"]
    for path in (ROOT / "clients" / "web" / "static").iterdir():
        assert any(fnmatch.fnmatch(path.name, g) for g in globs), path.name
