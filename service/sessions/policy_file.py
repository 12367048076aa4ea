"""The policy file, read at the edge: the `learned` policy's numbers, and the table of
every policy that sessions name theirs in.

The dialog core reads no file (`tests/unit/test_purity.py`): `learned_policy` takes its
`Params` as a value, and whoever decides questions is handed the table built here from
`service/dialog/learned_policy.json` (what `showme train-policy` wrote and the package
ships). The file is read once per process.
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path

from showme.service.dialog.learned_policy import Params, learned_with, params_from_text
from showme.service.dialog.policies import Policy, policy_table

PARAMS_FILE = "learned_policy.json"


def read_params(path: Path | None = None) -> Params:
    """The numbers of a policy file (the shipped one by default), refused in one line
    (`PolicyFileError`) when the file is of another layout."""
    if path is None:
        text = resources.files("showme.service.dialog").joinpath(PARAMS_FILE).read_text()
        return params_from_text(text, PARAMS_FILE)
    return params_from_text(path.read_text(), str(path))


@cache
def shipped_params() -> Params:
    return read_params()


@cache
def shipped_policies() -> dict[str, Policy]:
    """Every policy by name, `learned` with the shipped numbers: this process's table."""
    return policy_table(learned_with(shipped_params()))
