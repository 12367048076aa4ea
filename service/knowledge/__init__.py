"""service/knowledge."""
