"""`showme plot`: the paper's figures as files (PNG, SVG or PDF, by the suffix of -o).

`beliefs SESSION` and `tree SESSION` read the learner from the event store as it stood
when that session's last event was committed; `learning` runs sessions in this process
against the simulated teacher, as `showme eval` does, and draws coverage by exchange.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from showme.clients.cli.policy_args import EVAL_POLICIES, policy_list
from showme.clients.cli.policy_args import HELP as POLICY_HELP
from showme.schema.game import game_spec
from showme.service.knowledge.learner import LearnerState, evolve

if TYPE_CHECKING:
    from matplotlib.figure import Figure

SUFFIXES = (".png", ".svg", ".pdf")


class PlotError(ValueError):
    """Bad input to a plot command: one line says what."""


def _output(text: str) -> Path:
    path = Path(text)
    if path.suffix.lower() not in SUFFIXES:
        raise argparse.ArgumentTypeError(f"-o {text}: the file must end in {', '.join(SUFFIXES)}")
    return path


def session_state(db: str | None, session_id: str) -> LearnerState:
    """The learner right after the session's last committed event."""
    from showme.service.store import open_store, resolve_db_url

    url = resolve_db_url(db)
    store = open_store(url)
    try:
        summary = store.session(session_id)
        if summary is None:
            raise PlotError(f"no session {session_id!r} in {url}")
        events = [r.event for r in store.read(summary.stream_id)]
    finally:
        store.close()
    last = max(i for i, e in enumerate(events) if e.session_id == session_id)
    state = LearnerState()
    for event in events[: last + 1]:
        state = evolve(state, event)
    return state


def _training(path: Path) -> Figure:
    from showme.clients.plots import figures

    try:
        data = json.loads(path.read_text())
        curve, history, validation = data["curve"], data["history"], data["validation_return"]
    except (OSError, ValueError, KeyError) as error:
        raise PlotError(f"{path}: not a policy file of showme train-policy ({error})") from None
    title = (
        f"Training the learned policy: {data['rounds']} rounds of {data['episodes']} episodes, "
        f"seed {data['seed']}, "
        f"held out {data['held_out']}"
    )
    return figures.training_figure(
        curve, history, validation, title, grouping=data.get("grouping_scores")
    )


def cmd_plot(args: argparse.Namespace) -> int:
    from showme.clients.plots import figures

    try:
        if args.figure == "training":
            figure = _training(args.policy_file)
        elif args.figure == "learning":
            from showme.clients.simulated.curves import learning_curve

            game_spec(args.game)
            policies = args.policy
            curves = [
                learning_curve(args.game, p, args.episodes, args.seed, args.noise, args.pu)
                for p in policies
            ]
            title = (
                f"{game_spec(args.game).title}: {args.episodes} episodes per policy, "
                f"noise {args.noise:g}"
            )
            figure = figures.learning_figure(curves, title)
        else:
            state = session_state(args.db, args.session)
            title = f"{state.spec.title}, learner {state.learner}, session {args.session}"
            if args.figure == "beliefs":
                from showme.service.knowledge.report import belief_report

                figure = figures.beliefs_figure(belief_report(state), f"Beliefs: {title}")
            else:
                from showme.service.knowledge.tree import knowledge_tree

                tree = knowledge_tree(state)
                figure = figures.tree_figure(state.spec, tree, f"Learned tree: {title}")
    except PlotError as error:
        print(f"showme plot: {error}", file=sys.stderr)
        return 2
    args.output.parent.mkdir(parents=True, exist_ok=True)
    from matplotlib import rc_context

    with rc_context({"svg.fonttype": "none"}):  # words in an SVG stay text, not outlines
        figure.savefig(args.output, dpi=args.dpi)
    print(f"wrote {args.output}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    plot = sub.add_parser("plot", help="the paper's figures as PNG, SVG or PDF files")
    kinds = plot.add_subparsers(dest="figure", required=True)
    for name, what in (("beliefs", "Figure 3, the belief vectors"), ("tree", "Figure 4")):
        one = kinds.add_parser(name, help=f"{what} of a stored session")
        one.add_argument("session", help="a session id (see showme sessions)")
        one.add_argument("--db", help="database URL or SQLite path (default as showme sessions)")
    learning = kinds.add_parser("learning", help="coverage by exchange, one line per policy")
    learning.add_argument(
        "--game", default="connect4", help="a shipped game's name or a game file (.toml, .json)"
    )
    learning.add_argument("--policy", type=policy_list, default=EVAL_POLICIES, help=POLICY_HELP)
    learning.add_argument("--noise", type=float, default=0.0, help="the teacher's error rate")
    learning.add_argument("--pu", type=float, default=1.0, help="P_u, the confidence per answer")
    learning.add_argument("--episodes", type=int, default=20, help="sessions per policy")
    learning.add_argument("--seed", type=int, default=1, help="episode i runs seed + i")
    training = kinds.add_parser("training", help="a training run of the learned policy")
    training.add_argument(
        "policy_file", type=Path, help="a file of showme train-policy (its curve is in it)"
    )
    for one in kinds.choices.values():
        one.add_argument("-o", "--output", type=_output, required=True, help="the file to write")
        one.add_argument("--dpi", type=int, default=150, help="resolution of a PNG")
        one.set_defaults(run=cmd_plot)
