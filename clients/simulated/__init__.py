"""The simulated world: the true rules (only here), the facts and positions they decide,
the legality of a move, and the simulated teacher that answers by them: the oracle that
refereeing, evaluation and training judge a learner against."""
