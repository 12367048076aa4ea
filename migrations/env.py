"""Alembic's environment: migrate the connection handed in, or one made from the URL.

The tables to compare with (`target_metadata`, for autogenerating a revision) are handed
in too (`alembic_config(metadata=...)`, with `service/store/tables.py`'s), so that the
migrations never import the store that runs them.
"""

from __future__ import annotations

from alembic import context
from sqlalchemy import Connection, create_engine


def _migrate(connection: Connection) -> None:
    metadata = context.config.attributes.get("target_metadata")
    context.configure(connection=connection, target_metadata=metadata, render_as_batch=True)
    with context.begin_transaction():
        context.run_migrations()


def _run() -> None:
    connection = context.config.attributes.get("connection")
    if connection is not None:
        _migrate(connection)
        return
    url = context.config.get_main_option("sqlalchemy.url")
    if not url:
        raise RuntimeError("no connection and no sqlalchemy.url: use showme.migrations")
    with create_engine(url).connect() as conn:
        _migrate(conn)
        conn.commit()


if context.is_offline_mode():
    raise RuntimeError("showme migrations run online only")
_run()
