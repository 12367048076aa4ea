"""Alembic environment and versions for the event store.

Alembic is configured here in code, with `script_location` pointing at this installed
package, so migrations run the same from a wheel as from a checkout; there is no
alembic.ini to find. `upgrade_to_head` runs when a store opens.
"""

from __future__ import annotations

from importlib.resources import files

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import Connection, Engine, text

# Any constant will do: it serialises concurrent upgrades of one PostgreSQL database.
_PG_UPGRADE_LOCK = 0x5307E


def alembic_config(connection: Connection | None = None, url: str | None = None) -> Config:
    """A Config for this package's scripts, bound to a connection or to a URL."""
    config = Config()
    config.set_main_option("script_location", str(files("showme.migrations")))
    if url is not None:
        config.set_main_option("sqlalchemy.url", url.replace("%", "%%"))
    if connection is not None:
        config.attributes["connection"] = connection
    return config


def head_revision() -> str:
    head = ScriptDirectory.from_config(alembic_config()).get_current_head()
    assert head is not None, "the migrations package has no revisions"
    return head


def current_revision(connection: Connection) -> str | None:
    return MigrationContext.configure(connection).get_current_revision()


def upgrade_to_head(engine: Engine, *, writer_option: str = "showme_writer") -> str:
    """Bring the database to the head revision in one write transaction; return it.

    A database already at head costs one query. Two processes opening a fresh database
    at once are serialised: SQLite by BEGIN IMMEDIATE, PostgreSQL by an advisory lock.
    """
    head = head_revision()
    with engine.connect() as probe:
        if current_revision(probe) == head:
            return head
    with engine.connect().execution_options(**{writer_option: True}) as conn, conn.begin():
        if conn.dialect.name == "postgresql":
            conn.execute(text("SELECT pg_advisory_xact_lock(:k)"), {"k": _PG_UPGRADE_LOCK})
        command.upgrade(alembic_config(conn), "head")
    return head
