"""The learned tree as a picture (Figure 4): one column per branch, each with a small board
of the game's own look showing its example path, numbered in playing order, under the
root node. A column is as wide as its widest label, so labels never run into each other."""

from __future__ import annotations

from html import escape
from typing import Any

from showme.schema.game import GameSpec

CELL = 20
GAP = 24
COLOURS = {"abstract": "#3b82f6", "specific": "#16a34a"}
#: A conservative width of one character, in font sizes (DejaVu Sans averages about 0.55):
#: a label's column is at least this wide, so neighbouring labels keep apart.
CHAR_EM = 0.62
LABEL, DETAIL = 12, 11
#: Each look's board: (background, empty cell, grid line or None).
BOARDS = {
    "discs": ("#1e3a8a", "#e5e7eb", None),
    "marks": ("#ffffff", None, "#9ca3af"),
    "gobblet": ("#fef3c7", None, "#a16207"),
    "quarto": ("#d6b98c", "#c4a574", None),
}
INK = {"Y": "#eab308", "R": "#dc2626", "X": "#0e7490", "O": "#a21caf", "B": "#111827"}
INK_GOMOKU = {"B": "#111827", "W": "#f9fafb"}
GOBBLET = {"B": "#2563eb", "O": "#ea580c"}


def text_width(text: str, size: float) -> float:
    return len(text) * size * CHAR_EM


def _number(cx: float, cy: float, order: int, light: bool) -> str:
    fill = "#111" if light else "#fff"
    return (
        f'<text x="{cx}" y="{cy + 4}" font-size="11" font-weight="bold" '
        f'text-anchor="middle" fill="{fill}">{order}</text>'
    )


def _piece(spec: GameSpec, cx: float, cy: float, code: str) -> tuple[list[str], bool]:
    """One piece as the game draws it; and whether it is light (for its number's ink)."""
    r = CELL * 0.4
    if spec.look == "discs":
        return [f'<circle cx="{cx}" cy="{cy}" r="{r}" fill="{INK.get(code[0], "#eab308")}"/>'], (
            code[0] == "Y"
        )
    if spec.look == "gobblet":
        radius = r * (0.55 + 0.15 * int(code[1]))
        colour = GOBBLET.get(code[0], "#2563eb")
        return [f'<circle cx="{cx}" cy="{cy}" r="{radius:.1f}" fill="{colour}"/>'], False
    if spec.look == "quarto":
        tall, dark, round_, solid = (code[i] == v for i, v in enumerate("TDRF"))
        size = r if tall else r * 0.72
        fill, stroke = ("#3f3f46", "#18181b") if dark else ("#fafaf9", "#57534e")
        if round_:
            shape = f'<circle cx="{cx}" cy="{cy}" r="{size:.1f}" fill="{fill}" stroke="{stroke}"/>'
        else:
            shape = (
                f'<rect x="{cx - size:.1f}" y="{cy - size:.1f}" width="{2 * size:.1f}" '
                f'height="{2 * size:.1f}" fill="{fill}" stroke="{stroke}"/>'
            )
        parts = [shape]
        if not solid:  # hollow: a hole in the top
            parts.append(f'<circle cx="{cx}" cy="{cy}" r="{size * 0.35:.1f}" fill="#d6b98c"/>')
        return parts, not dark
    ink = (INK_GOMOKU if spec.name == "gomoku" else INK).get(code[0], "#111827")
    return [f'<circle cx="{cx}" cy="{cy}" r="{r}" fill="{ink}" stroke="#111827"/>'], ink in (
        "#f9fafb",
    )


def _board(
    spec: GameSpec, x: float, y: float, cells: list[int], codes: list[str], colour: str
) -> list[str]:
    background, hole, grid = BOARDS.get(spec.look, BOARDS["marks"])
    width, height = spec.cols * CELL, spec.rows * CELL
    parts = [
        f'<rect x="{x}" y="{y}" width="{width}" height="{height}" fill="{background}" rx="3"/>'
    ]
    if grid:
        parts += [
            f'<line x1="{x + c * CELL}" y1="{y}" x2="{x + c * CELL}" y2="{y + height}" '
            f'stroke="{grid}" stroke-width="0.8"/>'
            for c in range(1, spec.cols)
        ]
        parts += [
            f'<line x1="{x}" y1="{y + r * CELL}" x2="{x + width}" y2="{y + r * CELL}" '
            f'stroke="{grid}" stroke-width="0.8"/>'
            for r in range(1, spec.rows)
        ]
    for cell in range(spec.cells):
        row, col = divmod(cell, spec.cols)
        cx = x + col * CELL + CELL / 2
        cy = y + (spec.rows - 1 - row) * CELL + CELL / 2
        if cell in cells:
            order = cells.index(cell)
            code = codes[order] if order < len(codes) else spec.supply[0][0]
            drawn, light = _piece(spec, cx, cy, code)
            parts += [*drawn, _number(cx, cy, order + 1, light)]
        elif hole:
            parts.append(f'<circle cx="{cx}" cy="{cy}" r="{CELL * 0.4}" fill="{hole}"/>')
    parts.append(
        f'<rect x="{x - 3}" y="{y - 3}" width="{width + 6}" height="{height + 6}" '
        f'fill="none" stroke="{colour}" stroke-width="2" rx="5"/>'
    )
    return parts


def _labels(branch: dict[str, Any]) -> tuple[str, str]:
    if branch["kind"] == "abstract":
        n = branch["paths"]
        label = f"all {n}: {branch['shape']}" if n > 1 else f"only 1: {branch['shape']}"
    else:
        label = branch["shape"]
    return label, f"rule {branch['rule']}, order: {branch['order']}"


def tree_svg(spec: GameSpec, tree: dict[str, Any]) -> str:
    branches = tree["root"]["branches"]
    board_w = spec.cols * CELL
    widths = []
    for branch in branches:
        label, detail = _labels(branch)
        widths.append(max(board_w, text_width(label, LABEL), text_width(detail, DETAIL)) + GAP)
    width = sum(widths) + GAP if widths else board_w + 2 * GAP
    height = 120 + spec.rows * CELL + 70
    root_x = width / 2
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height}" '
        f'font-family="DejaVu Sans, sans-serif">',
        f'<rect width="{width:.0f}" height="{height}" fill="white"/>',
        f'<circle cx="{root_x}" cy="30" r="16" fill="#f59e0b"/>',
        f'<text x="{root_x}" y="60" font-size="{LABEL}" text-anchor="middle">'
        f"{escape(tree['root']['to_move'])} to move</text>",
    ]
    left = GAP / 2
    for branch, column in zip(branches, widths, strict=True):
        centre = left + column / 2
        x = centre - board_w / 2
        left += column
        colour = COLOURS[branch["kind"]]
        parts.append(
            f'<line x1="{root_x}" y1="68" x2="{centre}" y2="100" stroke="{colour}" '
            f'stroke-width="2"/>'
        )
        path = branch["example"] if branch["kind"] == "abstract" else branch["path"]
        cells = [step for step in path if isinstance(step, int)]
        parts += _board(spec, x, 110, cells, list(branch.get("pieces", [])), colour)
        label, detail = _labels(branch)
        base = 110 + spec.rows * CELL
        parts.append(
            f'<text x="{centre}" y="{base + 22}" font-size="{LABEL}" text-anchor="middle">'
            f"{escape(label)}</text>"
        )
        parts.append(
            f'<text x="{centre}" y="{base + 40}" font-size="{DETAIL}" text-anchor="middle" '
            f'fill="#555">{escape(detail)}</text>'
        )
    parts.append("</svg>")
    return "\n".join(parts)
