"""The checker: does a run record's ground truth meet a task's expectation?

It reads only the record's ``final`` and ``moves`` (and ``scene`` for
``unchanged``, ``plan`` for refusals), so it judges a simulator run record and a
planner's predicted record alike. Build a predicted record with
:func:`predicted_record` (runs the validator's dry run) or
:func:`record_from_validation` (from a ``PlanResult.validation`` dict).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from langrobot.cell.interface import LOOSE
from langrobot.errors import LangrobotError
from langrobot.eval.expect import (
    Before,
    Consecutive,
    Count,
    Edge,
    Expectation,
    InSequence,
    NoRepeat,
    Nth,
    SameCube,
    Selector,
    parse_expectation,
)
from langrobot.plans.registry import Registry
from langrobot.plans.validator import validate_plan
from langrobot.runtime import PlanResult
from langrobot.world.locations import Location, Plate, Zone, parse_location
from langrobot.world.scene import SceneSpec, scene_from_dict
from langrobot.world.state import WorldState

Move = Mapping[str, Any]


@dataclass(frozen=True)
class CheckResult:
    """The checker's verdict on one record."""

    ok: bool
    failures: list[str] = field(default_factory=list)
    """One readable sentence per unmet expectation (empty when ``ok``)."""

    def __str__(self) -> str:
        return "ok" if self.ok else "; ".join(self.failures)


# --- records ------------------------------------------------------------------------


def record_from_validation(
    validation: Mapping[str, Any],
    *,
    plan: Mapping[str, Any],
    scene: SceneSpec,
    instruction: str | None = None,
) -> dict[str, Any]:
    """A predicted run record from a validator verdict dict (``ValidationResult.to_dict()``).

    Like a real run record, a refused or rejected plan moves nothing: its record has
    no moves and the scene's starting state as ``final``.
    """
    refused = "warning" in plan
    accepted = bool(validation.get("ok")) and not refused
    start = WorldState.from_scene(scene).final()
    return {
        "instruction": instruction,
        "scene": scene.to_dict(),
        "status": "predicted" if accepted else "rejected",
        "message": "; ".join(
            str(e.get("message", e)) if isinstance(e, Mapping) else str(e)
            for e in validation.get("errors", [])
        ),
        "plan": dict(plan),
        "moves": list(validation.get("predicted_moves", [])) if accepted else [],
        "final": dict(validation.get("predicted_final") or start) if accepted else start,
    }


def predicted_record(
    plan: Mapping[str, Any],
    scene: SceneSpec,
    *,
    instruction: str | None = None,
    registry: Registry | None = None,
) -> dict[str, Any]:
    """Dry-run ``plan`` on ``scene`` with the validator and return the predicted record."""
    result = validate_plan(dict(plan), WorldState.from_scene(scene), registry)
    return record_from_validation(result.to_dict(), plan=plan, scene=scene, instruction=instruction)


def record_from_plan_result(
    result: PlanResult, scene: SceneSpec, *, instruction: str | None = None
) -> dict[str, Any]:
    """A predicted run record from a planner's :class:`PlanResult`.

    Uses the planner's own validation when it has one, else dry-runs the plan.
    """
    if result.validation is None:
        rec = predicted_record(result.plan, scene, instruction=instruction)
    else:
        rec = record_from_validation(
            result.validation, plan=result.plan, scene=scene, instruction=instruction
        )
    rec["planner"] = result.planner
    rec["planning"] = result.planning
    return rec


# --- helpers ------------------------------------------------------------------------


def _describe(moves: Sequence[Move], i: int) -> str:
    m = moves[i]
    return f"move {i + 1} ({m.get('cube', '?')} {m.get('from')} -> {m.get('to')})"


def _list(colors: Sequence[Any]) -> str:
    return "[" + ", ".join(str(c.value if isinstance(c, Enum) else c) for c in colors) + "]"


def _contents(final: Mapping[str, Any], loc: Location) -> list[str] | None:
    for key, value in final.items():
        try:
            if parse_location(str(key)) == loc:
                return [str(c) for c in value]
        except LangrobotError:
            continue
    return None


def _same(loc: Location, expected: Sequence[str], actual: Sequence[str]) -> bool:
    if isinstance(loc, Plate):
        return list(expected) == list(actual)
    return Counter(expected) == Counter(actual)


def _where(loc: Location) -> str:
    return f"{loc.value} (bottom -> top)" if isinstance(loc, Plate) else loc.value


# --- state checks -------------------------------------------------------------------


