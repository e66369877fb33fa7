"""Wordings the offline planner reads by meaning: each checked on the plan's predicted moves."""

from __future__ import annotations

from langrobot.planning.rules import RulesPlanner
from langrobot.runtime import PlanResult


def plan(text: str) -> PlanResult:
    return RulesPlanner().plan(text, None)


def moved(result: PlanResult) -> list[tuple[str, str, str]]:
    assert not result.refused, result.plan
    assert result.validation is not None
    return [(m["color"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


def test_a_plural_colour_noun_is_every_cube_of_that_colour():
    got = moved(plan("Stack the blues on the blue plate."))
    assert sorted(got) == [("blue", "center", "blue plane"), ("blue", "right", "blue plane")]
    got = moved(plan("Move the reds to storage."))
    assert [c for c, _, _ in got] == ["red", "red"]


def test_one_at_a_time_and_in_any_order():
    assert len(moved(plan("Move the red cubes to the storage area one at a time."))) == 2
    got = moved(plan("Move one red cube and one blue cube to the storage area in any order."))
    assert sorted(c for c, _, _ in got) == ["blue", "red"]
    refused = plan("Move one red cube to storage, then one blue cube to storage, in any order.")
    assert refused.refused


def test_but_not_is_an_exception():
    got = moved(plan("Sort all cubes but not the blue ones."))
    assert {c for c, _, _ in got} == {"red", "green"}


def test_when_both_options_exist_is_the_same_order_as_whenever():
    a = plan(
        "Sort all cubes by color. Use center cubes before right cubes when both options exist."
    )
    b = plan(
        "Sort all cubes by color. Use center cubes before right cubes whenever both options exist."
    )
    assert a.program is not None and b.program is not None
    assert a.program["constraints"] == b.program["constraints"]


def test_at_least_n_cubes_from_a_zone_before_each_final_placement():
    text = (
        "Sort cubes to matching planes while taking at least two cubes from the right zone "
        "before finishing the final placement on each color plane."
    )
    result = plan(text)
    got = moved(result)
    right = [k for k, (_, src, _) in enumerate(got) if src == "right"]
    for plate in ("red plane", "green plane", "blue plane"):
        last = max(k for k, (_, _, dst) in enumerate(got) if dst == plate)
        assert len([k for k in right if k < last]) >= 2, (plate, got)


def test_a_colon_elaboration_with_ordinals_orders_the_sort():
    got = moved(plan("Sort all cubes by color: first the blues, then the reds, then the greens."))
    colors = [c for c, _, _ in got]
    assert colors == ["blue", "blue", "red", "red", "green", "green"]
    got = moved(plan("Sort all cubes by colour. First the greens, then the reds."))
    assert [c for c, _, _ in got][:4] == ["green", "green", "red", "red"]


def test_sorting_one_by_one_is_sorting():
    assert plan("Sort the cubes one by one.").program == plan("Sort the cubes.").program | {
        "text": "Sort the cubes one by one."
    }


def test_clearing_a_zone_with_destinations_per_colour_and_everything_else():
    got = moved(
        plan(
            "Clear the center zone: the reds to the red plate, the green cube to the green plate "
            "and everything else to the storage area."
        )
    )
    assert sorted(got) == [
        ("blue", "center", "storage area"),
        ("green", "center", "green plane"),
        ("red", "center", "red plane"),
        ("red", "center", "red plane"),
    ]
    got = moved(
        plan(
            "Clear the right zone: the green cube to the green plate and everything else to storage."
        )
    )
    assert got == [("green", "right", "green plane"), ("blue", "right", "storage area")]


def test_clearing_is_complete_or_refused():
    """ "clear" means the place ends empty: items that leave cubes behind are refused."""
    result = plan("Clear the center: red to the red plate.")
    assert result.refused and "center ends with 0" in result.plan["warning"]


def test_n_stacks_of_m():
    result = plan("Build two stacks of two: greens on the red plate and blues on the blue plate.")
    assert not result.refused, result.plan
    fin = result.validation["predicted_final"]
    assert fin["red plane"] == ["green", "green"] and fin["blue plane"] == ["blue", "blue"]
    assert plan("Build two stacks of two: greens on the red plate.").refused  # one described
    assert plan(
        "Build two stacks of three: greens on the red plate and blues on the blue plate."
    ).refused


def test_gather_and_collect_are_moves():
    got = moved(plan("Gather all the red cubes on the storage plate."))
    assert got and all(c == "red" and dst == "storage area" for c, _, dst in got) and len(got) == 2


def test_polite_requests():
    sort = plan("Sort the cubes by colour.").program["steps"]
    for text in (
        "Will you sort the cubes by colour for me?",
        "Please sort the cubes by colour, thank you.",
        "Hey robot, can you sort the cubes by colour?",
    ):
        got = plan(text)
        assert not got.refused and got.program["steps"] == sort, text
    got = moved(
        plan("Would you mind putting the green cube from the right zone on the green plate?")
    )
    assert got == [("green", "right", "green plane")]


def test_stack_orders_with_plural_colours_and_articles():
    result = plan(
        "Build a stack on the blue plate with the reds at the bottom and the blues on top."
    )
    assert not result.refused, result.plan
    assert result.validation["predicted_final"]["blue plane"] == ["red", "red", "blue", "blue"]
    result = plan("Build a stack of blues on the red plate.")
    assert result.validation["predicted_final"]["red plane"] == ["blue", "blue"]
    result = plan(
        "Make a tower on the red plate with a green block at the bottom and a blue block on top."
    )
    assert result.validation["predicted_final"]["red plane"] == ["green", "blue"]


def test_ordinals_second_and_third():
    got = moved(plan("Sort the cubes: first the blues, second the greens, third the reds."))
    assert [c for c, _, _ in got] == ["blue", "blue", "green", "green", "red", "red"]


def test_clearing_with_a_gerund_and_onto_one_plate():
    got = moved(
        plan(
            "Empty the right zone, putting the green cube on the green plate and the blue one in storage."
        )
    )
    assert sorted(got) == [("blue", "right", "storage area"), ("green", "right", "green plane")]
    got = moved(plan("Clear the center zone onto the storage area."))
    assert len(got) == 4 and all(dst == "storage area" for _, _, dst in got)
    got = moved(
        plan(
            "Clear the right zone: the blue cube onto the blue plate and the others onto the storage stack."
        )
    )
    assert sorted(got) == [("blue", "right", "blue plane"), ("green", "right", "storage area")]


def test_stacks_of_any_cubes():
    result = plan("Build two stacks of two cubes: one on the red plate and one on the blue plate.")
    fin = result.validation["predicted_final"]
    assert len(fin["red plane"]) == 2 and len(fin["blue plane"]) == 2
    result = plan("Build one stack of four on the storage area.")
    assert len(result.validation["predicted_final"]["storage area"]) == 4
    assert plan("Build two stacks of two cubes on the red plate.").refused  # one place named
