"""The event store's tables as SQLAlchemy Core metadata.

The store queries through these; Alembic revisions in `showme.migrations` create them
(nothing calls `create_all` outside tests, where a test checks the two agree).
"""

from __future__ import annotations

from sqlalchemy import (
    JSON,
    BigInteger,
    Column,
    DateTime,
    Index,
    Integer,
    MetaData,
    String,
    Table,
    Text,
    UniqueConstraint,
)
from sqlalchemy.dialects.postgresql import JSONB

metadata = MetaData()

# SQLite only makes INTEGER PRIMARY KEY an alias of rowid; PostgreSQL wants 64 bits.
Position = BigInteger().with_variant(Integer(), "sqlite")
Json = JSON().with_variant(JSONB(), "postgresql")

events = Table(
    "events",
    metadata,
    Column("position", Position, primary_key=True, autoincrement=True),
    Column("stream_id", String(200), nullable=False),
    Column("stream_version", Integer, nullable=False),
    Column("session_id", String(200), nullable=False),
    Column("type", String(100), nullable=False),
    Column("schema_version", Integer, nullable=False),
    Column("recorded_at", DateTime(timezone=True), nullable=False),
    Column("payload", Json, nullable=False),
    UniqueConstraint("stream_id", "stream_version", name="uq_events_stream_version"),
    Index("ix_events_session", "session_id", "position"),
    sqlite_autoincrement=True,
)

snapshots = Table(
    "snapshots",
    metadata,
    Column("stream_id", String(200), primary_key=True),
    Column("version", Integer, primary_key=True),
    Column("state_version", Integer, nullable=False, server_default="1"),
    Column("taken_at", DateTime(timezone=True), nullable=False),
    Column("state", Json, nullable=False),
)

sessions = Table(
    "sessions",
    metadata,
    Column("session_id", String(200), primary_key=True),
    Column("stream_id", String(200), nullable=False),
    Column("learner", String(200), nullable=False),
    Column("game", String(100), nullable=False),
    Column("policy", String(100), nullable=False),
    Column("teacher", String(100), nullable=False),
    Column("status", String(20), nullable=False),
    Column("turns", Integer, nullable=False),
    Column("started_at", DateTime(timezone=True), nullable=False),
    Column("updated_at", DateTime(timezone=True), nullable=False),
    Column("finished_at", DateTime(timezone=True), nullable=True),
    Column("reason", Text, nullable=True),
    Column("last_version", Integer, nullable=False),
    Index("ix_sessions_learner", "learner", "started_at"),
)

leases = Table(
    "leases",
    metadata,
    Column("name", String(200), primary_key=True),
    Column("holder", String(200), nullable=False),
    Column("expires_at", DateTime(timezone=True), nullable=False),
)
