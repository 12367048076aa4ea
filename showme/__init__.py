"""showme: a robot that learns how to win board games from demonstrations and dialog."""

__version__ = "0.1.0"
