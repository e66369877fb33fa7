"""The clause frames of english/frames.grammar (issue 11): what they read, and what they
refuse."""

from __future__ import annotations

import pytest

from langrobot.errors import PlanningError
from langrobot.planning.english.frames import (
    Composite,
    CompositeClause,
    HeldClause,
    MoveClause,
    NoteClause,
    SortClause,
)
from langrobot.planning.understand import parse_clauses_of
from langrobot.world.locations import Color, Plate


def test_composites_held_cube_and_unstacking_order():
    (swap,) = parse_clauses_of("swap the top cubes of the red plate and the storage area")
    assert swap == CompositeClause(Composite.SWAP_TOPS, (Plate.RED, Plate.STORAGE))
    (move,) = parse_clauses_of("move the storage stack to the red plate, upside down")
    assert move == CompositeClause(Composite.MOVE_STACK_REVERSED, (Plate.STORAGE, Plate.RED))
    (held,) = parse_clauses_of("put the held cube back where it came from")
    assert isinstance(held, HeldClause) and held.dest is not None
    (unstack,) = parse_clauses_of("perform unstacking order: blue stack, then green stack")
    assert isinstance(unstack, MoveClause) and len(unstack.items) == 2


def test_sort_modifiers_gapping_and_parts():
    (sort,) = parse_clauses_of("sort the cubes except the blue ones in the order: red, green")
    assert isinstance(sort, SortClause)
    assert sort.cubes.exclude == (Color.BLUE,) and sort.plate_order == (Color.RED, Color.GREEN)
    gapped = parse_clauses_of(
        "sort the green cubes onto the green plane, and the blue cubes onto the blue plane"
    )
    assert [c.dest.plate for c in gapped] == [Plate.GREEN, Plate.BLUE]  # type: ignore[union-attr]
    sort, part, note = parse_clauses_of(
        "sort all cubes, the blue ones first, the cubes in storage included"
    )
    assert isinstance(part, SortClause) and part.first and part.elliptic
    assert isinstance(note, NoteClause)


def test_plates_in_order_and_ranks_that_contradict_it():
    clauses = parse_clauses_of(
        "complete the blue plane first, then the green plane, and finally the red plane"
    )
    assert [c.cubes.colors for c in clauses] == [(Color.BLUE,), (Color.GREEN,), (Color.RED,)]  # type: ignore[union-attr]
    with pytest.raises(PlanningError, match="contradicts the order"):
        parse_clauses_of("complete the blue plane second, then the green plane")


@pytest.mark.parametrize(
    "text",
    [
        # a modifier that contradicts the cubes named before it: the whole sort is refused
        "sort the cubes in the left zone except the blue ones",
        "sort the red cubes in the left zone from the storage area",
        "sort the red cubes except the red ones",
        # verb gapping only after a sort that says where its cubes go
        "sort the green cubes, and the blue cubes onto the blue plane",
        # an object after the modifiers only where the verb named none
        "sort the red cubes by colour the green cubes",
        # the first cube of a stack has no "remaining cubes"
        "initialize the red stack with the remaining cubes",
        "build two color stacks",
    ],
)
def test_refused(text):
    with pytest.raises(PlanningError):
        parse_clauses_of(text)


@pytest.mark.parametrize(
    "text, quoted",
    [
        ("sort the cubes in the left zone except the blue ones", "'except the blue ones'"),
        ("sort the red cubes in the left zone from the storage area", "'from the storage area'"),
        ("sort the red cubes by colour the green cubes", "'the green cubes'"),
        ("sort the green cubes, and the blue cubes onto the blue plane", "'the blue cubes onto"),
        ("process the cubes in the left zone from the right zone", "'from the right zone'"),
        # after gaps, the colon is left to the clause that follows
        (
            "sort the green cubes onto the green plane, and the blue cubes onto the blue "
            "plane: first the green plane, then the blue plane",
            "': first the green plane",
        ),
        # an order given twice (a modifier and the colon) is no sort at all
        (
            "sort all cubes by color in the order blue, red, green: first the red plane, "
            "then the green plane",
            "'sort all cubes by color in'",
        ),
    ],
)
def test_a_sort_ends_before_words_that_contradict_it(text, quoted):
    """The words a sort cannot take are given back: the refusal quotes them."""
    with pytest.raises(PlanningError, match=f"from {quoted}"):
        parse_clauses_of(text)
