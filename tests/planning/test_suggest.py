"""Helpful refusals: the words not accounted for are named, and a close supported wording suggested."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.suggest import close_wording, wordings


def test_every_listed_wording_is_accepted():
    planner = RulesPlanner()
    refused = [w for w in wordings() if planner.plan(w, None).refused]
    assert not refused, refused


@pytest.mark.parametrize(
    ("text", "named", "suggested"),
    [
        (
            "Sort all cubes by color, but alternate destination planes as far as possible.",
            "as far as possible",
            "alternate destination planes as much as possible",
        ),
        (
            "Sort all cubes by color and handle all right-zone cubes consecutively in the middle "
            "of the sequence but not at the end.",
            "not at the end",
            "of the sequence, not at the end",
        ),
    ],
)
def test_a_refusal_names_the_words_and_suggests_a_close_wording(text, named, suggested):
    warning = RulesPlanner().plan(text, None).plan["warning"]
    assert named in warning
    assert "a close wording it understands: '" in warning and suggested in warning, warning


def test_nothing_is_suggested_when_no_wording_is_close():
    assert close_wording("zig zag across the whole table twice") is None
    warning = RulesPlanner().plan("Sort all cubes by colour twice over", None).plan["warning"]
    assert "close wording" not in warning


def test_the_fragment_itself_is_not_suggested():
    assert close_wording("whenever both options exist") is None
