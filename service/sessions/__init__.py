"""The one session engine."""
