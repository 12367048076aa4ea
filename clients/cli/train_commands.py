"""`showme train-policy`: learn the `learned` dialog policy in simulation and write its file."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

DEFAULT_EPISODES = 1000


def cmd_train_policy(args: argparse.Namespace) -> int:
    from rich.progress import Progress

    from showme.clients.simulated.train_policy import steps_of, train

    if args.episodes < 1 or args.rounds < 1 or args.validation < 1:
        raise SystemExit("showme train-policy: --episodes, --rounds and --validation must be >= 1")
    started = time.perf_counter()
    with Progress(disable=args.json, transient=True) as progress:
        total = steps_of(args.episodes, args.rounds, args.validation)
        task = progress.add_task("training (episodes)", total=total)
        result = train(
            args.episodes,
            args.seed,
            rounds=args.rounds,
            validation=args.validation,
            progress=lambda n: progress.advance(task, n),
        )
    seconds = time.perf_counter() - started
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(result, indent=1) + "\n")
    summary: dict[str, Any] = {
        "output": str(args.output),
        "episodes": result["episodes"],
        "seed": result["seed"],
        "held_out": result["held_out"],
        "validation_return": result["validation_return"],
        "chosen_round": result["chosen_round"],
        "seconds": round(seconds, 1),
    }
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    scores = result["validation_return"]
    print(
        f"wrote {args.output}: {args.episodes} episodes, seed {args.seed}, {seconds:.0f} s; "
        f"held out {result['held_out']}; validation return: best's imitation "
        f"{scores['imitation']}, rounds {scores['rounds'][1:]}, kept round "
        f"{result['chosen_round']}"
    )
    return 0


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "train-policy",
        help="learn the `learned` dialog policy against the simulated teacher",
        description="Approximate policy iteration over the dialog as a Gymnasium environment: "
        "every episode draws a game (one variant held out), a seed and a teacher (noise 0-0.2, "
        "reticent, or the yes-sayer); the reward is knowledge by the true rules minus a cost "
        "per turn. The same seed and episodes write the same file. The package ships one "
        "(service/dialog/learned_policy.json), which --policy learned reads.",
    )
    p.add_argument(
        "--episodes",
        type=int,
        default=DEFAULT_EPISODES,
        help=f"training episodes (default {DEFAULT_EPISODES}: about 5 minutes on 2 cores)",
    )
    p.add_argument("--seed", type=int, default=1, help="seeds every draw of the training")
    p.add_argument(
        "--rounds", type=int, default=2, help="rounds of policy iteration (rollouts, then a fit)"
    )
    p.add_argument(
        "--validation", type=int, default=60, help="episodes that score each round's policy"
    )
    p.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("learned_policy.json"),
        help="the policy file to write (copy it over service/dialog/learned_policy.json to ship)",
    )
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(run=cmd_train_policy)
