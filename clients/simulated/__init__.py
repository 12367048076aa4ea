"""The simulated teacher: the true rules (only here), the oracle that answers by them, and
the scoring of what a learner knows."""
