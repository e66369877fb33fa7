"""Misspelt words: what must be read as the word it is close to, and what must not."""

from __future__ import annotations

import pytest

from langrobot.cli.common import format_record
from langrobot.cli.main import main
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.typos import candidates, correction_for, guarded, vocabulary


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
    assert correction_for(typed) == read_as


@pytest.mark.parametrize(
    ("typed", "why"),
    [
        ("bleu", "a colour is never guessed"),
        ("gren", "a colour is never guessed (and green/grey are both near)"),
        ("redd", "a colour is never guessed"),
        ("lefft", "a place is never guessed"),
        ("cneter", "a place is never guessed"),
        ("storag", "a place is never guessed"),
        ("tow", "too short to correct (three letters)"),
        ("tree", "near 'three' and 'free': a number is never guessed"),
        ("fiev", "a number is never guessed"),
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


def test_corrections_never_produce_a_colour_number_or_place():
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


def test_a_guarded_word_is_refused_with_the_suggestion():
    warning = RulesPlanner().plan("Put the bleu cube on the red plate.", None).plan["warning"]
    assert "'bleu'" in warning and "did you mean 'blue'?" in warning
    warning = RulesPlanner().plan("Move tree cubes to storage.", None).plan["warning"]
    assert "'three'" in warning and "'free'" in warning


def test_candidates_are_nearest_first():
    assert candidates("cubse") == ["cube", "cubes"]


def test_the_command_line_reports_the_correction(capsys):
    code = main(["plan", "Pick up the grene cube and plcae it on the red plane"])
    out = capsys.readouterr().out
    assert code == 3  # 'grene' is a colour word: refused, with the suggestion
    assert "did you mean 'green'" in out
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