def _check_final(expect: Expectation, record: Mapping[str, Any]) -> list[str]:
    final = record.get("final")
    if not isinstance(final, Mapping):
        return ["the record has no 'final' state"] if expect.final or expect.surface else []
    out = []
    for loc, colors in expect.final.items():
        actual = _contents(final, loc) or []
        wanted = [c.value for c in colors]
        if not _same(loc, wanted, actual):
            out.append(f"final {_where(loc)}: expected {_list(wanted)}, got {_list(actual)}")
    if expect.surface is not None:
        actual = [c for z in Zone for c in (_contents(final, z) or [])]
        wanted = [c.value for c in expect.surface]
        if Counter(actual) != Counter(wanted):
            out.append(
                f"final surface (all zones): expected {_list(sorted(wanted))}, "
                f"got {_list(sorted(actual))}"
            )
    if expect.unchanged:
        scene_raw = record.get("scene")
        if not isinstance(scene_raw, Mapping):
            return [*out, "unchanged: the record has no 'scene' to compare with"]
        start = WorldState.from_scene(scene_from_dict(scene_raw)).final()
        for loc in expect.unchanged:
            before = start[loc.value]
            actual = _contents(final, loc) or []
            if not _same(loc, before, actual):
                out.append(
                    f"{_where(loc)} should be unchanged: started {_list(before)}, "
                    f"ended {_list(actual)}"
                )
    return out


def _check_count(expect: Expectation, moves: Sequence[Move]) -> list[str]:
    n, lo, hi = len(moves), expect.moves_min, expect.moves_max
    if lo is not None and lo == hi and n != lo:
        return [f"expected exactly {lo} moves, got {n}"]
    if lo is not None and n < lo:
        return [f"expected at least {lo} moves, got {n}"]
    if hi is not None and n > hi:
        return [f"expected at most {hi} moves, got {n}"]
    return []


# --- order constraints --------------------------------------------------------------


def _before(c: Before, moves: Sequence[Move]) -> list[str]:
    a, b = c.first.positions(moves), c.then.positions(moves)
    missing = [str(s) for s, hits in ((c.first, a), (c.then, b)) if not hits]
    if missing:
        return [f"before: no move matches {' or '.join(missing)}"]
    if max(a) < min(b):
        return []
    return [
        f"before: {_describe(moves, max(a))} matching {c.first} should come before "
        f"{_describe(moves, min(b))} matching {c.then}"
    ]


def _hit(sel: Selector, moves: Sequence[Move], i: int) -> bool:
    """Does the move at position ``i`` match ``sel`` (``index`` counted over all moves)?"""
    return i in sel.positions(moves) if sel.index is not None else sel.matches_fields(moves[i])


def _one_to_one(selectors: Sequence[Selector], moves: Sequence[Move], slots: range) -> bool:
    """Can every selector be given its own move among ``slots`` (bipartite matching)?"""
    owner: dict[int, int] = {}

    def assign(k: int, seen: set[int]) -> bool:
        for i in slots:
            if i not in seen and _hit(selectors[k], moves, i):
                seen.add(i)
                if i not in owner or assign(owner[i], seen):
                    owner[i] = k
                    return True
        return False

    return all(assign(k, set()) for k in range(len(selectors)))


def _edge(c: Edge, moves: Sequence[Move]) -> list[str]:
    kind, n = ("last" if c.at_end else "first"), len(c.selectors)
    if len(moves) < n:
        return [f"{kind}: needs {n} moves, the record has {len(moves)}"]
    offset = len(moves) - n if c.at_end else 0
    slots = range(offset, offset + n)
    wanted = ", ".join(map(str, c.selectors))
    if c.any_order:
        if _one_to_one(c.selectors, moves, slots):
            return []
        got = ", ".join(_describe(moves, i) for i in slots)
        return [f"{kind}: the {kind} {n} moves should be {wanted} in any order; got {got}"]
    for sel, i in zip(c.selectors, slots, strict=True):
        if not _hit(sel, moves, i):
            also = f" (expected {wanted})" if n > 1 else ""
            return [f"{kind}: {_describe(moves, i)} should match {sel}{also}"]
    return []


def _sequence(c: InSequence, moves: Sequence[Move]) -> list[str]:
    hits = sorted({i for s in c.selectors for i in s.positions(moves)})
    wanted = ", ".join(map(str, c.selectors))
    if len(hits) != len(c.selectors):
        got = ", ".join(_describe(moves, i) for i in hits) or "none"
        return [f"sequence: expected {len(c.selectors)} moves matching {wanted}; got {got}"]
    for sel, i in zip(c.selectors, hits, strict=True):
        if i not in sel.positions(moves):
            return [f"sequence: {_describe(moves, i)} should match {sel} (expected {wanted})"]
    return []


def _consecutive(c: Consecutive, moves: Sequence[Move]) -> list[str]:
    hits = c.selector.positions(moves)
    if not hits:
        return [f"consecutive: no move matches {c.selector}"]
    out = []
    gaps = [i for i in range(hits[0], hits[-1] + 1) if i not in hits]
    if gaps:
        out.append(
            f"consecutive: moves matching {c.selector} should be one run; "
            f"{_describe(moves, gaps[0])} interrupts it"
        )
    if c.not_first and hits[0] == 0:
        out.append(f"consecutive: the run of {c.selector} should not start with the first move")
    if c.not_last and hits[-1] == len(moves) - 1:
        out.append(f"consecutive: the run of {c.selector} should not end with the last move")
    return out


def min_adjacent_repeats(values: Sequence[str]) -> int:
    """Fewest adjacent equal pairs any ordering of ``values`` can have."""
    if not values:
        return 0
    top = max(Counter(values).values())
    return max(0, 2 * top - len(values) - 1)


