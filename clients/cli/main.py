"""The `showme` command: demo, teach, eval, and the Zenoh clients (simteacher, teacher,
router, bench)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from functools import partial
from pathlib import Path
from typing import Any, NoReturn

from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from showme import __version__
from showme.clients.cli import play_commands, store_commands
from showme.clients.cli.learners import teach_learner
from showme.clients.cli.policy_args import EVAL_POLICIES, policy_list
from showme.clients.cli.policy_args import HELP as POLICY_HELP
from showme.clients.cli.values import at_least, confidence, probability
from showme.clients.presentation.session_report import print_session
from showme.clients.simulated.evaluate import evaluate
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.clients.simulated.teacher import DemonstrationError
from showme.clients.simulated.workers import machine_cores, worker_count
from showme.schema.game import UnknownGameError, builtin_games, game_spec
from showme.schema.game_file import GameFileError
from showme.schema.jsonschema import json_schemas
from showme.service.dialog.manager import AnswerError
from showme.service.dialog.policies import POLICIES, PolicyCannotRunError, UnknownPolicyError
from showme.service.sessions.local import SessionRefused
from showme.service.store import StoreError

#: The line `demo` ends with: a newcomer reads "coverage 0.377 ... full knowledge: no" as a
#: failure, when it is the dialog of the paper's section 4.3 reproduced.
PAPER_RESULT = (
    "This is the paper's expected result: its robot learns two specific ways to win and one "
    "general way (every horizontal line), 26 of the 69 lines; `showme teach --policy best` "
    "learns all 69."
)


def cmd_demo(args: argparse.Namespace) -> int:
    if args.in_process:
        result = run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS, p_u=args.pu)
        print_session(result, args.json, args.svg)
        status = 0
    else:
        if args.svg:
            raise SystemExit("showme demo: --svg draws the tree in this process: add --in-process")
        from showme.clients.cli.wire_commands import demo_through_stack

        status = demo_through_stack(args.json, args.pu, symbolic=args.symbolic)
    if status == 0 and not args.json and args.pu == 1.0:
        print(PAPER_RESULT)
    return status


def check_policy_runs(game: str, policy: str, seed: int) -> None:
    """Refuse, before any daemon starts, a policy that cannot run this game: the paper's
    script is tried against the simulated teacher, the rest run every game."""
    if policy == "scripted" and game != "connect4":
        run_session(game, policy, seed, max_turns=8)


def cmd_teach(args: argparse.Namespace) -> int:
    check_policy_runs(args.game, args.policy, args.seed)
    if not args.in_process:
        from showme.clients.cli.wire_commands import teach_through_stack

        return teach_through_stack(args)
    if args.teacher == "terminal":
        raise SystemExit("showme teach --in-process: only a simulated teacher (sim, yes) runs here")
    script = PAPER_DEMONSTRATIONS if args.script == "paper" else ()
    if args.learner or args.db:
        result = teach_learner(
            args.learner or "learner",
            args.game,
            args.policy,
            args.seed,
            db=args.db,
            noise=args.noise,
            max_turns=args.max_turns,
            p_u=args.pu,
            pace=args.pace,
            teacher=args.teacher,
            script=script,
        )
    else:
        result = run_session(
            args.game,
            args.policy,
            args.seed,
            teacher_kind=args.teacher,
            noise=args.noise,
            max_turns=args.max_turns,
            p_u=args.pu,
            script=script,
        )
    print_session(result, args.json, args.svg)
    return 0


def cmd_eval(args: argparse.Namespace) -> int:
    policies = args.policy
    for policy in policies:
        check_policy_runs(args.game, policy, args.seed)
    rows: list[dict[str, Any]] = []
    with Progress(disable=args.json, transient=True) as progress:
        for policy in policies:
            task = progress.add_task(f"{args.game} / {policy}", total=args.episodes)
            rows.append(
                evaluate(
                    args.game,
                    policy,
                    args.episodes,
                    args.seed,
                    noise=args.noise,
                    max_turns=args.max_turns,
                    p_u=args.pu,
                    teacher=args.teacher,
                    progress=partial(progress.advance, task),
                    play=args.play,
                    play_depth=args.depth,
                    workers=args.workers,
                )
            )
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    table = Table(
        title=f"{args.game}: {args.episodes} episodes, seed {args.seed}, noise {args.noise}, "
        f"teacher {args.teacher}"
    )
    columns = (
        ("policy", "policy"),
        ("turns_mean", "turns"),
        ("turns_max", "max"),
        ("coverage_mean", "coverage"),
        ("precision_mean", "precision"),
        ("full_knowledge_rate", "full"),
        ("sessions_per_s", "sess/s"),
        ("decide_ms_median", "decide ms"),
        *((("play_score", "play"),) if args.play else ()),
    )
    for _, header in columns:
        table.add_column(header, justify="right", no_wrap=True)
    for row in rows:
        table.add_row(
            *(f"{row[c]:.3f}" if isinstance(row[c], float) else str(row[c]) for c, _ in columns)
        )
    console = Console()
    console.print(table)
    console.print(
        EVAL_LEGEND + (EVAL_PLAY_LEGEND if args.play else ""), markup=False, highlight=False
    )
    return 0


#: What the short headers of `eval`'s table mean (the `--json` keys in brackets), so that the
#: table fits 100 columns with its widest policy name.
EVAL_LEGEND = (
    "turns: question exchanges, mean (turns_mean); max: the most (turns_max); coverage, "
    "precision: means by the true rules; full: share of sessions in full knowledge "
    "(full_knowledge_rate); sess/s: sessions per second; decide ms: median time to decide "
    "a question"
)
EVAL_PLAY_LEGEND = "; play: score against the reference player (play_score)"


def cmd_games(args: argparse.Namespace) -> int:
    from showme.clients.simulated.catalogue import describe_file, describe_games, games_table

    rows = describe_games([args.file] if args.file else builtin_games())
    if args.json:
        print(json.dumps(rows[0] if args.file else rows, indent=2))
    elif args.file:
        print(describe_file(rows[0]))
    else:
        Console().print(games_table(rows))
    return 0


def cmd_schema(args: argparse.Namespace) -> int:
    from showme.clients.simulated.true_rules import GameFileWithRules

    schemas = json_schemas()
    schemas["game-file"] = GameFileWithRules.model_json_schema()
    if args.out is None:
        print(json.dumps(schemas, indent=2))
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    for name, document in schemas.items():
        (args.out / f"{name}.schema.json").write_text(json.dumps(document, indent=2) + "\n")
    print(f"wrote {len(schemas)} JSON Schema files to {args.out}")
    return 0


def _choice(choices: Sequence[str], kind: str) -> Any:
    def check(value: str) -> str:
        if value not in choices:
            raise argparse.ArgumentTypeError(
                f"unknown {kind} {value!r}: choose one of {', '.join(choices)}"
            )
        return value

    return check


def game_choice(value: str) -> str:
    """A shipped game's name, or a game file's path (then named by its absolute path). A
    file's true rules are read here too, so that a mistake in them, or a win its supply
    cannot make, is refused before any daemon or session starts."""
    from showme.clients.simulated.true_rules import true_rules

    try:
        spec = game_spec(value)
        if spec.name not in builtin_games():
            true_rules(spec)
        return spec.name
    except (UnknownGameError, GameFileError) as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _session_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--game",
        type=game_choice,
        default="connect4",
        help="a game's name (see showme games) or the path of a game file (.toml or .json)",
    )
    p.add_argument(
        "--seed", type=int, default=0, help="seeds the teacher's demonstrations and the policy"
    )
    p.add_argument(
        "--noise",
        type=probability,
        default=0.0,
        help="probability that the simulated teacher answers wrongly",
    )
    p.add_argument(
        "--max-turns",
        type=at_least(1),
        default=None,
        help="stop after this many question exchanges",
    )
    p.add_argument(
        "--pu", type=confidence, default=1.0, help="P_u, the confidence in each answer (eq. 2-3)"
    )
    p.add_argument(
        "--json", action="store_true", help="print one JSON object instead of the transcript"
    )


class DefaultsHelp(argparse.HelpFormatter):
    """`--help` says each option's default where it has one worth saying (not None, not an
    off switch, and not where the help already says it)."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        default = action.default
        if (
            default is None
            or default is False
            or default is argparse.SUPPRESS
            or default in ([], ())
            or action.nargs == 0
            or "default" in text
            or not action.option_strings
        ):
            return text
        shown = ",".join(map(str, default)) if isinstance(default, list | tuple) else default
        return f"{text} (default: {shown})".strip() if text else f"default: {shown}"


