"""The one PyBullet scene these tests share: Baxter loads once per process."""

from __future__ import annotations

import pytest

from showme.robotd.scene import Scene, shared_scene


@pytest.fixture(scope="session")
def scene() -> Scene:
    return shared_scene()
