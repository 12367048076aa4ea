"""service/dialog."""
