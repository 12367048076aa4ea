"""Engines for the event store, and where the database is.

SQLite gets the pysqlite recipe from the SQLAlchemy documentation: the driver's own
transaction handling is switched off on connect, and the "begin" event emits the BEGIN
itself, `BEGIN IMMEDIATE` for connections marked as writers, so that a writer takes
the write lock before it reads the stream version it checks (no deadlock-prone lock
upgrade, and DDL in migrations becomes transactional). WAL lets readers go on while
one writer writes. PostgreSQL needs nothing of this: the same code runs on its default
READ COMMITTED, where `UNIQUE(stream_id, stream_version)` catches racing writers.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

import platformdirs
from sqlalchemy import Engine, create_engine, event
from sqlalchemy.engine import Connection, make_url

from showme.service.store.errors import StoreError

Synchronous = Literal["FULL", "NORMAL"]
#: dialogd's `--db` for a scratch SQLite file deleted on exit (`service/daemon/dialogd.py`).
SCRATCH = "memory:"
WRITER = "showme_writer"
"""Execution option that makes a SQLite transaction start with BEGIN IMMEDIATE."""


def resolve_db_url(cli_value: str | None, env: Mapping[str, str] | None = None) -> str:
    """The database URL: `--db`, then `SHOWME_DB`, then `showme.db` in the user data dir.

    A value without `://` is a file path and becomes a SQLite URL of its absolute path.
    `memory:` is dialogd's scratch database (it owns the file and deletes it); anywhere
    else it would become a file named `memory:` in the working folder, so it is refused.
    """
    environ = os.environ if env is None else env
    value = cli_value or environ.get("SHOWME_DB") or None
    if value == SCRATCH:
        raise StoreError(
            "--db memory: is dialogd's scratch database; here give a file or a URL "
            "(sqlite:///path.db, postgresql://...), or leave --db out"
        )
    if value is None:
        value = str(platformdirs.user_data_path("showme") / "showme.db")
    if "://" in value:
        return value
    return f"sqlite:///{Path(value).expanduser().resolve()}"


def sqlite_path(url: str) -> Path | None:
    """The file of a SQLite URL (None for other databases or in-memory SQLite)."""
    parsed = make_url(url)
    if parsed.get_backend_name() != "sqlite" or parsed.database in (None, "", ":memory:"):
        return None
    return Path(parsed.database)


def create_store_engine(
    url: str, *, synchronous: Synchronous = "FULL", busy_timeout_s: float = 5.0
) -> Engine:
    """An engine configured for the event store. Only the default database's folder (the
    user data directory) is made: a folder named by the user that does not exist is a
    mistake to say, not a tree of folders to create behind their back."""
    path = sqlite_path(url)
    if path is None:
        return create_engine(url, connect_args=_postgres_args(url, busy_timeout_s))
    if path.parent == platformdirs.user_data_path("showme").resolve():
        path.parent.mkdir(parents=True, exist_ok=True)
    elif not path.parent.is_dir():
        raise StoreError(f"{path}: no such folder {path.parent}; nothing was created")
    engine = create_engine(url, connect_args={"timeout": busy_timeout_s})
    _configure_sqlite(engine, synchronous, busy_timeout_s)
    return engine


def _postgres_args(url: str, busy_timeout_s: float) -> dict[str, Any]:
    """PostgreSQL's counterpart of the busy timeout: wait that long for a lock, no longer."""
    if make_url(url).get_backend_name() != "postgresql":
        return {}
    return {"options": f"-c lock_timeout={int(busy_timeout_s * 1000)}"}


def _configure_sqlite(engine: Engine, synchronous: Synchronous, busy_timeout_s: float) -> None:
    if synchronous not in ("FULL", "NORMAL"):
        raise ValueError(f"synchronous must be FULL or NORMAL, not {synchronous!r}")

    @event.listens_for(engine, "connect")
    def _on_connect(dbapi_connection: Any, _record: Any) -> None:
        dbapi_connection.isolation_level = None  # we emit BEGIN ourselves, below
        cursor = dbapi_connection.cursor()
        cursor.execute(f"PRAGMA busy_timeout = {int(busy_timeout_s * 1000)}")
        cursor.execute("PRAGMA journal_mode = WAL")
        cursor.execute(f"PRAGMA synchronous = {synchronous}")
        cursor.close()

    @event.listens_for(engine, "begin")
    def _on_begin(conn: Connection) -> None:
        writer = conn.get_execution_options().get(WRITER, False)
        conn.exec_driver_sql("BEGIN IMMEDIATE" if writer else "BEGIN")
