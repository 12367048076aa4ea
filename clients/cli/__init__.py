"""The `showme` command line: parsing, and the commands that compose the other rooms."""

from showme.clients.cli.main import main

__all__ = ["main"]
