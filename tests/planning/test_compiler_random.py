"""Seeded random programs on random scenes: the compiler never crashes, and what it returns holds.

For every program: the result is deterministic; a refusal has a reason and moves nothing;
an accepted plan validates, each transfer's search selects its cube, the constraints
hold on the transfers, and a program ending in "sort all" leaves every cube on its plate.
"""

from __future__ import annotations

import random
from typing import Any

import pytest

from langrobot.planning.compiling.compiler import compile_program
from langrobot.planning.compiling.constraints import ConstraintChecker
from langrobot.planning.program import ProgramError, SortStep, Source, Target, TaskProgram
from langrobot.plans.validator import validate_plan
from langrobot.world.effects import apply_step
from langrobot.world.locations import plate_for
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

COLORS = ["red", "green", "blue"]
PLATES = ["red plane", "green plane", "blue plane", "storage area"]
LOCATIONS = ["left", "right", "top", "bottom", "center", *PLATES]


def random_scene(rng: random.Random) -> WorldState:
    cubes = {
        loc: [rng.choice(COLORS) for _ in range(rng.randint(1, 3))]
        for loc in rng.sample(LOCATIONS, rng.randint(1, 4))
    }
    return WorldState.from_scene(scene_from_dict({"seed": rng.randint(0, 9), "cubes": cubes}))


def random_moves(rng: random.Random, with_pick: bool = True) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if rng.random() < 0.5:
        out["colors"] = rng.sample(COLORS, rng.randint(1, 2))
    if rng.random() < 0.3:
        out["from"] = [rng.choice([s.value for s in Source])]
    if rng.random() < 0.3:
        out["to"] = rng.sample(LOCATIONS, rng.randint(1, 2))
    if with_pick:
        pick = rng.choice(["all", "all", "first", "last", "nth"])
        if pick != "all":
            out["pick"] = pick
        if pick == "nth":
            out["n"] = rng.randint(1, 3)
    return out


def random_step(rng: random.Random, labels: list[str], in_group: bool = False) -> dict[str, Any]:
    ops = (
        ["sort", "move", "stack", "unstack"]
        + (["return"] if labels else [])
        + ([] if in_group else ["group"])
    )
    op = rng.choice(ops)
    if op == "sort":
        step: dict[str, Any] = {"op": "sort"}
        if rng.random() < 0.4:
            step["cubes"] = {"colors": rng.sample(COLORS, rng.randint(1, 2))}
    elif op == "move":
        cubes: dict[str, Any] = {}
        if rng.random() < 0.6:
            cubes["colors"] = [rng.choice(COLORS)]
        if rng.random() < 0.4:
            cubes["from"] = [rng.choice([s.value for s in Source])]
        if labels and rng.random() < 0.3:
            cubes["ref"] = rng.choice(labels)
        step = {
            "op": "move",
            "count": rng.choice([1, 1, 2, "all"]),
            "cubes": cubes,
            "to": rng.choice([t.value for t in Target]),
        }
    elif op == "stack":
        step = {
            "op": "stack",
            "at": rng.choice(PLATES),
            "order": [rng.choice(COLORS) for _ in range(rng.randint(1, 3))],
        }
        if rng.random() < 0.3:
            step["on_top"] = True
    elif op == "unstack":
        step = {
            "op": "unstack",
            "from": rng.sample(PLATES, rng.randint(1, 2)),
            "to": rng.choice(["random", "matching", *PLATES]),
        }
    elif op == "return":
        step = {
            "op": "return",
            "ref": rng.choice(labels),
            "to": rng.choice(["matching", "origin", "random"]),
        }
    else:
        step = {
            "op": "group",
            "steps": [random_step(rng, [], True) for _ in range(rng.randint(2, 3))],
            "ordered": rng.random() < 0.3,
        }
    if not in_group and rng.random() < 0.4:
        step["bind"] = f"l{len(labels)}"
        labels.append(step["bind"])
    return step


def random_program(rng: random.Random) -> dict[str, Any]:
    labels: list[str] = []
    steps = [random_step(rng, labels) for _ in range(rng.randint(1, 4))]
    constraints: list[dict[str, Any]] = []
    for _ in range(rng.choice([0, 0, 1, 2])):
        kind = rng.choice(["order", "starts_with", "contiguous", "alternate"])
        if kind == "order":
            constraints.append({"kind": "order", "groups": [random_moves(rng) for _ in range(2)]})
        elif kind == "starts_with":
            constraints.append(
                {
                    "kind": "starts_with",
                    "moves": [random_moves(rng) for _ in range(rng.randint(1, 2))],
                    "ordered": rng.random() < 0.5,
                }
            )
        elif kind == "contiguous":
            constraints.append(
                {
                    "kind": "contiguous",
                    "moves": random_moves(rng, False),
                    "position": rng.choice(["any", "start", "middle", "end"]),
                }
            )
        else:
            constraints.append({"kind": "alternate", "strict": rng.random() < 0.3})
    return {"steps": steps, "constraints": constraints}


@pytest.mark.parametrize("seed", range(6))
def test_random_programs_compile_to_sound_plans_or_refuse(seed):
    rng = random.Random(seed)
    accepted = 0
    for _ in range(25):
        state = random_scene(rng)
        try:
            program = TaskProgram.from_dict(random_program(rng))
        except ProgramError:
            continue
        before = state.to_dict()
        result = compile_program(program, state, max_nodes=400)
        assert state.to_dict() == before
        again = compile_program(program, state, max_nodes=400)
        assert again.plan == result.plan
        if not result.ok:
            assert result.reason and result.plan == {
                "warning": "instruction unclear or invalid: " + result.reason
            }
            assert result.transfers == []
            continue
        accepted += 1
        assert validate_plan(result.plan, state).ok
        sim = state.copy()
        steps = result.plan["children"]
        apply_step(sim, steps[0])
        for k, t in enumerate(result.transfers):
            assert apply_step(sim, steps[1 + 3 * k]) == t.cube
            apply_step(sim, steps[2 + 3 * k])
            apply_step(sim, steps[3 + 3 * k])
            assert sim.location_of(t.cube) == t.destination
        assert sim.final() == result.predicted.final()
        if program.steps[-1] == SortStep():
            final = result.predicted
            assert all(final.location_of(c) == plate_for(final.color_of(c)) for c in final.cubes)
        plain = tuple(c for c in program.constraints if not _uses_refs(c))
        assert ConstraintChecker(plain, alternate_repeats=99).final(result.transfers, {}) is None
    assert accepted >= 2  # the generator makes some feasible programs


def _uses_refs(constraint) -> bool:
    sets = getattr(constraint, "groups", None) or getattr(constraint, "moves", ())
    sets = sets if isinstance(sets, tuple) else (sets,)
    return any(m.ref is not None for m in sets)
