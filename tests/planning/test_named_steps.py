"""The named steps the program builder's move and expansion rules and the compiler's
``begin`` are made of (issue 18), each run on its own."""

from __future__ import annotations

import pytest

from langrobot.errors import PlanningError
from langrobot.planning.building.expand import (
    by_color_order,
    from_each_stack,
    one_of_each_color,
    split_by_parenthesis,
)
from langrobot.planning.building.moves import _onto_item_before, _under_item_before
from langrobot.planning.compiling.begin import begin_unstack
from langrobot.planning.compiling.steps import StepRefusal, Unit
from langrobot.planning.english.frames import (
    Cubes,
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    Transfer,
)
from langrobot.planning.program import Target, UnstackStep
from langrobot.world.locations import Color, Plate, Zone

STORAGE = Place(PlaceKind.PLATE, plate=Plate.STORAGE)


def clause(*items: Transfer, order_colors: tuple[Color, ...] = ()) -> MoveClause:
    order = OrderWord.COLORS if order_colors else None
    return MoveClause("move", list(items), order=order, order_colors=order_colors)


def test_a_parenthesis_splits_an_item_into_one_item_per_source():
    center, right = Place(PlaceKind.ZONE, zone=Zone.CENTER), Place(PlaceKind.ZONE, zone=Zone.RIGHT)
    it = Transfer(Cubes("two red cubes", count=2, split=((1, center), (1, right))), dest=STORAGE)
    parts = split_by_parenthesis(it)
    assert [(p.cubes.count, p.source, p.cubes.text) for p in parts] == [
        (1, center, "1 of two red cubes"),
        (1, right, "1 of two red cubes"),
    ]


def test_from_each_stack_follows_a_colour_order_that_names_each_stack_once():
    each = Place(PlaceKind.EACH)
    it = Transfer(Cubes("one cube", count=1), source=each, dest=STORAGE)
    order = (Color.BLUE, Color.RED, Color.GREEN)
    got = from_each_stack(clause(it, order_colors=order), it)
    assert [p.source.plate for p in got] == [Plate.BLUE, Plate.RED, Plate.GREEN]
    with pytest.raises(PlanningError, match="must name each of the stacks"):
        from_each_stack(clause(it, order_colors=(Color.BLUE, Color.RED)), it)


def test_one_of_each_colour_gives_one_item_per_colour():
    it = Transfer(Cubes("one cube of each colour", per_color=True), dest=STORAGE)
    got = one_of_each_color(clause(it), it)
    assert [(p.cubes.colors, p.cubes.count, p.cubes.per_color) for p in got] == [
        ((c,), 1, False) for c in Color
    ]


def test_a_colour_order_must_name_each_colour_of_the_cubes_once():
    it = Transfer(Cubes("the cubes"), dest=STORAGE)
    order = (Color.GREEN, Color.BLUE, Color.RED)
    assert [p.cubes.colors for p in by_color_order(clause(it, order_colors=order), it)] == [
        (Color.GREEN,),
        (Color.BLUE,),
        (Color.RED,),
    ]
    with pytest.raises(PlanningError, match="does not name each colour"):
        by_color_order(clause(it, order_colors=order[:2]), it)


def test_on_top_of_it_lands_on_the_cube_before_when_that_went_to_a_zone():
    before = Transfer(Cubes("the red cube", colors=(Color.RED,)), dest=Place(PlaceKind.RANDOM))
    it = Transfer(Cubes("the green one"), dest=Place(PlaceKind.REF))
    placed, onto = _onto_item_before(it, before)
    assert onto and placed.dest == Place(PlaceKind.ON_CUBE, color=Color.RED)
    plain = Transfer(Cubes("the green one"), dest=STORAGE)
    assert _onto_item_before(plain, before) == (plain, False)
    wrong = Transfer(Cubes("it"), dest=Place(PlaceKind.REF, color=Color.BLUE))
    with pytest.raises(PlanningError, match="the cube before is not blue"):
        _onto_item_before(wrong, before)


def test_the_one_under_it_is_taken_from_the_plate_the_item_before_came_from():
    before = Transfer(
        Cubes("the top cube", top=True), source=Place(PlaceKind.PLATE, plate=Plate.RED)
    )
    it = Transfer(Cubes("the blue cube"), source=Place(PlaceKind.UNDER), dest=STORAGE)
    assert _under_item_before(it, before).source == before.source
    from_zone = Transfer(Cubes("a cube"), source=Place(PlaceKind.ZONE, zone=Zone.LEFT))
    assert _under_item_before(it, from_zone) is it


def test_an_unstack_takes_one_colour_for_all_removals_or_one_per_removal():
    step = UnstackStep((Plate.RED, Plate.BLUE), 1, Target.RANDOM, (Color.GREEN,))
    run = begin_unstack(Unit(step, "1", ()), step)
    assert run.sequence == (Plate.RED, Plate.BLUE)
    assert run.expected == (Color.GREEN, Color.GREEN)
    bad = UnstackStep(
        (Plate.RED, Plate.BLUE, Plate.GREEN), 1, Target.RANDOM, (Color.RED, Color.BLUE)
    )
    with pytest.raises(StepRefusal, match="colors lists 2 colours for 3 removals"):
        begin_unstack(Unit(bad, "1", ()), bad)