def _no_repeat(c: NoRepeat, moves: Sequence[Move]) -> list[str]:
    key = c.field.value
    values = [str(m.get(key)) for m in moves]
    pairs = [i for i in range(1, len(values)) if values[i] == values[i - 1]]
    floor = min_adjacent_repeats(values)
    if len(pairs) <= floor:
        return []
    i = pairs[0]
    return [
        f"no_repeat {key}: {_describe(moves, i - 1)} and {_describe(moves, i)} share "
        f"{key} {values[i]!r}; {len(pairs)} such pairs, but an order with {floor} exists"
    ]


def _count(c: Count, moves: Sequence[Move]) -> list[str]:
    n = len(c.selector.positions(moves))
    if c.minimum == c.maximum and n != c.minimum:
        return [f"count: expected {c.minimum} moves matching {c.selector}, got {n}"]
    if n < c.minimum:
        return [f"count: expected at least {c.minimum} moves matching {c.selector}, got {n}"]
    if c.maximum is not None and n > c.maximum:
        return [f"count: expected at most {c.maximum} moves matching {c.selector}, got {n}"]
    return []


def _same_cube(c: SameCube, moves: Sequence[Move]) -> list[str]:
    picked = []
    for sel in (c.a, c.b):
        hits = sel.positions(moves)
        if len(hits) != 1:
            return [f"same_cube: expected one move matching {sel}, got {len(hits)}"]
        picked.append(hits[0])
    i, j = picked
    if moves[i].get("cube") == moves[j].get("cube"):
        return []
    return [f"same_cube: {_describe(moves, i)} and {_describe(moves, j)} move different cubes"]


def _nth(c: Nth, moves: Sequence[Move]) -> list[str]:
    i = c.position - 1 if c.position > 0 else len(moves) + c.position
    if not 0 <= i < len(moves):
        return [f"nth {c.position}: the record has only {len(moves)} moves"]
    if _hit(c.selector, moves, i):
        return []
    return [f"nth {c.position}: {_describe(moves, i)} should match {c.selector}"]


_ORDER_CHECKS = {
    Before: _before,
    Edge: _edge,
    InSequence: _sequence,
    Consecutive: _consecutive,
    NoRepeat: _no_repeat,
    Count: _count,
    SameCube: _same_cube,
    Nth: _nth,
}


# --- the checker ---------------------------------------------------------------------


def _warning(record: Mapping[str, Any]) -> str | None:
    plan = record.get("plan")
    if isinstance(plan, Mapping) and isinstance(plan.get("warning"), str):
        return plan["warning"]
    return None


def intended_moves(moves: Sequence[Move]) -> list[Move]:
    """``moves`` with each recovered landing joined into the move it belonged to.

    A cube that came to rest loose (off its place: the release missed, the cube slid)
    and was then put where the move meant it to go, by the very next move (the rebuild
    recovery), is one transfer from where it started to where it ended: counts and
    orders are about the task's moves, not the recovery's. A loose cube that is left
    loose, or moved again only after other moves, is not joined (its moves count as
    they are, and the final state says where it is)."""
    out: list[Move] = []
    for move in moves:
        last = out[-1] if out else None
        if (
            last is not None
            and last.get("to") == LOOSE
            and move.get("from") == LOOSE
            and move.get("cube") == last.get("cube")
        ):
            out[-1] = {**last, "to": move.get("to")}
        else:
            out.append(move)
    return out


def check(expect: Expectation | Mapping[str, Any], record: Mapping[str, Any]) -> CheckResult:
    """Judge ``record`` (a run record or a predicted one) against ``expect``."""
    if not isinstance(expect, Expectation):
        expect = parse_expectation(expect)
    moves = record.get("moves")
    if moves is None:
        moves = record.get("predicted_moves", [])
    if "final" not in record and "predicted_final" in record:
        record = {**record, "final": record["predicted_final"]}
    warning = _warning(record)
    if expect.refused:
        if warning is None:
            return CheckResult(False, [f"expected a refusal, but the plan has {len(moves)} moves"])
        out = []
        if moves:
            out.append(f"a refusal moves nothing, but the record has {len(moves)} moves")
        low = warning.lower()
        if not any(k.lower() in low for k in expect.reason_contains):
            keys = " or ".join(repr(k) for k in expect.reason_contains)
            out.append(f"the refusal should mention {keys}: {warning!r}")
        return CheckResult(not out, out)
    if warning is not None:
        return CheckResult(False, [f"the instruction was refused: {warning!r}"])
    moves = intended_moves(moves)
    failures = _check_final(expect, record) + _check_count(expect, moves)
    for constraint in expect.order:
        failures += _ORDER_CHECKS[type(constraint)](constraint, moves)
    return CheckResult(not failures, failures)


__all__ = [
    "CheckResult",
    "check",
    "intended_moves",
    "min_adjacent_repeats",
    "predicted_record",
    "record_from_plan_result",
    "record_from_validation",
]
