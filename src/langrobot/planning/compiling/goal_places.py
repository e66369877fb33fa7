"""The goal solver's conditions on one place, and the counts its bound is made of.

A :class:`PlaceSpec` folds every condition a goal puts on one place (an exact stack,
exact contents, allowed colours, counts) into one check over the place's labels, bottom
-> top; :class:`Tracker` runs that check one label at a time.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from langrobot.planning.program.goals import is_cube_id, item_color


def _multiset_ok(labels: Sequence[str], items: Counter[str], colors: dict[str, str]) -> bool:
    left = Counter(items)
    for label in labels:
        if left[label] > 0:  # the id item, or the colour item of a colour label
            left[label] -= 1
            continue
        col = colors[label]
        if label != col and left[col] > 0:
            left[col] -= 1
            continue
        return False
    return True


def _multiset_left(labels: Sequence[str], items: Counter[str], colors: dict[str, str]) -> list:
    left = Counter(items)
    for label in labels:
        if left[label] > 0:
            left[label] -= 1
        elif left[colors[label]] > 0:
            left[colors[label]] -= 1
    return [i for i, n in left.items() for _ in range(n)]


@dataclass(frozen=True)
class PlaceSpec:
    """The conditions on one place, folded together."""

    exact: tuple[str, ...] | None = None
    """A stack, bottom -> top (plates only)."""
    multi: tuple[Counter[str], ...] = ()
    """Exact contents in any order."""
    only: tuple[tuple[frozenset[str], bool], ...] = ()
    """Allowed colours, and whether at least one cube must be there."""
    counts: tuple[tuple[str | None, int], ...] = ()
    """Exact count of a colour (None: of every cube)."""

    def required(self, color: str) -> int:
        """How many cubes of ``color`` the place must end with (at least)."""
        n = 0
        if self.exact is not None:
            n = sum(1 for i in self.exact if item_color(i) == color)
        for items in self.multi:
            n = max(n, sum(k for i, k in items.items() if item_color(i) == color))
        for c, k in self.counts:
            if c == color:
                n = max(n, k)
        return n

    def tracker(self, colors: dict[str, str]) -> Tracker:
        """An incremental checker: admit labels one by one while the contents stay possible."""
        return Tracker(self, colors)

    def ok(self, labels: Sequence[str], colors: dict[str, str]) -> bool:
        """Could the place's final contents start with (plates) / contain (zones) these?"""
        t = self.tracker(colors)
        return all(t.admit(label) for label in labels)

    def complete(self, labels: Sequence[str], colors: dict[str, str]) -> bool:
        if not self.ok(labels, colors):
            return False
        if self.exact is not None and len(labels) != len(self.exact):
            return False
        if any(len(labels) != sum(items.values()) for items in self.multi):
            return False
        if any(least and not labels for _, least in self.only):
            return False
        return all(
            sum(1 for lb in labels if color is None or colors[lb] == color) == n
            for color, n in self.counts
        )

    def needs(self, labels: Sequence[str], colors: dict[str, str]) -> list[tuple[str, object]]:
        """What still has to come here, given that ``labels`` stay (the largest single demand)."""
        options: list[list[tuple[str, object]]] = []
        if self.exact is not None:
            options.append([need_of(i) for i in self.exact[len(labels) :]])
        for items in self.multi:
            options.append([need_of(i) for i in _multiset_left(labels, items, colors)])
        for _, least in self.only:
            if least and not labels:
                options.append([("any", 1)])
        for color, n in self.counts:
            have = sum(1 for lb in labels if color is None or colors[lb] == color)
            kind = ("col", color) if color is not None else ("any", 1)
            options.append([kind] * max(0, n - have))
        return max(options, key=len) if options else []


class Tracker:
    """Running check of :meth:`PlaceSpec.ok` (one label at a time)."""

    def __init__(self, spec: PlaceSpec, colors: dict[str, str]) -> None:
        self.spec = spec
        self.colors = colors
        self.n = 0
        self.left = [Counter(items) for items in spec.multi]
        self.counted = [0] * len(spec.counts)

    def admit(self, label: str) -> bool:
        """Add ``label`` if the contents stay possible; False (and nothing added) otherwise."""
        spec, col = self.spec, self.colors[label]
        if spec.exact is not None:
            if self.n >= len(spec.exact):
                return False
            item = spec.exact[self.n]
            if label != item and (is_cube_id(item) or col != item):
                return False
        takes: list[str] = []
        for left in self.left:
            if left[label] > 0:
                takes.append(label)
            elif label != col and left[col] > 0:
                takes.append(col)
            else:
                return False
        for allowed, _ in spec.only:
            if col not in allowed:
                return False
        hits = [color is None or color == col for color, _ in spec.counts]
        for k, (_, n) in enumerate(spec.counts):
            if hits[k] and self.counted[k] >= n:
                return False
        for left, key in zip(self.left, takes, strict=True):
            left[key] -= 1
        for k, hit in enumerate(hits):
            self.counted[k] += hit
        self.n += 1
        return True


@dataclass(frozen=True)
class Summary:
    """One place's share of the bound."""

    leaving: int
    leave_colors: dict[str, int]
    need_colors: dict[str, int]
    any_need: int
    twice: int
    target: int | None
    """The one plate the lowest leaving cube can end on (not this one), if any."""
    dirty: bool
    """A plate with cubes that must leave."""


def cycles(edges: dict[int, int]) -> int:
    """How many cycles a graph with at most one edge out of each node has.

    Edge P -> Q: the lowest cube that must leave plate P can only end on plate Q, and Q has
    cubes that must leave too. Q is clean only once its own lowest such cube left; so in a
    cycle the first of those cubes to leave cannot go to its final place: one extra move.
    """
    found = 0
    done: set[int] = set()
    for start in edges:
        path: list[int] = []
        node: int | None = start
        while node is not None and node not in done and node not in path:
            path.append(node)
            node = edges.get(node)
        if node is not None and node in path:
            found += 1
        done.update(path)
    return found


def need_of(item: str) -> tuple[str, object]:
    return ("id", item) if is_cube_id(item) else ("col", item)
