"""Alembic revisions of the event store schema, oldest first."""
