"""Evaluation: sessions in this process against the simulated teacher (`sessions.py`),
what a learner knows by the true rules (`measure.py`), `showme eval` and its learning
curves, the games a learner plays after its sessions, and the worker pool they share."""
