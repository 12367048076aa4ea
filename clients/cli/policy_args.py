"""`--policy` where a command compares policies (`eval`, `plot learning`): one, several
joined by commas, or `all`. One parser, so both commands take the same words."""

from __future__ import annotations

import argparse

from showme.service.dialog.policies import POLICIES

#: What `all` means: the policies the tables of docs/learning.md compare.
EVAL_POLICIES = ("best", "semi-random", "visual", "learned")
HELP = (
    "a policy, several joined by commas (best,learned), or all (" + ", ".join(EVAL_POLICIES) + ")"
)


def policy_list(value: str) -> tuple[str, ...]:
    """`all`, one policy, or several joined by commas, each a known one."""
    if value == "all":
        return EVAL_POLICIES
    names = tuple(name.strip() for name in value.split(","))
    for name in names:
        if name not in POLICIES:
            raise argparse.ArgumentTypeError(
                f"unknown policy {name!r}: choose one of {', '.join(POLICIES)}, or all"
            )
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"{value!r} names a policy twice")
    return names
