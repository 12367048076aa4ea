"""The learned tree as a picture (Figure 4): one column per branch, each with a small board
showing its example path, numbered in playing order, under the root node."""

from __future__ import annotations

from html import escape
from typing import Any

from showme.schema.game import GameSpec

CELL = 18
GAP = 30
COLOURS = {"abstract": "#3b82f6", "specific": "#16a34a"}
PIECE = {"discs": "#eab308", "marks": "#0891b2", "gobblet": "#2563eb", "quarto": "#52525b"}


def _board(spec: GameSpec, x: float, y: float, cells: list[int], colour: str) -> list[str]:
    parts = [
        f'<rect x="{x}" y="{y}" width="{spec.cols * CELL}" height="{spec.rows * CELL}" '
        f'fill="#1e3a8a" rx="3"/>'
    ]
    for cell in range(spec.cells):
        row, col = divmod(cell, spec.cols)
        cx = x + col * CELL + CELL / 2
        cy = y + (spec.rows - 1 - row) * CELL + CELL / 2
        fill = PIECE[spec.look] if cell in cells else "#e5e7eb"
        parts.append(f'<circle cx="{cx}" cy="{cy}" r="{CELL * 0.38}" fill="{fill}"/>')
        if cell in cells:
            order = cells.index(cell) + 1
            parts.append(
                f'<text x="{cx}" y="{cy + 4}" font-size="10" text-anchor="middle" '
                f'fill="#111">{order}</text>'
            )
    parts.append(
        f'<rect x="{x - 3}" y="{y - 3}" width="{spec.cols * CELL + 6}" '
        f'height="{spec.rows * CELL + 6}" '
        f'fill="none" stroke="{colour}" stroke-width="2" rx="5"/>'
    )
    return parts


def tree_svg(spec: GameSpec, tree: dict[str, Any]) -> str:
    branches = tree["root"]["branches"]
    width_each = spec.cols * CELL + GAP
    width = max(1, len(branches)) * width_each + GAP
    height = 120 + spec.rows * CELL + 70
    root_x = width / 2
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'font-family="sans-serif">',
        f'<rect width="{width}" height="{height}" fill="white"/>',
        f'<circle cx="{root_x}" cy="30" r="16" fill="#f59e0b"/>',
        f'<text x="{root_x}" y="60" font-size="12" text-anchor="middle">'
        f"{escape(tree['root']['to_move'])} to move</text>",
    ]
    for index, branch in enumerate(branches):
        x = GAP + index * width_each
        centre = x + spec.cols * CELL / 2
        colour = COLOURS[branch["kind"]]
        parts.append(
            f'<line x1="{root_x}" y1="68" x2="{centre}" y2="100" stroke="{colour}" '
            f'stroke-width="2"/>'
        )
        path = branch["example"] if branch["kind"] == "abstract" else branch["path"]
        cells = [step for step in path if isinstance(step, int)]
        parts += _board(spec, x, 110, cells, colour)
        label = (
            f"all {branch['paths']}: {branch['shape']}"
            if branch["kind"] == "abstract"
            else branch["shape"]
        )
        base = 110 + spec.rows * CELL
        parts.append(
            f'<text x="{centre}" y="{base + 20}" font-size="11" text-anchor="middle">'
            f"{escape(label)}</text>"
        )
        detail = f"rule {branch['rule']}, order: {branch['order']}"
        parts.append(
            f'<text x="{centre}" y="{base + 36}" font-size="10" text-anchor="middle" '
            f'fill="#555">{escape(detail)}</text>'
        )
    parts.append("</svg>")
    return "\n".join(parts)
