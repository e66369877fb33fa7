"""Benchmarks: task suites, the expectation vocabulary and the checker (docs/suites.md)."""
