"""Modifiers wherever they stand (issue 21): an order modifier written before the clause it
orders is read as that clause's order, the same as after it; one that cannot attach to the
clause after it is refused, never dropped."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner


def _plan(text: str):
    return RulesPlanner().plan(text)


@pytest.mark.parametrize(
    ("fronted", "trailing"),
    [
        ("In any order, sort the cubes.", "Sort the cubes in any order."),
        (
            "In any order, move the red cubes to the storage area.",
            "Move the red cubes to the storage area in any order.",
        ),
        (
            "In reverse order, move the red cube from the center and the blue cube from the "
            "right to the storage area.",
            "Move the red cube from the center and the blue cube from the right to the "
            "storage area in reverse order.",
        ),
        (
            "Move the blue cube from the right zone to storage, then in any order, move the "
            "red cubes to the storage area.",
            "Move the blue cube from the right zone to storage, then move the red cubes to "
            "the storage area in any order.",
        ),
    ],
)
def test_an_order_before_its_clause_is_the_order_after_it(fronted, trailing):
    got, want = _plan(fronted), _plan(trailing)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]  # before: refused at the fronted words
    assert got.plan == want.plan
    assert got.program["steps"] == want.program["steps"]


@pytest.mark.parametrize(
    "text",
    [
        # a sort has no reverse order to take; a stack's order is its colours
        "In reverse order, sort the cubes.",
        "In any order, build a stack of red, green and blue on the red plate.",
    ],
)
def test_an_order_that_attaches_to_nothing_is_refused(text):
    assert _plan(text).refused


@pytest.mark.parametrize(
    ("with_", "comma"),
    [
        ("Sort the cubes with the blue ones first.", "Sort the cubes, the blue ones first."),
        ("Sort the cubes, with the blue ones first.", "Sort the cubes, the blue ones first."),
        ("Sort the cubes with the red ones last.", "Sort the cubes, the red ones last."),
        (
            "Sort the cubes with the cubes in the right zone first.",
            "Sort the cubes, the cubes in the right zone first.",
        ),
    ],
)
def test_with_x_first_is_the_part_x_first(with_, comma):
    got, want = _plan(with_), _plan(comma)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]  # before: refused at "with"
    assert got.plan == want.plan


def test_with_x_first_before_the_clause_orders_the_clause_after_it():
    # fronted, the part orders the one clause after it (modifiers.grammar); it was refused
    # while nothing attached a modifier forwards (test_fronted_modifiers.py)
    got, want = (
        _plan("With the blue ones first, sort the cubes."),
        _plan("Sort the cubes, the blue ones first."),
    )
    assert not got.refused, got.plan["warning"]
    assert got.plan == want.plan


def test_with_x_first_with_no_clause_to_order_is_refused():
    assert _plan("With the blue ones first.").refused
