"""`showme games`: every shipped game with what a teacher needs to know about it, the way
to win included (a person teaching the robot knows the rules; the robot does not)."""

from __future__ import annotations

from typing import Any

from rich.table import Table

from showme.clients.simulated.rules import true_patterns
from showme.clients.simulated.true_rules import WinShape, true_rules
from showme.schema.game import game_path, game_spec


def win_words(win: WinShape) -> str:
    """One way to win, in words: "4 in a line (horizontal, vertical), one owner"."""
    if win.shape == "square":
        shape = f"{win.length}x{win.length} square"
    elif win.shape == "cells":
        cells = " ".join(f"({r},{c})" for r, c in win.cells)
        turns = {"quarter": ", turned", "half": ", turned halfway", "none": ""}[win.rotate]
        shape = f"the shape {cells}{turns}{', mirrored' if win.mirror else ''}"
    elif win.shape == "count":
        lines = {"horizontal": "row", "vertical": "column", "diagonal": "diagonal"}
        lines["antidiagonal"] = "antidiagonal"
        where = " or ".join(dict.fromkeys(lines[d] for d in win.directions))
        shape = f"{win.length} anywhere in one {where}"
    else:
        every = len(set(win.directions)) == 4
        where = "any direction" if every else " or ".join(win.directions)
        shape = f"{'exactly ' if win.exact else ''}{win.length} in a line, {where}"
    share = "all one player's" if win.share == "owner" else "sharing a feature"
    extra = ", not closed at both ends by the other player" if win.blocked else ""
    return f"{shape}, {share}{extra}"


def describe_games(names: list[str]) -> list[dict[str, Any]]:
    rows = []
    for name in names:
        spec = game_spec(name)
        rules = true_rules(spec)
        rows.append(
            {
                "name": name,
                "title": spec.title,
                "rows": spec.rows,
                "cols": spec.cols,
                "gravity": spec.gravity,
                "stacking": spec.stacking,
                "players": [p.name for p in spec.players],
                "features": [f.name for f in spec.features],
                "pieces": sum(n for _, n in spec.supply),
                "wins": [win_words(w) for w in rules.wins],
                # As coverage counts them: Quarto's line of four is 8 patterns, one per
                # feature value the pieces may share.
                "win_patterns": len(true_patterns(spec, 1)),
                "file": str(game_path(name)),
            }
        )
    return rows


def games_table(rows: list[dict[str, Any]]) -> Table:
    table = Table(title="games (--game NAME, or --game PATH for a file of your own)")
    for column in ("name", "title", "board", "pieces", "how to win"):
        table.add_column(column)
    for row in rows:
        board = f"{row['rows']}x{row['cols']}" + (", gravity" if row["gravity"] else "")
        board += ", stacking" if row["stacking"] else ""
        table.add_row(row["name"], row["title"], board, str(row["pieces"]), "; ".join(row["wins"]))
    return table


def describe_file(row: dict[str, Any]) -> str:
    """One game described for the person who wrote its file: what the robot will be told
    (board, players, pieces) and what it has to learn (the ways to win, and how many
    winning patterns they define, the number its coverage is counted against)."""
    spec = game_spec(row["name"])
    board = f"{row['rows']} rows x {row['cols']} columns"
    board += ", gravity" if row["gravity"] else ""
    board += ", stacking" if row["stacking"] else ""
    players = ", ".join(p.name + (f" (pieces {p.owns})" if p.owns else "") for p in spec.players)
    features = ", ".join(f"{f.name} ({', '.join(f.words)})" for f in spec.features)
    lines = [
        f"{row['file']}: {row['title']}, a valid game file",
        f"  board      {board}",
        f"  players    {players}",
        f"  pieces     {row['pieces']} ({len(spec.supply)} kinds); features: {features}",
        *(f"  to win     {w}" for w in row["wins"]),
        f"  patterns   {row['win_patterns']} winning patterns for each player",
    ]
    return "\n".join(lines)
