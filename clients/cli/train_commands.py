"""`showme train-policy`: learn the `learned` dialog policy in simulation and write its file."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from showme.clients.evaluation.workers import machine_cores, worker_count

DEFAULT_EPISODES = 200
DEFAULT_ROUNDS = 10
DEFAULT_POPULATION = 14
DEFAULT_VALIDATION = 300
DEFAULT_LOSS_WEIGHT = 10.0
DEFAULT_REFINE = 2000


def cmd_train_policy(args: argparse.Namespace) -> int:
    from rich.progress import Progress

    from showme.clients.training.train_policy import steps_of, train

    if min(args.episodes, args.rounds, args.validation, args.population, args.refine) < 1:
        raise SystemExit(
            "showme train-policy: --episodes, --rounds, --population, --validation and --refine"
            " must be >= 1"
        )
    if not args.loss_weight >= 1:  # also refuses nan
        raise SystemExit("showme train-policy: --loss-weight must be >= 1 (a loss counts fully)")
    started = time.perf_counter()
    with Progress(disable=args.json, transient=True) as progress:
        total = steps_of(args.episodes, args.rounds, args.validation, args.population, args.refine)
        task = progress.add_task("training (episodes)", total=total)
        result = train(
            args.episodes,
            args.seed,
            rounds=args.rounds,
            validation=args.validation,
            population=args.population,
            loss_weight=args.loss_weight,
            progress=lambda n: progress.advance(task, n),
            refine=args.refine,
            workers=args.workers,
        )
    seconds = time.perf_counter() - started
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(result, indent=1) + "\n")
    summary: dict[str, Any] = {
        "output": str(args.output),
        "episodes": result["episodes"],
        "rounds": result["rounds"],
        "population": result["population"],
        "seed": result["seed"],
        "held_out": result["held_out"],
        "params": result["params"],
        "validation_return": result["validation_return"],
        "seconds": round(seconds, 1),
    }
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    scores = result["validation_return"]
    print(
        f"wrote {args.output}: {args.rounds} rounds of {args.episodes} episodes, seed "
        f"{args.seed}, {seconds:.0f} s; held out {result['held_out']}; validation return: "
        f"best {scores['imitation']}, searched {scores['rounds'][-1]}, shipped "
        f"{scores['shipped']}: {result['params']}"
    )
    return 0


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "train-policy",
        help="learn the `learned` dialog policy against the simulated teacher",
        description=(
            "The cross-entropy method over the five numbers of the learned policy (the prior of "
            "its estimate of the teacher's error rate, a posterior over every answer heard in the"
            " dialog; the threshold of the checks it adds; the turn cost; below what chance of a "
            "wrong belief two pictures are shown as one; every check best makes is kept), on "
            "episodes of the dialog as a Gymnasium environment: every episode draws a game (one "
            "variant held out), a seed and a teacher (noise 0-0.2, reticent, or the yes-sayer); "
            "the return is knowledge by the true rules minus a cost per turn. Every candidate of "
            "a round plays the same episodes, and is scored by its difference from best episode "
            "by episode, a loss weighing --loss-weight times a gain. The search's result is then "
            "tried with every grouping limit of a grid on --refine episodes of their own, and the"
            " limit that scores best is kept (grouping loses rarely and much). The result ships "
            "only if that score is above 0 on the validation episodes and no game and teacher "
            "band loses to best beyond its standard error (else best's numbers are written). The "
            "same arguments write the same file. The package ships one "
            "(service/dialog/learned_policy.json), which --policy learned reads."
        ),
    )
    p.add_argument(
        "--episodes",
        type=int,
        default=DEFAULT_EPISODES,
        help=f"episodes every candidate of a round plays (default {DEFAULT_EPISODES}; the "
        "defaults take about 9 minutes)",
    )
    p.add_argument("--seed", type=int, default=1, help="seeds every draw of the training")
    p.add_argument(
        "--rounds",
        type=int,
        default=DEFAULT_ROUNDS,
        help=f"rounds of the search (default {DEFAULT_ROUNDS})",
    )
    p.add_argument(
        "--population",
        type=int,
        default=DEFAULT_POPULATION,
        help=f"candidates drawn per round, besides the mean and best (default "
        f"{DEFAULT_POPULATION})",
    )
    p.add_argument(
        "--validation",
        type=int,
        default=DEFAULT_VALIDATION,
        help=f"episodes that compare the result with best at the end (default "
        f"{DEFAULT_VALIDATION})",
    )
    p.add_argument(
        "--refine",
        type=int,
        default=DEFAULT_REFINE,
        help=f"episodes on which the search's result is tried with every grouping limit of a "
        f"grid before validation (default {DEFAULT_REFINE}): grouping loses rarely and much, "
        "which the rounds' batches do not see",
    )
    p.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("learned_policy.json"),
        help="the policy file to write (copy it over service/dialog/learned_policy.json to ship)",
    )
    p.add_argument(
        "--loss-weight",
        type=float,
        default=DEFAULT_LOSS_WEIGHT,
        help=f"how many times a loss against best on an episode weighs a gain of the same "
        f"size in the search's score (default {DEFAULT_LOSS_WEIGHT:g}; 1: the plain mean "
        "difference)",
    )
    p.add_argument(
        "--workers",
        type=worker_count,
        default=machine_cores(),
        help="processes playing the episodes side by side; the file written is the same for "
        f"any number (default: the cores, here {machine_cores()})",
    )
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(run=cmd_train_policy)
