"""Benchmarks behind `showme bench`: the figures of the README's performance section."""
