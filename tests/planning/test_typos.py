"""Misspelt words: what must be read as the word it is close to, and what must not."""

from __future__ import annotations

import pytest

from langrobot.cli.common import format_record
from langrobot.cli.main import main
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.typos import candidates, correction_for, guarded, meanings, vocabulary


@pytest.mark.parametrize(
    ("typed", "read_as"),
    [
        ("cubse", "cubes"),  # a transposition
        ("cubez", "cube"),
        ("sotr", "sort"),
        ("sortt", "sort"),  # not "sorts": the same letters win among one word's forms
        ("moev", "move"),
        ("plcae", "place"),
        ("stakc", "stack"),
        ("blocsk", "blocks"),
        ("palte", "plate"),
        ("buld", "build"),
        ("pleas", "please"),
        ("ontp", "onto"),
    ],
)
def test_a_small_misspelling_of_one_word_is_read_as_it(typed: str, read_as: str):
    """The nearest meaning; "cubez" and "sortt" also have a second form one edit away
    ("cubes", "sorts"), which the sentence may fit instead."""
    assert meanings(typed)[0] == read_as
    if typed not in ("cubez", "sortt"):
        assert correction_for(typed) == read_as


@pytest.mark.parametrize(
    ("typed", "why"),
    [
        ("bleu", "a colour is read only when the sentence fits it"),
        ("gren", "green and grey are both near: the sentence decides"),
        ("redd", "a colour is read only when the sentence fits it"),
        ("lefft", "a place is read only when the sentence fits it"),
        ("cneter", "a place is read only when the sentence fits it"),
        ("storag", "a place is read only when the sentence fits it"),
        ("tow", "two, to, top, too ...: the sentence decides"),
        ("tree", "near 'three' and 'free': the sentence decides"),
        ("fiev", "a number is read only when the sentence fits it"),
        ("srot", "near 'sort' and 'spot': two words"),
        ("yelow", "near 'yellow' and 'below': two words"),
        ("zigzag", "no word is near"),
        ("teh", "too short to correct"),
    ],
)
def test_what_must_not_be_corrected(typed: str, why: str):
    assert correction_for(typed) is None, why


def test_known_words_are_never_changed():
    """Only unknown words are candidates: every vocabulary word reads as itself."""
    planner = RulesPlanner()
    for text in ("put the yellow cube on the red plane", "rotate the blue cube"):
        result = planner.plan(text, None)
        assert result.refused and "corrections" not in result.planning


def test_the_word_alone_never_gives_a_colour_number_or_place():
    for word in vocabulary():
        for typo in {word[1:] + word[0], word[:-1], word + word[-1]}:
            fixed = correction_for(typo) if typo not in vocabulary() else None
            assert fixed is None or fixed not in guarded(), (typo, fixed)


def test_the_correction_is_in_the_plan_result_and_the_plan_is_the_same():
    planner = RulesPlanner()
    typed = planner.plan("Sotr all cubse by colour.", None)
    clean = planner.plan("Sort all cubes by colour.", None)
    assert typed.planning["corrections"] == [
        {"word": "sotr", "read_as": "sort"},
        {"word": "cubse", "read_as": "cubes"},
    ]
    assert typed.plan == clean.plan
    assert "corrections" not in clean.planning


def test_a_refusal_after_a_correction_says_what_was_read():
    result = RulesPlanner().plan("Sotr all cubes by colour onto the blue plane.", None)
    assert result.refused
    assert "read 'sotr' as 'sort'" in result.plan["warning"]
    assert result.planning["corrections"] == [{"word": "sotr", "read_as": "sort"}]


@pytest.mark.parametrize(
    ("typed", "clean", "read"),
    [
        (
            "Put the bleu cube from the right zone on the red plate.",
            "Put the blue cube from the right zone on the red plate.",
            [("bleu", "blue")],
        ),
        # "grey" is near too, but no cube is grey: only "green" fits the sentence
        (
            "Put the gren cube from the right zone on the blue plate.",
            "Put the green cube from the right zone on the blue plate.",
            [("gren", "green")],
        ),
        ("Sort the cubes by colur.", "Sort the cubes by colour.", [("colur", "colour")]),
        (
            "Move the red cubes from the cneter to the lfet zone.",
            "Move the red cubes from the center to the left zone.",
            [("cneter", "center"), ("lfet", "left")],
        ),
        # "sors": "sort" and "sorts" are one edit away; only "sort" fits
        ("Sors the cubes by colour.", "Sort the cubes by colour.", [("sors", "sort")]),
        ("Sort teh cubes by colour.", "Sort the cubes by colour.", [("teh", "the")]),
    ],
)
def test_a_word_is_read_as_the_one_meaning_that_fits_the_sentence(typed, clean, read):
    planner = RulesPlanner()
    got, want = planner.plan(typed, None), planner.plan(clean, None)
    assert not got.refused, got.plan["warning"]
    assert got.plan == want.plan
    assert got.planning["corrections"] == [{"word": w, "read_as": r} for w, r in read]


def test_readings_that_differ_in_meaning_are_asked_about():
    result = RulesPlanner().plan("Move tow cubes to the storage area.", None)
    assert result.refused  # "two cubes" or "the top cubes"? / "to cubes"
    warning = result.plan["warning"]
    assert "say which" in warning and "read 'tow' as 'two'" in warning


def test_readings_with_one_meaning_are_not_asked_about():
    """'colur' is 'colour' or 'color': one meaning, so it is read, not asked."""
    result = RulesPlanner().plan("Sort the cubes by colur.", None)
    assert not result.refused
    assert "corrections" in result.planning


@pytest.mark.parametrize(
    ("typed", "wrong"),
    [
        ("Sort the colored cubes.", "did you mean 'coloured'"),
        ("Don't touch the coloured plates and sort the cubes.", "did you mean 'coloured'"),
    ],
)
def test_a_reading_that_does_not_fit_is_not_made(typed, wrong):
    """Before: 'colored' got "did you mean 'coloured'" (its own spelling). ('want', once read
    as 'went', is now a request word: test_request_words.py; 'warm', once read as 'arm', is
    a colour category: test_colour_categories.py.)"""
    result = RulesPlanner().plan(typed, None)
    assert result.refused
    assert "corrections" not in result.planning
    assert wrong not in result.plan["warning"].split("did you mean")[0]
    assert "did you mean 'coloured'" not in result.plan["warning"]
    assert "the cell has no 'arm'" not in result.plan["warning"]


def test_candidates_are_nearest_first():
    assert candidates("cubse") == ["cube", "cubes"]


def test_the_command_line_reports_the_correction(capsys):
    code = main(["plan", "Pick up the grene cube and plcae it on the red plane"])
    out = capsys.readouterr().out
    assert code == 3  # only 'green' fits, but the scene has two green cubes: which one?
    assert "read 'grene' as 'green'" in out and "ambiguous" in out
    code = main(["plan", "Pick up green cube and plcae it on red plane"])
    out = capsys.readouterr().out
    assert code == 0
    assert "read 'plcae' as 'place'" in out


def test_the_run_record_text_shows_the_correction():
    record = {
        "status": "succeeded",
        "message": "placed 1 cube",
        "planning": {"corrections": [{"word": "cubse", "read_as": "cubes"}]},
    }
    assert "read 'cubse' as 'cubes'" in format_record(record)
