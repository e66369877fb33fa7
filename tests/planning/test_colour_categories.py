"""Colour categories (issue 21): warm, cool, primary and secondary are defined once in
lexicon.yaml, read wherever a list of colours is, and named in the refusal of a colour the
cell has no cube of."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.lexicon import COLOR_CATEGORIES, Kind, tokenize
from langrobot.world.locations import Color
from langrobot.world.scene import DEFAULT_SCENE


def _plan(text: str):
    return RulesPlanner(DEFAULT_SCENE).plan(text)


def _moves(plan: dict) -> list[tuple[str, str]]:
    """(colour searched, place put) of every move, sorted: a category names no order of
    its colours, so the cubes may go in the scene's order rather than the list's."""
    steps = plan["children"]
    picks = [s["target_color"] for s in steps if s["behaviour"] == "TargetedSearch"]
    puts = [s["target_loc"] for s in steps if s["behaviour"] == "PlaceCube"]
    return sorted(zip(picks, puts, strict=True))


def test_the_categories_are_the_lexicons():
    assert COLOR_CATEGORIES["warm"].colors == (Color.RED,)
    assert COLOR_CATEGORIES["cool"].colors == (Color.GREEN, Color.BLUE)
    assert COLOR_CATEGORIES["primary"].colors == (Color.RED, Color.BLUE)
    assert COLOR_CATEGORIES["primary"].absent == ("yellow",)
    assert COLOR_CATEGORIES["secondary"].colors == (Color.GREEN,)


def test_cool_is_a_colour_category_not_an_action():
    (tok,) = tokenize("cool")
    assert tok.kind == Kind.COLOR_CATEGORY  # before: an action the cell cannot do


@pytest.mark.parametrize(
    ("category", "colours"),
    [
        ("Move the warm cubes to the storage area.", "Move the red cubes to the storage area."),
        (
            "Move the cool-coloured cubes to the storage area.",
            "Move all the green and blue cubes to the storage area.",
        ),
        (
            "Put all primary-coloured blocks in the storage area.",
            "Put all red and blue blocks in the storage area.",
        ),
        ("Sort the secondary cubes.", "Sort the green cubes."),
        (
            "Move every cube except the cool ones to the left zone.",
            "Move every cube except the green and blue ones to the left zone.",
        ),
        ("Move one warm cube to the blue plate.", "Move one red cube to the blue plate."),
    ],
)
def test_a_category_selects_its_colours_where_a_colour_list_does(category, colours):
    got, want = _plan(category), _plan(colours)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]
    assert _moves(got.plan) == _moves(want.plan)


def test_a_colour_with_colored_after_it_is_that_colour():
    got = _plan("Move the red-colored cubes to the storage area.")
    assert not got.refused, got.plan["warning"]
    assert got.plan == _plan("Move the red cubes to the storage area.").plan


def test_a_missing_colour_of_a_category_is_said_in_the_refusal():
    result = _plan("Put the yellow cube on the red plate.")
    assert result.refused
    warning = result.plan["warning"]
    assert "yellow is a warm and primary colour, but no cube here has it" in warning
    assert "primary (red, blue; no yellow cube here)" in warning
    assert "cool (green, blue; no purple cube here)" in warning
