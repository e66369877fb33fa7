""" "Do the same for the blue cubes": the clause before, again, for other cubes (issue 21).

The grammar reads "do the same for / with X" as a :class:`SameClause`; :func:`expand_same`
replaces it by a copy of the move or sort clause before it whose cubes are X. It repeats
what that clause does with its cubes (where they go), not which cubes: a clause before it
that is not one move or sort of one item, or whose item names where its cubes come from
while X does not, is refused rather than guessed.
"""

from __future__ import annotations

import copy
from dataclasses import replace

from langrobot.planning.building.terms import refuse
from langrobot.planning.english.frames import Clause, MoveClause, SameClause, SortClause

__all__ = ["expand_same"]


def expand_same(clauses: list[Clause]) -> list[Clause]:
    """``clauses`` with each "do the same for X" spelled out as the clause before it."""
    out: list[Clause] = []
    for c in clauses:
        if isinstance(c, SameClause):
            out.append(_again(out[-1] if out else None, c))
        else:
            out.append(c)
    return out


def _again(before: Clause | None, same: SameClause) -> Clause:
    said = f"'do the same for {same.cubes.text}'"
    if isinstance(before, SortClause) and not (before.elliptic or before.starting or before.plan):
        return replace(before, cubes=same.cubes, first=False, last=False)
    if not isinstance(before, MoveClause) or len(before.items) != 1:
        raise refuse(f"{said}: the clause before it is not one move or sort to repeat")
    item = before.items[0]
    if item.cubes.ref is not None and same.cubes.ref is not None:
        raise refuse(f"{said}: name the cubes to do it for")
    if (item.source is not None or item.cubes.source is not None) and same.cubes.source is None:
        raise refuse(
            f"{said}: the clause before it takes its cubes from a place; say where "
            f"{same.cubes.text!r} come from"
        )
    again = copy.deepcopy(before)
    again.items[0] = replace(item, cubes=same.cubes, source=None, rank=None)
    again.order = None
    return again
