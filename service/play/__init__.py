"""Play: search over the game's a-priori move rules with a pluggable win predicate."""
