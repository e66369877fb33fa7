"""The first readings group of the shipped grammar (issue 21, modifiers.grammar
``stacked_or_landed``): in "put a red cube on a green cube on the blue plate" the plate says
where a new stack goes (both cubes move) or where the green cube already is (only the red
one moves). Where both can be done the planner asks which is meant; where one cannot, the
other is planned; nothing is guessed."""

from __future__ import annotations

from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import QuestionKind
from langrobot.world.scene import SceneSpec, scene_from_dict

TEXT = "Put a red cube on a green cube on the blue plate."


def _scene(blue_plate: list[str]) -> SceneSpec:
    return scene_from_dict(
        {
            "seed": 1,
            "cubes": {"blue plane": blue_plate, "center": ["red", "green"], "right": ["blue"]},
        }
    )


def _moves(result) -> list[tuple[str, str, str]]:
    assert not result.refused, result.plan["warning"]
    return [(m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


def test_both_readings_possible_is_a_question_with_both():
    # the blue plate holds blue, then green: a new green-red stack there means clearing it;
    # the green cube already on top means one move
    result = RulesPlanner(_scene(["blue", "green"])).plan(TEXT)
    assert result.refused
    assert "more than one way" in result.plan["warning"]
    assert "builds a stack" in result.plan["warning"]
    assert "already on top" in result.plan["warning"]
    question = result.question
    assert question is not None and question.kind == QuestionKind.WHICH_READING
    assert sorted(len(c.effect) for c in question.choices) == [1, 4]


def test_readings_with_the_same_plan_are_not_asked_about():
    # a green cube on top already: the new stack and the landing are the same one move
    moves = _moves(RulesPlanner(_scene(["green"])).plan(TEXT))
    assert moves == [("red-1", "center", "blue plane")]


def test_a_reading_that_cannot_be_done_leaves_the_other():
    # the blue plate's top is blue: only the new stack can be meant
    moves = _moves(RulesPlanner(_scene(["blue"])).plan(TEXT))
    assert [m[0].split("-")[0] for m in moves] == ["blue", "green", "red"]
    assert moves[-2:] == [("green-1", "center", "blue plane"), ("red-1", "center", "blue plane")]


def test_the_cube_already_on_the_plate_is_landed_on():
    # "the green cube" names one cube, not a part of a new stack: one reading, one move
    moves = _moves(
        RulesPlanner(_scene(["green"])).plan(
            "Put the red cube on the green cube on the blue plate."
        )
    )
    assert moves == [("red-1", "center", "blue plane")]


def test_a_landing_the_plate_does_not_offer_is_refused():
    result = RulesPlanner(_scene(["blue"])).plan(
        "Put the red cube on the green cube on the blue plate."
    )
    assert result.refused
    assert "not a green cube" in result.plan["warning"]
