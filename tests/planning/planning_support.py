"""What the planning tests of English wordings share: named starting scenes, the state a
scene starts in, and an instruction planned on it and checked through the validator (a
module of its own: conftest.py is not importable reliably)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from langrobot.planning.rules import RulesPlanner
from langrobot.plans.validator import validate_plan
from langrobot.runtime import PlanResult
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState

BURIED: dict[str, Any] = {
    # a red cube under a blue one, a three-cube storage stack, cubes in two zones
    "seed": 11,
    "cubes": {
        "red plane": ["blue", "red"],
        "storage area": ["green", "red", "blue"],
        "center": ["green"],
        "left": ["red"],
    },
}
OCCUPIED: dict[str, Any] = {
    # every colour plate occupied, one by a foreign cube
    "seed": 12,
    "cubes": {
        "red plane": ["green"],
        "green plane": ["red", "blue"],
        "blue plane": ["blue"],
        "right": ["red", "green"],
    },
}
TALL: dict[str, Any] = {
    # stacks of four and two, a cube alone in a zone
    "seed": 13,
    "cubes": {
        "storage area": ["red", "blue", "green", "red"],
        "green plane": ["blue", "green"],
        "top": ["blue"],
    },
}


def state_of(scene: str, scenes: Mapping[str, dict[str, Any]]) -> WorldState:
    """The state scene ``scene`` of ``scenes`` starts in (``"default"``: the thesis's)."""
    if scene == "default":
        return WorldState.from_scene(DEFAULT_SCENE)
    return WorldState.from_scene(scene_from_dict(scenes[scene]))


def plan_on(
    text: str, scene: str, scenes: Mapping[str, dict[str, Any]]
) -> tuple[WorldState, PlanResult]:
    """``text`` planned by the offline planner on scene ``scene``, with its start."""
    start = state_of(scene, scenes)
    return start, RulesPlanner().plan(text, start.to_dict())


def predicted_end(result: PlanResult, start: WorldState) -> WorldState:
    """The validator's end state of ``result``'s plan from ``start`` (which must be a plan
    the validator accepts)."""
    assert not result.refused, result.plan.get("warning")
    verdict = validate_plan(result.plan, start)
    assert verdict.ok and verdict.predicted is not None, verdict.errors
    return verdict.predicted
