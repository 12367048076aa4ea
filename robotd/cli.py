"""The `robotd` command: render, perceive, bench and play-demo on the simulated Baxter.

Exit codes: 0 done, 1 the bench missed a figure or a placement went wrong, 2 bad input
(a malformed BOARD, an unreadable image, an image with no board in it).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

from showme.schema.board import InvalidBoardError
from showme.schema.game import CONNECT4
from showme.schema.notation import format_board, parse_board

BOARD_HELP = (
    "six rows bottom-up joined by '/', each seven characters of '.' (empty), 'Y' (yellow) "
    "or 'R' (red); column 0 is on Baxter's left. Example: YYYY.../......./......./......./"
    "......./......."
)
EPILOG = """\
examples:
  robotd render --board 'YRY..../R....../......./......./......./.......' -o q.png --diagram
  robotd perceive q.png --json
  robotd bench --boards 500 --seed 1 --jitter
  robotd bench --boards 0 --placements --seed 1
  robotd play-demo -o demo/
  robotd --connect tcp/127.0.0.1:7447      # the daemon: the robot behind Zenoh (also: robotd serve)

The camera is Baxter's head camera aimed at the board; images are 640x480 PNG.
Exit codes: 0 done; 1 bench missed a figure (a board misread, a disc in the wrong column);
2 bad input (malformed BOARD, unreadable image, no board in the image).
"""

out = Console()
err = Console(stderr=True)


def _fail(message: str, code: int = 2) -> int:
    print(f"robotd: {message}", file=sys.stderr)  # one line: never wrapped to the terminal
    return code


class NoDisplayError(RuntimeError):
    pass


def _scene(args: argparse.Namespace) -> Any:
    from showme.robotd.scene import load_scene, shared_scene

    if not args.gui:
        return shared_scene()
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise NoDisplayError("--gui needs a display (DISPLAY is not set); leave it out")
    return load_scene(gui=True)


def cmd_render(args: argparse.Namespace) -> int:
    from showme.robotd.synthesis import diagram_image, diagram_text, encode_png, render_board

    try:
        board = parse_board(CONNECT4, args.board)
    except InvalidBoardError as error:
        return _fail(f"bad --board: {error}")
    scene = _scene(args)
    started = time.perf_counter()
    image = render_board(scene, board)
    ms = (time.perf_counter() - started) * 1000
    args.output.write_bytes(encode_png(image))
    written = [str(args.output)]
    if args.diagram:
        path = args.output.with_name(args.output.stem + "-diagram.png")
        path.write_bytes(encode_png(diagram_image(board)))
        written.append(str(path))
    if args.json:
        print(json.dumps({"board": format_board(CONNECT4, board), "files": written, "ms": ms}))
        return 0
    if args.diagram:
        out.print(diagram_text(board))
    out.print(f"wrote {', '.join(written)} ({ms:.0f} ms to render)")
    return 0


def cmd_perceive(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from showme.robotd.perception import NoBoardError, detect_board

    loaded = cv2.imread(str(args.image), cv2.IMREAD_COLOR)
    if loaded is None:
        return _fail(f"cannot read {args.image} as an image")
    image = np.asarray(loaded, dtype=np.uint8)
    started = time.perf_counter()
    try:
        observation = detect_board(image)
    except NoBoardError as error:
        return _fail(f"{args.image}: {error}")
    ms = (time.perf_counter() - started) * 1000
    text = format_board(CONNECT4, observation.board)
    if args.json:
        confidence = [round(c, 3) for c in observation.confidence]
        print(json.dumps({"board": text, "confidence": confidence, "ms": round(ms, 2)}))
    else:
        print(text)
    return 0


def _progress() -> Progress:
    return Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=err,
        transient=True,
    )


def cmd_bench(args: argparse.Namespace) -> int:
    from showme.robotd import bench
    from showme.robotd.camera import capture, head_camera_pose
    from showme.robotd.perception import detect_board

    scene = _scene(args)
    figures: dict[str, Any] = {"scene_load_s": round(scene.load_seconds, 3)}
    with _progress() as progress:
        task = progress.add_task("boards", total=args.boards)
        result = bench.bench_perception(
            scene, args.boards, args.seed, args.jitter, lambda: progress.advance(task)
        )
        if args.boards:
            figures.update(result.figures())
        if args.placements:
            task = progress.add_task("placements", total=42)
            placements, expected = bench.bench_placements(
                scene, args.seed, lambda: progress.advance(task)
            )
            true = scene.true_board()
            perceived = detect_board(capture(scene, head_camera_pose(scene))).board
            figures.update(bench.placement_figures(placements, expected, true, perceived))
    if args.json:
        print(json.dumps(figures))
    else:
        for key, value in figures.items():
            shown = f"{value:.4f}" if isinstance(value, float) else str(value)
            out.print(f"{key:<26} {shown}", highlight=False)
    missed = figures["board_accuracy"] < 1.0 if args.boards else False
    if args.placements:
        missed = missed or figures["landed_in_asked_column"] < 42
    return 1 if missed else 0


def cmd_play_demo(args: argparse.Namespace) -> int:
    from showme.robotd.demo import play_demo

    args.output.mkdir(parents=True, exist_ok=True)
    report = play_demo(_scene(args), args.output, args.discs, args.seed)
    for line in report:
        out.print(line, highlight=False, markup=False)
    return 0


Commands = Any  # argparse's subparsers action has no public type


def _add_render(sub: Commands) -> None:
    render = sub.add_parser(
        "render",
        help="picture a board in the scene, as the robot sees it",
        description="Set a board up in the scene and save the head camera's picture of it as PNG.",
    )
    render.add_argument("--board", required=True, metavar="BOARD", help=BOARD_HELP)
    render.add_argument(
        "-o",
        "--output",
        required=True,
        type=Path,
        metavar="OUT.png",
        help="where to write the 640x480 picture",
    )
    render.add_argument(
        "--diagram",
        action="store_true",
        help="also write a flat 2-D diagram as OUT-diagram.png and print it",
    )
    render.add_argument("--json", action="store_true", help="print what was written as JSON")
    render.set_defaults(run=cmd_render)


def _add_perceive(sub: Commands) -> None:
    perceive = sub.add_parser(
        "perceive",
        help="read the board in a picture",
        description="Find the board in an image, read every cell and "
        "print the board in BOARD notation. Exit 2 if no board is found.",
    )
    perceive.add_argument(
        "image",
        type=Path,
        metavar="IMAGE.png",
        help="a colour picture of the board, e.g. from `robotd render`",
    )
    perceive.add_argument(
        "--json",
        action="store_true",
        help='print {"board": ..., "confidence": [42 cells], "ms": ...}; '
        "confidence is listed cell by cell, row 0 (bottom) first",
    )
    perceive.set_defaults(run=cmd_perceive)


def _add_bench(sub: Commands) -> None:
    bench = sub.add_parser(
        "bench",
        help="measure perception (and placements) on random boards",
        description="Render random legal boards, perceive them and compare; "
        "print boards, cell_accuracy, board_accuracy, render_ms_median, "
        "perceive_ms_median. Exit 1 if a board or a placement came out wrong.",
    )
    bench.add_argument(
        "--boards",
        type=int,
        default=100,
        metavar="N",
        help="how many random boards to render and perceive (default 100)",
    )
    bench.add_argument(
        "--seed",
        type=int,
        default=1,
        metavar="S",
        help="seed of the boards, poses and lights: same seed, same run",
    )
    bench.add_argument(
        "--jitter",
        action="store_true",
        help="move the camera (2-4 cm, 3-5 degrees) and change the light per board",
    )
    bench.add_argument(
        "--placements",
        action="store_true",
        help="also fill a board with 42 arm placements and report them",
    )
    bench.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    bench.set_defaults(run=cmd_bench)


def _add_play_demo(sub: Commands) -> None:
    demo = sub.add_parser(
        "play-demo",
        help="Baxter places discs; pictures before and after",
        description="Baxter places a few discs with its arm; writes the "
        "camera's pictures before and after, an overview, and the boards "
        "it perceived.",
    )
    demo.add_argument(
        "-o",
        "--output",
        required=True,
        type=Path,
        metavar="DIR",
        help="folder for the pictures and boards.json (created if missing)",
    )
    demo.add_argument(
        "--discs",
        type=int,
        default=4,
        metavar="N",
        help="how many discs Baxter places, alternating yellow and red",
    )
    demo.add_argument("--seed", type=int, default=1, metavar="S", help="seed of the columns")
    demo.set_defaults(run=cmd_play_demo)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="robotd",
        description="The simulated Baxter of showme: a Connect Four board in PyBullet, "
        "seen by a camera and read by OpenCV.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "--gui",
        action="store_true",
        help="open PyBullet's window (needs a display); default: no window",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in (_add_render, _add_perceive, _add_bench, _add_play_demo):
        add(sub)
    return parser


TOOLS = {"render", "perceive", "bench", "play-demo"}


def main(argv: list[str] | None = None) -> int:
    """`robotd COMMAND ...` runs one of the tools; `robotd [serve] [--listen/--connect ...]`
    runs the daemon: the robot behind Zenoh queryables."""
    words = list(sys.argv[1:] if argv is None else argv)
    if words[:1] == ["serve"] or not (TOOLS | {"-h", "--help"}) & set(words):
        from showme.robotd.daemon import main as serve

        return serve(words[1:] if words[:1] == ["serve"] else words)
    args = build_parser().parse_args(words)
    try:
        code: int = args.run(args)
    except NoDisplayError as error:
        return _fail(str(error))
    return code


if __name__ == "__main__":
    sys.exit(main())
