"""Checking a task program's ordering constraints against a sequence of transfers.

The compiler builds the transfer sequence one transfer at a time and asks
:meth:`ConstraintChecker.partial` after each one whether the sequence so far
already breaks a constraint (for pruning; it only reports definite violations),
and :meth:`ConstraintChecker.final` once the sequence is complete.

A transfer is anything with the attributes of :class:`Outline` (the compiler's
``Transfer`` has them): the cube, its colour, where it was picked, where it went
and the ids of the steps that made it. ``future`` lists outlines of transfers the
current step will certainly still make (in some order), for earlier pruning.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import permutations
from typing import Protocol

from langrobot.planning.program import (
    AlternateConstraint,
    Constraint,
    ContiguousConstraint,
    MoveSet,
    OrderConstraint,
    Pick,
    Position,
    StartsWithConstraint,
    describe_constraint,
)
from langrobot.world.locations import Color, Location


class TransferLike(Protocol):
    cube: str
    color: Color
    source: Location
    destination: Location
    step_ids: tuple[str, ...]


@dataclass(frozen=True)
class Outline:
    """What is known of a transfer before it is made."""

    cube: str
    """Cube id."""
    color: Color
    """Its colour."""
    source: Location
    """Where it will be picked."""
    destination: Location
    """Where it will go."""
    step_ids: tuple[str, ...]
    """Ids of the step (and its group) that will make it."""


Labels = Mapping[str, Sequence[str]]


@dataclass(frozen=True)
class Violation:
    """A broken constraint: its 1-based number in the program and what went wrong."""

    index: int
    """Which constraint (1-based)."""
    message: str
    """'constraint 2 (order: ...) is broken: ...'."""


def matches(ms: MoveSet, t: TransferLike, labels: Labels) -> bool:
    """Whether a transfer matches a move set's filters (``pick`` aside)."""
    if ms.colors and t.color not in ms.colors:
        return False
    if ms.sources and not any(s.covers(t.source) for s in ms.sources):
        return False
    if ms.to and t.destination not in ms.to:
        return False
    if ms.step is not None and ms.step not in t.step_ids:
        return False
    return not (ms.ref is not None and t.cube not in labels.get(ms.ref, ()))


def _selected(ms: MoveSet, members: list[int]) -> list[int]:
    if not members or ms.pick == Pick.ALL:
        return members
    if ms.pick == Pick.FIRST:
        return members[:1]
    if ms.pick == Pick.LAST:
        return members[-1:]
    assert ms.n is not None
    return [members[ms.n - 1]] if len(members) >= ms.n else []


describe = describe_constraint
"""Human text of a constraint (``program.describe_constraint``)."""


