"""Write the study tables as files: CSV or Parquet, one file per table in one folder.

All or nothing: every file is written beside its final name first and renamed only when
all of them are complete, so a failed export leaves no table behind (and a folder it made
is removed again). Parquet goes through pyarrow with each column's type declared, so a
column that is empty in one export still has its type.
"""

from __future__ import annotations

import contextlib
import csv
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from showme.clients.study.tables import TABLES, Row, Tables

FORMATS = ("jsonl", "csv", "parquet")


class ExportError(ValueError):
    """An export that cannot be written: one line says why."""


def write_tables(tables: Tables, folder: Path, fmt: str) -> list[Path]:
    """`folder/<table>.<fmt>` for every table; the paths written."""
    if fmt not in ("csv", "parquet"):
        raise ExportError(f"tables are written as csv or parquet, not {fmt!r}")
    if folder.exists() and not folder.is_dir():
        raise ExportError(f"{folder} is a file: tables go into a folder (-o DIR)")
    made = not folder.exists()
    written: list[tuple[Path, Path]] = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for name, columns in TABLES.items():
            final = folder / f"{name}.{fmt}"
            partial = folder / f".{name}.{fmt}.partial"
            written.append((partial, final))
            writer = _write_csv if fmt == "csv" else _write_parquet
            writer(partial, columns, tables.rows(name))
        for partial, final in written:
            os.replace(partial, final)
    except BaseException:
        for partial, _ in written:
            partial.unlink(missing_ok=True)
        if made:
            _remove_empty(folder)
        raise
    return [final for _, final in written]


def read_table(folder: Path, name: str) -> list[Row]:
    """The rows of `folder/<name>.parquet` or, failing that, `<name>.csv`, typed as written."""
    columns = TABLES[name]
    parquet, text = folder / f"{name}.parquet", folder / f"{name}.csv"
    if parquet.is_file():
        import pyarrow.parquet as pq

        try:
            rows: list[Row] = pq.read_table(parquet).to_pylist()
        except (OSError, ValueError) as error:
            raise ExportError(f"{parquet}: not a table showme wrote ({error})") from None
    elif text.is_file():
        with text.open(newline="", encoding="utf-8") as lines:
            rows = [_typed(row, columns) for row in csv.DictReader(lines)]
    else:
        raise ExportError(f"no {name}.parquet or {name}.csv in {folder}")
    missing = set(columns) - set(rows[0]) if rows else set()
    if missing:
        raise ExportError(f"{folder}/{name}: no column {sorted(missing)[0]!r}")
    return rows


def _typed(row: dict[str, str], columns: dict[str, type]) -> Row:
    def value(text: str | None, kind: type) -> Any:
        if text is None or text == "":
            return None
        if kind is bool:
            return text == "True"
        return kind(text)

    try:
        return {name: value(row.get(name), kind) for name, kind in columns.items()}
    except ValueError as error:
        raise ExportError(f"a value does not read ({error})") from None


def _remove_empty(folder: Path) -> None:
    with contextlib.suppress(OSError):  # something else is in it now: not ours to remove
        folder.rmdir()


def _write_csv(path: Path, columns: dict[str, type], rows: Iterable[Row]) -> None:
    with path.open("w", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(out, fieldnames=list(columns), extrasaction="raise")
        writer.writeheader()
        writer.writerows(rows)


def _write_parquet(path: Path, columns: dict[str, type], rows: list[Row]) -> None:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:  # pragma: no cover - pyarrow is a dependency
        raise ExportError("parquet needs pyarrow: pip install pyarrow") from None
    types: dict[type, Any] = {
        str: pa.string(),
        int: pa.int64(),
        float: pa.float64(),
        bool: pa.bool_(),
    }
    schema = pa.schema([(name, types[kind]) for name, kind in columns.items()])
    pq.write_table(pa.Table.from_pylist(rows, schema=schema), path)
