"""What a person sees in the terminal: coloured boards, a readable transcript, the beliefs
and the learned tree."""

from __future__ import annotations

from typing import Any

from rich.console import Console, ConsoleOptions, RenderResult
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from showme.schema.board import Board
from showme.schema.game import GameSpec
from showme.service.kinds.registry import meaning

_COLOURS = {
    "Y": "bold yellow",
    "R": "bold red",
    "X": "bold cyan",
    "O": "bold magenta",
    "B": "bold blue",
}
_QUARTO = {"D": "bold white on grey23", "L": "bold black on grey85"}


def _cell_text(spec: GameSpec, stack: tuple[str, ...], plain: bool = False) -> Text:
    """One cell. `plain` is a terminal without colour (NO_COLOR, or piped): there both
    players' discs would be the same `●`, so a piece is drawn by its letters instead."""
    if not stack:
        return Text(" · ", style="dim")
    piece = stack[-1]
    if spec.look == "quarto":
        return Text(f"{piece}", style=_QUARTO.get(piece[1:2], "bold"))
    if spec.look == "gobblet":
        colour = "bold blue" if piece[0] == "B" else "bold dark_orange"
        size = "sml"[int(piece[1]) - 1]
        return Text(f"{piece[0]}{size} " if plain else f" {size.upper()} ", style=colour)
    if spec.look == "discs" and not plain:
        return Text(" ● ", style=_COLOURS.get(piece[0], "bold"))
    return Text(f" {piece} ", style=_COLOURS.get(piece[0], "bold"))


class BoardText:
    """A board for the terminal, drawn when printed: in colour where the console shows
    colour, by the pieces' letters where it does not."""

    def __init__(self, spec: GameSpec, board: Board, highlight: tuple[int, ...] = ()) -> None:
        self.spec, self.board, self.highlight = spec, board, highlight

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        yield self.text(plain=console.no_color or console.color_system is None)

    def text(self, plain: bool = False) -> Text:
        """Row 0 at the bottom, as the board stands on the table; highlighted cells
        underlined."""
        spec, board = self.spec, self.board
        text = Text()
        for row in reversed(range(board.rows)):
            text.append(f"{row} ", style="dim")
            for col in range(board.cols):
                cell = row * board.cols + col
                piece = _cell_text(spec, board.cells[cell], plain)
                if cell in self.highlight:
                    piece.stylize("underline")
                text.append_text(piece)
                text.append(" " if spec.look == "quarto" else "")
            text.append("\n")
        wide = " " * 2 if spec.look == "quarto" else ""
        text.append("  " + "".join(f" {c} {wide}" for c in range(board.cols)), style="dim")
        return text


def board_text(spec: GameSpec, board: Board, highlight: tuple[int, ...] = ()) -> BoardText:
    """The board as a terminal shows it (`BoardText`)."""
    return BoardText(spec, board, highlight)


def print_transcript(
    console: Console, spec: GameSpec, description: dict[str, Any], boards: dict[int, Board]
) -> None:
    for turn in description["turns"]:
        agent, teacher = turn["agent"], turn["teacher"]
        console.print(f"[bold]Turn exchange {turn['turn']}[/bold]")
        console.print(f"  [green]Robot[/green]   [dim]{escape(agent['formal'])}[/dim]")
        console.print(f"          {escape(agent['nl'])}")
        if turn["boards"]:
            n = turn["boards"]
            console.print(f"          [dim]({n} board{'' if n == 1 else 's'} asked about)[/dim]")
        console.print(f"  [cyan]Teacher[/cyan] [dim]{escape(teacher['formal'])}[/dim]")
        console.print(f"          {escape(teacher['nl'])}")
        if turn["turn"] in boards:
            console.print(board_text(spec, boards[turn["turn"]]))
        if "beliefs" in turn:
            console.print(
                f"          [dim]beliefs: {escape(compact_beliefs(turn['beliefs']))}[/dim]"
            )


def compact_beliefs(rules: list[dict[str, Any]]) -> str:
    """Every belief position but the coordinates, on one line: `r1 translate[All]=1.00`."""
    parts = []
    for rule in rules:
        for component, vector in rule["vectors"].items():
            for position, p in vector.items():
                if component != "coordinate" and position != "None":
                    parts.append(f"r{rule['rule']} {component}[{position}]={p:.2f}")
    return ", ".join(parts) or "(nothing yet)"


def belief_meaning(component: str, vector: dict[str, float]) -> str:
    """A component's vector in words: what is believed (p >= 0.5), or that nothing is."""
    if component == "coordinate":
        return "shown on cells " + " ".join(k for k, p in vector.items() if p >= 0.5)
    held = [k for k, p in vector.items() if k != "None" and p >= 0.5]
    if not held:
        if vector.get("None", 1) >= 0.5:
            return "nothing learned"
        return "not so: " + ", ".join(k for k in vector if k != "None")
    words = []
    for position in held:
        words.append(meaning(component, position) or f"{component} {position}")
    return "; ".join(words)


def belief_table(description: dict[str, Any]) -> Table:
    table = Table(title="Final beliefs (eq. 1), one row per rule and component")
    for column in ("rule", "component", "vector", "what it means"):
        table.add_column(column)
    for rule in description["beliefs"]["final"]:
        for component, vector in rule["vectors"].items():
            shown = ", ".join(f"{k}: {v:g}" for k, v in vector.items()) or "(empty)"
            table.add_row(str(rule["rule"]), component, shown, belief_meaning(component, vector))
    return table


def knowledge_summary(description: dict[str, Any]) -> str:
    k = description["knowledge"]
    props = ", ".join(
        f"{name} {'right' if p['right'] else 'wrong/unknown'}"
        for name, p in k["properties"].items()
    )
    return (
        f"recognises {len(k['win_lines'])} winning patterns, coverage {k['coverage']:.3f} "
        f"({round(k['coverage'] * k['true_patterns'])} of {k['true_patterns']}), "
        f"precision {k['precision']:.3f}; "
        f"{props}; full knowledge: {'yes' if k['full_knowledge'] else 'no'}"
    )
