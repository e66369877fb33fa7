"""Filling in the run record while running, and the tree views used while running.

The record's fields are defined once, in :class:`langrobot.record.RunRecord` (the fields of
docs/architecture.md "The run record" plus ``execution.recoveries``, ``execution.ticks``,
``execution.failed_step``, ``execution.holding``, ``loose_cubes`` (ground truth: cubes
neither in a plate's stack nor flat in a zone, with where and why), ``validation``,
``history`` and ``events``); the executor fills in a :class:`~langrobot.record.RunRecord`
as the run goes and serialises it once, at the end.
"""

from __future__ import annotations

from collections import Counter
from enum import StrEnum

import py_trees

from langrobot.runtime import JSON
from langrobot.world.locations import ALL_LOCATIONS, is_plate


class RunStatus(StrEnum):
    """The run record's ``status``."""

    SUCCEEDED = "succeeded"
    """The tree ended in SUCCESS."""
    FAILED = "failed"
    """The tree ran and ended in FAILURE, or was stopped."""
    REJECTED = "rejected"
    """The plan was refused or invalid: nothing moved."""


def moves_since(before: list[JSON], after: list[JSON]) -> list[JSON]:
    """The ground-truth moves in ``after`` that were not already in ``before`` (multiset)."""
    seen = Counter(tuple(sorted(m.items())) for m in before)
    out = []
    for move in after:
        key = tuple(sorted(move.items()))
        if seen[key] > 0:
            seen[key] -= 1
            continue
        out.append(dict(move))
    return out


def node_statuses(root: py_trees.behaviour.Behaviour) -> list[JSON]:
    """Name and status of every node, root first then the steps in order."""
    nodes = [root, *(n for n in root.iterate() if n is not root)]
    return [{"name": n.name, "status": n.status.value} for n in nodes]


def tree_text(root: py_trees.behaviour.Behaviour) -> str:
    """The tree with each node's status (py_trees' unicode rendering)."""
    return py_trees.display.unicode_tree(root, show_status=True)


def scene_of_final(final: dict[str, list[str]], seed: int) -> JSON:
    """A ``scene``-shaped dict (``seed``, ``cubes``) from a ground-truth ``final``."""
    return {"seed": seed, "cubes": {loc: list(c) for loc, c in final.items() if c}}


def placed_message(placements: int) -> str:
    return f"placed {placements} cube" + ("" if placements == 1 else "s")


def final_difference(actual: dict[str, list[str]], predicted: dict[str, list[str]]) -> list[str]:
    """Where a ground-truth ``final`` differs from a predicted one, one sentence per location.

    Plates compare bottom -> top exactly, zones as multisets of colours; a cube
    ``held`` or ``loose`` (extra keys of the ground truth) is always a difference.
    Empty when they agree.
    """
    out = []
    for loc in ALL_LOCATIONS:
        a, p = actual.get(loc.value, []), predicted.get(loc.value, [])
        if (a != p) if is_plate(loc) else (sorted(a) != sorted(p)):
            out.append(f"{loc.value} has {_colors(a)}, predicted {_colors(p)}")
    names = {loc.value for loc in ALL_LOCATIONS}
    for key, cubes in actual.items():
        if key not in names and cubes:
            out.append(f"{key}: {_colors(cubes)}")
    return out


def _colors(cubes: list[str]) -> str:
    return "[" + ", ".join(cubes) + "]" if cubes else "nothing"


def finals_agree(actual: dict[str, list[str]], predicted: dict[str, list[str]]) -> bool:
    """Whether a ground-truth ``final`` matches a predicted one.

    Plates must match bottom -> top exactly; a surface zone's cubes stand side by
    side, so zones compare as multisets of colours. A cube held or off the table
    (extra keys of the ground truth) is a mismatch.
    """
    return not final_difference(actual, predicted)
