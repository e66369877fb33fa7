"""The build frame of english/build.grammar (issue 11): what it reads, and what it
refuses."""

from __future__ import annotations

import importlib.util

import pytest

from langrobot.errors import PlanningError
from langrobot.planning.english.frames import BuildClause, MoveClause, PlaceKind
from langrobot.planning.english.grammar import english_grammar
from langrobot.planning.understand import parse_clauses_of
from langrobot.world.locations import Color, Plate, Zone

R, G, B = Color.RED, Color.GREEN, Color.BLUE


def stack(text: str) -> tuple[Plate | None, tuple[Color, ...], tuple[Color, ...]]:
    (clause,) = parse_clauses_of(text)
    assert isinstance(clause, BuildClause) and len(clause.stacks) == 1, clause
    spec = clause.stacks[0]
    return spec.place.plate, spec.colors, spec.plural


def test_the_build_rules_are_data():
    rules = english_grammar().rules
    for name in ("build_clause", "on_top_clause", "stack_body", "stack_positions"):
        assert name in rules
    # no Python rule of the build frame is left
    assert importlib.util.find_spec("langrobot.planning.grammar_build") is None


@pytest.mark.parametrize(
    ("text", "colors"),
    [
        ("build a stack on the blue plate in order red, green, blue", (R, G, B)),
        ("build a stack on the blue plate in this order from top to bottom: red, green", (G, R)),
        ("build a stack on the blue plate in order red, green, top first", (G, R)),
        ("build a tower on the blue plate from the top down: green, blue, red", (R, B, G)),
        ("build a stack on the blue plate: from the top, red, green, blue", (B, G, R)),
        ("build a stack on the blue plate, red on the bottom, then green, then blue", (R, G, B)),
        ("build a stack on the blue plate with green on top and red at the bottom", (R, G)),
        (
            "build a stack on the blue plate with green on the bottom and two reds above it",
            (G, R, R),
        ),
        ("stack green on top of red on blue on the storage plate", (B, R, G)),
        ("put the red cubes on the green plane with a blue cube on top", (R, B)),
    ],
)
def test_stack_orders_bottom_to_top(text, colors):
    assert stack(text)[1] == colors


def test_every_cube_of_a_colour_written_as_a_plural():
    assert stack("build a stack of the red and green cubes on the blue plate")[2] == (R, G)
    assert stack("build a stack on the red plate with the blues at the bottom and a green on top")[
        2
    ] == (B,)
    # "two reds" are two cubes, not every red one
    assert (
        stack("build a stack on the red plate with green on the bottom and two reds above it")[2]
        == ()
    )
    assert stack("on the red plate, stack the blues with a green at the bottom") == (
        Plate.RED,
        (G, B),
        (B,),
    )


def test_a_position_list_ends_before_an_item_that_does_not_fit():
    # a second bottom is not part of the list: the clause cannot account for it
    with pytest.raises(PlanningError):
        parse_clauses_of(
            "build a stack on the red plate with red at the bottom, green at the bottom"
        )
    # "then X" before any bottom is not a position
    with pytest.raises(PlanningError):
        parse_clauses_of("build a stack on the red plate with green on top, then red")


def test_stacks_of_any_colour_and_what_each_holds():
    (clause,) = parse_clauses_of("build one stack of four on the storage area from the right zone")
    assert isinstance(clause, MoveClause) and clause.items[0].cubes.count == 4
    assert clause.items[0].cubes.source is not None
    assert clause.items[0].cubes.source.zone == Zone.RIGHT
    (clause,) = parse_clauses_of(
        "build three stacks of two cubes: one per plate except the storage area"
    )
    assert [it.dest.plate for it in clause.items] == [Plate.RED, Plate.GREEN, Plate.BLUE]  # type: ignore[union-attr]
    (clause,) = parse_clauses_of(
        "build three stacks of two cubes, one on each colour plate, each with red at the bottom "
        "and blue on top"
    )
    assert isinstance(clause, BuildClause) and [s.colors for s in clause.stacks] == [(R, B)] * 3


def test_a_stack_alone_may_say_where_its_cubes_come_from():
    (clause,) = parse_clauses_of(
        "build a stack on the red plate with red then green, using the cubes in the right zone"
    )
    assert isinstance(clause, BuildClause)
    source = clause.stacks[0].source
    assert source is not None and source.kind == PlaceKind.ZONE


@pytest.mark.parametrize(
    "text",
    [
        "build two stacks: one on the red plane in order red, green",
        "build two mixed stacks on the red plane in order red, green",
        "build two stacks of two cubes: one on the red plate",
        "put the reds on top of a red on the blue plate",
        "build a stack of the red cube on the green plate",
        # a list of cubes each stack holds may not stop at a separator
        "build three stacks of two cubes, one on each colour plate, each with one red cube "
        "and one blue cube, then sort the rest",
    ],
)
def test_refused(text):
    with pytest.raises(PlanningError):
        parse_clauses_of(text)