class ConstraintChecker:
    """Checks a program's constraints; ``alternate_repeats`` relaxes non-strict alternation."""

    def __init__(self, constraints: Sequence[Constraint], alternate_repeats: int = 0) -> None:
        self.constraints = tuple(constraints)
        self.alternate_repeats = alternate_repeats
        """How many same-destination neighbours a non-strict alternate constraint tolerates."""

    # --- helpers ----------------------------------------------------------------

    @staticmethod
    def _scope(c: Constraint, seq: Sequence[TransferLike]) -> list[TransferLike]:
        within = None if isinstance(c, OrderConstraint) else c.within
        if within is None:
            return list(seq)
        return [t for t in seq if within in t.step_ids]

    def _fail(self, i: int, c: Constraint, why: str) -> Violation:
        return Violation(i, f"constraint {i} ({describe(c)}) is broken: {why}")

    # --- checks -------------------------------------------------------------------

    def partial(
        self,
        seq: Sequence[TransferLike],
        labels: Labels,
        future: Sequence[TransferLike] = (),
    ) -> Violation | None:
        """A definite violation by the sequence so far (and the step's certain future), or None."""
        for i, c in enumerate(self.constraints, start=1):
            why = self._partial_one(c, self._scope(c, seq), labels, self._scope(c, future))
            if why:
                return self._fail(i, c, why)
        return None

    def final(self, seq: Sequence[TransferLike], labels: Labels) -> Violation | None:
        """The first violation by the complete sequence, or None."""
        for i, c in enumerate(self.constraints, start=1):
            why = self._final_one(c, self._scope(c, seq), labels)
            if why:
                return self._fail(i, c, why)
        return None

    def _partial_one(self, c, seq, labels, future) -> str | None:
        if isinstance(c, OrderConstraint):
            if any(g.ref is not None for g in c.groups):
                return None  # labels may still grow: checked at the end
            for a, b in zip(c.groups, c.groups[1:], strict=False):
                why = self._order_partial(a, b, seq, labels, future)
                if why:
                    return why
            return None
        if isinstance(c, StartsWithConstraint):
            if any(m.ref is not None for m in c.moves):
                return None
            return self._prefix(c, seq[: len(c.moves)], labels)
        if isinstance(c, ContiguousConstraint):
            if c.moves.ref is not None:
                return None
            return self._contiguous(c, seq, labels, future, final=False)
        if isinstance(c, AlternateConstraint):
            return self._alternate(c, seq, labels)
        return None

    def _final_one(self, c, seq, labels) -> str | None:
        if isinstance(c, OrderConstraint):
            for a, b in zip(c.groups, c.groups[1:], strict=False):
                sa = _selected(a, [k for k, t in enumerate(seq) if matches(a, t, labels)])
                sb = _selected(b, [k for k, t in enumerate(seq) if matches(b, t, labels)])
                if sa and sb and max(sa) >= min(sb):
                    if max(sa) == min(sb):
                        return f"transfer {max(sa) + 1} ({_show(seq[max(sa)])}) is in both groups"
                    return (
                        f"transfer {max(sa) + 1} ({_show(seq[max(sa)])}) comes after "
                        f"transfer {min(sb) + 1} ({_show(seq[min(sb)])})"
                    )
            return None
        if isinstance(c, StartsWithConstraint):
            if len(seq) < len(c.moves):
                return f"there are only {len(seq)} transfers, the constraint names {len(c.moves)}"
            return self._prefix(c, seq[: len(c.moves)], labels)
        if isinstance(c, ContiguousConstraint):
            return self._contiguous(c, seq, labels, (), final=True)
        if isinstance(c, AlternateConstraint):
            return self._alternate(c, seq, labels)
        return None

    @staticmethod
    def _order_partial(a: MoveSet, b: MoveSet, seq, labels, future) -> str | None:
        a_members = [k for k, t in enumerate(seq) if matches(a, t, labels)]
        b_members = [k for k, t in enumerate(seq) if matches(b, t, labels)]
        # the earliest selected B transfer, when it is already known
        b_min: int | None = None
        if b.pick in (Pick.ALL, Pick.FIRST) and b_members:
            b_min = b_members[0]
        elif b.pick == Pick.NTH and b.n is not None and len(b_members) >= b.n:
            b_min = b_members[b.n - 1]
        if b_min is None:
            return None
        # a lower bound of the latest selected A transfer
        a_max: int | None = None
        if a.pick in (Pick.ALL, Pick.LAST) and a_members:
            a_max = a_members[-1]
        elif a.pick == Pick.FIRST and a_members:
            a_max = a_members[0]
        elif a.pick == Pick.NTH and a.n is not None and len(a_members) >= a.n:
            a_max = a_members[a.n - 1]
        if a_max is not None and a_max >= b_min:
            if a_max == b_min:
                return f"{_show(seq[a_max])} is in both groups"
            return f"{_show(seq[a_max])} comes after {_show(seq[b_min])}"
        if a.pick in (Pick.ALL, Pick.LAST):
            for f in future:
                if matches(a, f, labels):
                    return f"{_show(f)} would come after {_show(seq[b_min])}"
        return None

    @staticmethod
    def _prefix(c: StartsWithConstraint, head, labels) -> str | None:
        pats = c.moves[: len(head)] if c.ordered else c.moves
        if c.ordered:
            for k, (t, m) in enumerate(zip(head, pats, strict=False)):
                if not matches(m, t, labels):
                    return f"transfer {k + 1} is {_show(t)}, not a {m.pattern()}"
            return None
        for perm in permutations(range(len(c.moves)), len(head)):
            if all(matches(c.moves[p], t, labels) for p, t in zip(perm, head, strict=True)):
                return None
        return (
            f"the first transfers ({'; '.join(_show(t) for t in head)}) do not match the patterns"
        )

    @staticmethod
    def _contiguous(c: ContiguousConstraint, seq, labels, future, final: bool) -> str | None:
        member = [matches(c.moves, t, labels) for t in seq]
        if not any(member):
            return None  # nothing matched (yet): vacuous
        first = member.index(True)
        last = len(member) - 1 - member[::-1].index(True)
        if not all(member[first : last + 1]):
            gap = next(k for k in range(first, last + 1) if not member[k])
            return f"transfer {gap + 1} ({_show(seq[gap])}) breaks the block"
        broken = last < len(member) - 1
        if broken and any(matches(c.moves, f, labels) for f in future):
            return f"the block was interrupted by {_show(seq[last + 1])} and more of it remains"
        if c.position == Position.START and first != 0:
            return f"the block starts at transfer {first + 1}, not 1"
        if c.position == Position.MIDDLE and first == 0:
            return "the block opens the sequence"
        if c.position == Position.END and broken:
            return f"the block ends at transfer {last + 1}, before the end"
        if final and c.position == Position.MIDDLE and last == len(member) - 1:
            return "the block closes the sequence"
        return None

    def _alternate(self, c: AlternateConstraint, seq, labels) -> str | None:
        dests = [t.destination for t in seq if matches(c.moves, t, labels)]
        repeats = sum(1 for x, y in zip(dests, dests[1:], strict=False) if x == y)
        allowed = 0 if c.strict else self.alternate_repeats
        if repeats > allowed:
            return f"{repeats} consecutive transfers to the same place (allowed {allowed})"
        return None


def _show(t: TransferLike) -> str:
    return f"{t.cube} {t.source.value} -> {t.destination.value}"