class OneLineParser(argparse.ArgumentParser):
    """Usage errors in one line a person reads at a glance, instead of a usage dump; help
    that says the defaults."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", DefaultsHelp)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="showme",
        description="A robot that learns to win board games by asking the person who teaches it.",
    )
    parser.add_argument("--version", action="version", version=f"showme {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    demo = sub.add_parser(
        "demo", help="the paper's example dialog (section 4.3), by the general mechanism"
    )
    demo.add_argument("--json", action="store_true", help="print one JSON object")
    demo.add_argument(
        "--svg", type=Path, help="also draw the learned tree (Figure 4) in this SVG file"
    )
    demo.add_argument(
        "--pu", type=confidence, default=1.0, help="P_u, the confidence in each answer"
    )
    demo.add_argument(
        "--in-process",
        action="store_true",
        help="everything in this process, no daemons (the learning core alone)",
    )
    demo.add_argument(
        "--symbolic",
        action="store_true",
        help="robotd without the simulation: a board in memory, flat pictures",
    )
    demo.set_defaults(run=cmd_demo)
    teach = sub.add_parser("teach", help="one teaching session with a teacher")
    _session_options(teach)
    teach.add_argument(
        "--teacher",
        default="sim",
        choices=("sim", "yes", "terminal"),
        help="sim: the oracle that knows the true rules; yes: demonstrates like sim and says "
        "yes to every yes/no question; terminal: you, at this keyboard",
    )
    teach.add_argument("--in-process", action="store_true", help="no daemons (sim only)")
    teach.add_argument("--symbolic", action="store_true", help="robotd without the simulation")
    teach.add_argument("--images", help="folder for the pictures of visual questions")
    teach.add_argument("--script", choices=("paper",), help="the paper's demonstrations")
    from showme.clients.cli.wire_commands import teacher_options

    teacher_options(teach)
    teach.add_argument(
        "--policy",
        type=_choice(list(POLICIES), "policy"),
        default="best",
        help="how the robot picks its questions: " + ", ".join(POLICIES),
    )
    teach.add_argument("--svg", type=Path, help="also draw the learned tree in this SVG file")
    teach.add_argument(
        "--db", help="where learners live (dialogd's store; --in-process: this process's)"
    )
    teach.add_argument(
        "--pace", type=float, default=0.0, help="--in-process: seconds to wait between turns"
    )
    teach.set_defaults(run=cmd_teach)
    ev = sub.add_parser("eval", help="many sessions per policy, summarised in a table")
    _session_options(ev)
    ev.add_argument("--policy", type=policy_list, default=EVAL_POLICIES, help=POLICY_HELP)
    ev.add_argument(
        "--episodes", type=at_least(1), default=100, help="sessions per policy, seeds S, S+1, ..."
    )
    ev.add_argument(
        "--teacher",
        default="sim",
        choices=("sim", "yes"),
        help="sim: the oracle; yes: demonstrates like sim, says yes to every yes/no question",
    )
    ev.add_argument(
        "--play",
        type=at_least(0),
        default=0,
        help="also play N games against the reference (colours alternating): play_score",
    )
    ev.add_argument(
        "--depth", type=at_least(1), default=4, help="--play: plies both players search"
    )
    ev.add_argument(
        "--workers",
        type=worker_count,
        default=machine_cores(),
        help="processes running sessions side by side, each with sessions of its own; the "
        f"figures are the same for any number, seed for seed (default: the cores, here "
        f"{machine_cores()})",
    )
    ev.set_defaults(run=cmd_eval)
    games = sub.add_parser(
        "games", help="the games showme ships, and what each one is; or check a game file"
    )
    games.add_argument(
        "file",
        nargs="?",
        type=game_choice,
        help="a game file of your own: check it and describe it (board, pieces, ways to win, "
        "how many winning patterns its rules define)",
    )
    games.add_argument(
        "--json", action="store_true", help="print a JSON list (one object for FILE)"
    )
    games.set_defaults(run=cmd_games)
    schema = sub.add_parser("schema", help="JSON Schema of boards, acts, questions and events")
    schema.add_argument("--out", type=Path, help="write one file per document into this folder")
    schema.set_defaults(run=cmd_schema)
    store_commands.register(sub)
    from showme.clients.cli.train_commands import register as register_train

    register_train(sub)
    from showme.clients.web.command import register as register_web

    register_web(sub)
    from showme.clients.cli.plot_commands import register as register_plot

    register_plot(sub)
    from showme.clients.study.command import register as register_study

    register_study(sub)
    play_commands.register(sub, game_choice, _choice(list(POLICIES), "policy"))
    from showme.clients.cli.wire_commands import add_wire_commands

    bench = add_wire_commands(sub, _session_options, _choice(list(POLICIES), "policy"))
    store_commands.register_bench(bench)
    from showme.clients.bench.web import register as register_web_bench

    register_web_bench(bench)
    play_commands.register_bench(bench, game_choice)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except (
        UnknownGameError,
        GameFileError,
        UnknownPolicyError,
        PolicyCannotRunError,
        DemonstrationError,
        AnswerError,
        StoreError,
        SessionRefused,
        play_commands.PlayError,
    ) as error:
        print(f"showme: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
