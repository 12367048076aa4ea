"""Refereeing: whole games between two players judged by the true rules (`referee.py`),
the reference player a learner is measured against (`reference.py`), and matches of
many games (`match.py`)."""
