"""The instruction, clause and move rules of english/clauses.grammar: what their actions
do beyond the words (refusals, words given back, the trail that fits the clause)."""

from __future__ import annotations

import pytest

from langrobot.errors import PlanningError
from langrobot.planning.english.frames import MoveClause, OrderWord, PlaceKind, SortClause
from langrobot.planning.english.parse import GrammarError, parse_clauses
from langrobot.planning.understand import parse_clauses_of, read_tokens


def refusal(text: str) -> str:
    with pytest.raises(PlanningError) as exc:
        parse_clauses_of(text)
    return str(exc.value)


def test_a_refusal_names_the_words_after_the_clause_opening_words():
    # "then" opens the clause; the words that fit no rule start after it
    assert "from 'the red plate blue' on" in refusal("then the red plate blue")


def test_a_look_ahead_is_not_where_the_parse_got_stuck():
    # "first" looks at the next word for a verb; that look is no word reached
    message = refusal("First to move one red cube to the red plane.")
    assert "from 'first to move one red cube' on" in message
    assert "got as far as" not in message


def test_a_clause_without_a_separator_is_refused():
    message = refusal("Put the red cube on the red plane put the blue cube on the blue plane.")
    assert "from 'put the blue cube on the' on" in message


@pytest.mark.parametrize(
    ("text", "message", "token", "furthest"),
    [
        (
            "Put the red cube on the red plane put the blue cube on the blue plane.",
            "a new clause starts without a separator",
            "put",
            None,
        ),
        ("then the red plate blue", "no rule of the grammar fits", "the", "blue"),
    ],
)
def test_the_grammar_errors_name_the_clause_and_the_furthest_word(text, message, token, furthest):
    with pytest.raises(GrammarError) as exc:
        parse_clauses(read_tokens(text)[0])
    err = exc.value
    assert (str(err), err.generic) == (message, True)
    assert err.token is not None and err.token.text == token
    assert (err.furthest.text if err.furthest else None) == furthest


def test_an_announced_count_of_steps_must_match():
    message = refusal("two steps: move the red cube to the red plane")
    assert "announces 2 step(s) but gives 1" in message


def test_a_last_item_without_a_destination_is_given_back():
    clauses = parse_clauses_of(
        "Move the red cube to the red plane and the blue cube to the blue plane, blue first."
    )
    move, part = clauses
    assert isinstance(move, MoveClause) and len(move.items) == 2
    assert isinstance(part, SortClause) and part.elliptic and part.first


def test_order_words_take_the_destination_of_items_that_have_none():
    (clause,) = parse_clauses_of(
        "Unstack the storage stack in order blue, green, red to the table."
    )
    assert isinstance(clause, MoveClause) and clause.order == OrderWord.COLORS
    assert all(it.dest is not None for it in clause.items)


def test_a_destination_after_order_words_of_directed_items_ends_the_clause():
    message = refusal("Move the red cube to the red plane in that order to the blue plane.")
    assert "from 'to the blue plane .' on" in message


def test_a_trailing_exception_fits_one_item_only():
    (clause,) = parse_clauses_of("Move the cubes to the storage plate except the blue ones.")
    assert isinstance(clause, MoveClause) and clause.items[0].cubes.exclude
    message = refusal(
        "Move the red cube and the blue cube to the storage plate except the green ones."
    )
    assert "from 'except the green ones .' on" in message


@pytest.mark.parametrize(
    ("text", "verb", "pick_only"),
    [
        ("Pick up and place the red cube on the red plane.", "move", False),
        ("Take away the top cube of the storage stack.", "unstack", True),
        ("Pick up the red cube.", "pick", True),
    ],
)
def test_the_move_verbs(text, verb, pick_only):
    (clause,) = parse_clauses_of(text)
    assert isinstance(clause, MoveClause)
    assert (clause.verb, clause.pick_only) == (verb, pick_only)


def test_a_wish_needs_a_place():
    (clause,) = parse_clauses_of("I would like the green cubes on the storage area.")
    assert isinstance(clause, MoveClause) and clause.verb == "put"
    assert clause.items[0].dest is not None and clause.items[0].dest.kind == PlaceKind.PLATE
    assert "could not understand" in refusal("I would like the green cubes.")
