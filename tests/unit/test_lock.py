"""requirements.lock is what every fresh `.venv` installs (docs/development.md), so it must
stay in step with pyproject.toml: a dependency added, removed or narrowed there without
`make lock` fails here, by name, before anyone's install quietly differs."""

import re
import tomllib
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import NormalizedName, canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[2]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
LOCK_TEXT = (ROOT / "requirements.lock").read_text(encoding="utf-8")
FROM_PYPROJECT = "showme (pyproject.toml)"


def declared() -> list[Requirement]:
    """What pyproject.toml asks for: to build, to run, and the dev extra (test and lint)."""
    texts = [
        *PROJECT["build-system"]["requires"],
        *PROJECT["project"]["dependencies"],
        *PROJECT["project"]["optional-dependencies"]["dev"],
    ]
    return [Requirement(text) for text in texts]


def locked() -> list[tuple[Requirement, set[str]]]:
    """Each entry of the lock with the names its `# via` comment gives as its source."""
    entries: list[tuple[Requirement, set[str]]] = []
    for block in re.split(r"\n(?=\S)", LOCK_TEXT):
        first, *rest = block.splitlines()
        if first.startswith("#"):
            continue
        requirement = Requirement(first.rstrip(" \\"))
        hashes = [line for line in rest if line.strip().startswith("--hash=sha256:")]
        assert hashes, f"{requirement.name} is locked without a hash"
        # `# via pydantic`, or `# via` with one `#   name` a line after it.
        comments = [line.strip().lstrip("#").strip() for line in rest if "#" in line]
        sources = {text.removeprefix("via").strip() for text in comments} - {""}
        entries.append((requirement, sources))
    return entries


def pins() -> dict[NormalizedName, Version]:
    found: dict[NormalizedName, Version] = {}
    for requirement, _ in locked():
        (spec,) = requirement.specifier
        name = canonicalize_name(requirement.name)
        assert spec.operator == "==", f"{name} is locked as {spec}, not to one version"
        assert name not in found, (
            f"{name} is locked at two versions; one for every Python and platform keeps "
            "every machine on the same code"
        )
        found[name] = Version(spec.version)
    return found


def test_every_requirement_of_pyproject_is_locked_within_its_range() -> None:
    locked_pins = pins()
    problems = []
    for requirement in declared():
        name = canonicalize_name(requirement.name)
        if name not in locked_pins:
            problems.append(f"{name} is not locked")
        elif not requirement.specifier.contains(locked_pins[name], prereleases=True):
            problems.append(f"{name} is locked at {locked_pins[name]}, outside {requirement}")
    assert not problems, f"{'; '.join(problems)}: run make lock"


def test_the_extras_pyproject_asks_for_are_locked_too() -> None:
    """`psycopg[binary]` needs psycopg-binary, which only psycopg's own metadata names."""
    locked_pins = pins()
    asked = [requirement for requirement in declared() if requirement.extras]
    assert asked, "pyproject.toml asks for no extra any more: this test checks nothing"
    for requirement in asked:
        for text in metadata.requires(requirement.name) or []:
            needed = Requirement(text)
            for extra in requirement.extras:
                if needed.marker is not None and needed.marker.evaluate({"extra": extra}):
                    name = canonicalize_name(needed.name)
                    assert name in locked_pins, f"{name} ({requirement}) is not locked"


def test_what_the_lock_takes_from_pyproject_is_still_there() -> None:
    """A dependency dropped from pyproject.toml leaves the lock naming it as the source."""
    names = {canonicalize_name(requirement.name) for requirement in declared()}
    stale = sorted(
        canonicalize_name(requirement.name)
        for requirement, sources in locked()
        if FROM_PYPROJECT in sources and canonicalize_name(requirement.name) not in names
    )
    assert not stale, f"locked for pyproject.toml, which no longer asks for {stale}: make lock"


def test_this_environment_runs_the_locked_versions() -> None:
    """The Makefile installs the lock; a package upgraded by hand shows here."""
    differ = []
    for requirement, _ in locked():
        if requirement.marker is not None and not requirement.marker.evaluate():
            continue
        (spec,) = requirement.specifier
        installed = metadata.version(requirement.name)
        if Version(installed) != Version(spec.version):
            differ.append(f"{requirement.name} {installed} (locked {spec.version})")
    assert not differ, f"not the locked versions: {differ}; `make clean` and install again"
