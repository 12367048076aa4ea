"""Sessions projection, and the format of a snapshot's state.

Snapshots gain `state_version` so that a learner state written by older code is
ignored (and refolded) rather than misread; SQLite alters it in batch mode.

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-13
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002"
down_revision = "0001"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("snapshots") as batch:
        batch.add_column(sa.Column("state_version", sa.Integer, nullable=False, server_default="1"))
    op.create_table(
        "sessions",
        sa.Column("session_id", sa.String(200), primary_key=True),
        sa.Column("stream_id", sa.String(200), nullable=False),
        sa.Column("learner", sa.String(200), nullable=False),
        sa.Column("game", sa.String(100), nullable=False),
        sa.Column("policy", sa.String(100), nullable=False),
        sa.Column("teacher", sa.String(100), nullable=False),
        sa.Column("status", sa.String(20), nullable=False),
        sa.Column("turns", sa.Integer, nullable=False),
        sa.Column("started_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column("updated_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column("finished_at", sa.DateTime(timezone=True), nullable=True),
        sa.Column("reason", sa.Text, nullable=True),
        sa.Column("last_version", sa.Integer, nullable=False),
    )
    op.create_index("ix_sessions_learner", "sessions", ["learner", "started_at"])


def downgrade() -> None:
    op.drop_index("ix_sessions_learner", table_name="sessions")
    op.drop_table("sessions")
    with op.batch_alter_table("snapshots") as batch:
        batch.drop_column("state_version")
