"""Docs say what is and code says why, never when: no issue numbers, round names, branch
names, commit hashes or citations of a design file this repository does not have in the
README, docs/ or the code. The history is in git."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FOLDERS = (
    "schema",
    "service",
    "clients",
    "robotd",
    "showme",
    "tools",
    "tests",
    "examples",
    "deploy",
)
SUFFIXES = {".py", ".md", ".toml", ".js", ".html", ".css", ".json5", ".sh", ".txt"}

HISTORY = {
    "an issue number": re.compile(r"\bissues?\s*#?\d+\b|\(#\d+\)|\bPR\s*#?\d+\b", re.I),
    "a round": re.compile(
        r"\b(first|second|third|fourth|fifth|sixth|seventh|eighth|last|previous|earlier)"
        r"\s+round\b",
        re.I,
    ),
    "a branch name": re.compile(r"\b(speed[2-9]|learned[2-9]|turn[2-9]|learner-speed)\b"),
    # 7 to 40 hex digits with a letter and a digit among them, not a colour (#fff, #1e3a8a).
    "a commit hash": re.compile(r"(?<![#\w])(?=[0-9a-f]*[a-f])(?=[0-9a-f]*\d)[0-9a-f]{7,40}\b"),
    "a design file outside the repository": re.compile(r"\bDESIGN(\.md)? section\b"),
}


def _files() -> list[Path]:
    files = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in SUFFIXES and "data" not in path.relative_to(ROOT).parts:
                files.append(path)
    return [f for f in files if f.resolve() != Path(__file__).resolve()]


def test_no_history_in_readme_docs_or_code() -> None:
    found = []
    for path in _files():
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            for what, pattern in HISTORY.items():
                if pattern.search(line):
                    found.append(f"{path.relative_to(ROOT)}:{number}: {what}: {line.strip()}")
    assert not found, "\n".join(found)


def test_the_patterns_find_what_they_are_for() -> None:
    said = {
        "an issue number": "as issue #14 asked",
        "a round": "the fourth round's estimate",
        "a branch name": "measured on speed3",
        "a commit hash": "main at 05a2c5b",
        "a design file outside the repository": "DESIGN section 3",
    }
    for what, text in said.items():
        assert HISTORY[what].search(text), what
    assert not HISTORY["a commit hash"].search('fill="#1e3a8a" stroke="#111"')
