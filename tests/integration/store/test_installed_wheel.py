"""Migrations run from a real (non-editable) install: the wheel carries Alembic's files.

Builds the wheel, installs it into a scratch folder, and opens a fresh store with that
copy (checked by its `__file__`), from a folder where no alembic.ini or checkout lies.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[3]
PROBE = """
import sys
import showme.migrations as m
from showme.service.store import open_store
assert m.__file__.startswith(sys.argv[1]), m.__file__
for _ in range(2):
    store = open_store(sys.argv[2])
    with store.engine.connect() as conn:
        print(m.current_revision(conn))
    store.close()
"""


@pytest.mark.slow
def test_a_wheel_install_migrates_a_fresh_database(tmp_path: Path) -> None:
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    wheels, target = tmp_path / "wheels", tmp_path / "site"
    subprocess.run([*pip, "wheel", "--no-deps", "-w", str(wheels), str(ROOT)], check=True)
    (wheel,) = wheels.glob("showme-*.whl")
    subprocess.run([*pip, "install", "--no-deps", "--target", str(target), str(wheel)], check=True)
    env = {**os.environ, "PYTHONPATH": str(target)}
    url = f"sqlite:///{tmp_path / 'fresh.db'}"
    out = subprocess.run(
        [sys.executable, "-c", PROBE, str(target), url],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    from showme.migrations import head_revision

    assert out.stdout.split() == [head_revision(), head_revision()]
