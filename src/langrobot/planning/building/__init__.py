"""Clause frames -> task program: references resolved, counts checked against the scene, constraints."""
