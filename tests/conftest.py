"""The suite's dev tools (`tools/`: the regression recorder) are not installed: put them on
the path for the tests that use them."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
