"""Benchmarks behind `showme bench`: the figures of docs/performance.md."""
