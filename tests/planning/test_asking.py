"""Asking instead of refusing: the offline planner's refusals carry a question whose
choices were planned and validated (docs/asking.md)."""

from __future__ import annotations

from langrobot.bus.messages import result_from_json, result_to_json
from langrobot.planning.rules import RulesPlanner
from langrobot.plans.validator import validate_plan
from langrobot.runtime import InstructionPlanner, ProgramPlanner, QuestionKind
from langrobot.world.scene import DEFAULT_SCENE, scene_from_dict
from langrobot.world.state import WorldState

README = "pick up the green cube and place it on the red plane"
TWO_REDS = {"center": ["red", "green"], "right": ["red", "blue"]}


def _moves(result):
    return [(m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


def test_the_ambiguous_cube_is_asked_with_each_cube_by_where_it_is():
    planner = RulesPlanner()
    result = planner.plan(README)
    assert result.refused and "is ambiguous" in result.plan["warning"]  # still a refusal
    q = result.question
    assert q is not None and q.kind is QuestionKind.WHICH_READING
    assert [c.label for c in q.choices] == [
        "green-1, in the center zone",
        "green-2, in the right zone",
    ]
    assert q.choices[0].effect == ("move green-1 from the center zone to the red plane",)
    assert q.choices[1].effect == ("move green-2 from the right zone to the red plane",)
    picked = planner.plan(q.choices[1].instruction)
    assert not picked.refused and _moves(picked) == [("green-2", "right", "red plane")]


def test_a_missing_destination_is_asked_with_the_places_that_validate():
    planner = RulesPlanner()
    result = planner.plan("stack all the blocks")
    assert result.refused and "does not say where" in result.plan["warning"]
    q = result.question
    assert q is not None and q.kind is QuestionKind.MISSING
    labels = [c.label for c in q.choices]
    assert labels[:4] == [
        "to the red plane",
        "to the green plane",
        "to the blue plane",
        "to the storage area",
    ]
    assert "to the center zone" in labels
    state = WorldState.from_scene(DEFAULT_SCENE)
    for choice in q.choices:  # every choice plans and validates, as offered
        picked = planner.plan(choice.instruction)
        assert not picked.refused, choice
        assert validate_plan(picked.plan, state, planner.registry).ok
        assert tuple(f"move {m['cube']}" for m in picked.validation["predicted_moves"]) == tuple(
            e.split(" from ")[0] for e in choice.effect
        )


def test_readings_with_different_plans_become_a_question_of_programs():
    planner = RulesPlanner(scene_from_dict({"cubes": TWO_REDS}))
    text = "Move one red cube and one blue cube from the right zone to the storage area."
    result = planner.plan(text)
    assert result.refused and "more than one way" in result.plan["warning"]
    q = result.question
    assert q is not None and q.kind is QuestionKind.WHICH_READING
    assert [c.instruction for c in q.choices] == [None, None]
    assert q.choices[0].effect[0] == "move red-2 from the right zone to the storage area"
    assert q.choices[1].effect[0] == "move red-1 from the center zone to the storage area"
    picked = planner.plan_program(q.choices[1].program)
    assert not picked.refused
    assert _moves(picked) == [
        ("red-1", "center", "storage area"),
        ("blue-1", "right", "storage area"),
    ]


def test_a_choice_that_moves_nothing_is_not_offered():
    """One green cube is already on the red plane: taking it from there moves nothing, so
    the only choice is the center's."""
    planner = RulesPlanner(
        scene_from_dict({"cubes": {"red plane": ["green"], "center": ["green"]}})
    )
    q = planner.plan(README).question
    assert q is not None
    assert [c.label for c in q.choices] == ["green-2, in the center zone"]


def test_a_choice_that_does_not_plan_is_not_offered():
    """Every cube is in the center: 'to the center zone' is refused by the compiler (no
    cube there can be singled out), so it is not offered; the eight others are."""
    six = {"center": ["red", "green", "blue", "red", "green", "blue"]}
    planner = RulesPlanner(scene_from_dict({"cubes": six}))
    assert planner.plan("stack all the blocks to the center zone").refused
    q = planner.plan("stack all the blocks").question
    assert q is not None
    labels = [c.label for c in q.choices]
    assert len(labels) == 8 and "to the center zone" not in labels


def test_no_choice_no_question():
    result = RulesPlanner().plan("move five red cubes to the red plane")
    assert result.refused and result.question is None
    assert "question" not in result.planning


def test_the_question_crosses_the_bus_and_a_plain_plan_has_none():
    result = RulesPlanner().plan(README)
    back = result_from_json(result_to_json(result))
    assert back.question == result.question
    assert back.plan == result.plan  # the refusal plan is unchanged: {"warning": ...}
    assert set(back.plan) == {"warning"}
    assert RulesPlanner().plan("sort all cubes by colour").question is None


def test_the_offline_planner_plans_programs_and_a_bare_planner_does_not() -> None:
    class OnlyInstructions:
        def plan(self, instruction, scene_map, history=None):  # pragma: no cover - never called
            raise AssertionError

    bare: InstructionPlanner = OnlyInstructions()
    assert isinstance(RulesPlanner(None), ProgramPlanner)
    assert not isinstance(bare, ProgramPlanner)
