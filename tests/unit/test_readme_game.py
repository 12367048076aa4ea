"""Done when a game written from the README alone is learned: the README's example file,
copied as a user would, learned to full knowledge by `best` with the simulated teacher,
and not by the yes-sayer (its diagonals are no wins)."""

import re
from pathlib import Path

from showme.clients.evaluation.evaluate import evaluate

README = Path(__file__).resolve().parents[2] / "README.md"


def _example() -> str:
    blocks = re.findall(r"```toml\n(.*?)```", README.read_text(), flags=re.S)
    return next(b for b in blocks if 'name = "four-straight"' in b)


def test_the_readme_game_is_learned_from_the_file_alone(tmp_path: Path) -> None:
    path = tmp_path / "four.toml"
    path.write_text(_example())
    sim = evaluate(str(path), "best", 3, seed=1)
    assert sim["full_knowledge_rate"] == 1.0
    yes = evaluate(str(path), "best", 1, seed=1, teacher="yes")
    assert yes["precision_mean"] < 1.0
