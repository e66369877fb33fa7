"""A suite task's ``answers``: the choices to take when the planner asks (docs/suites.md)."""

from __future__ import annotations

import pytest

from langrobot.eval.expect import SuiteError
from langrobot.eval.suite import suite_from_data

TASK = {"id": "a1", "text": "stack all the blocks", "expect": {"moves": 6}}


def test_answers_are_kept_in_order_numbers_and_texts():
    suite = suite_from_data([{**TASK, "answers": [2, " to the  red plane "]}], "s")
    assert suite.tasks[0].answers == (2, "to the red plane")
    assert suite_from_data([TASK], "s").tasks[0].answers == ()


@pytest.mark.parametrize(
    ("answers", "words"),
    [
        ([], "a list of 1 to 5 answers"),
        (3, "a list of 1 to 5 answers"),
        ([1, 2, 3, 4, 5, 6], "a list of 1 to 5 answers"),
        ([0], "choice numbers start at 1"),
        ([True], "is not a choice"),
        ([1.5], "is not a choice"),
        (["  "], "an empty answer"),
    ],
)
def test_malformed_answers_are_refused_naming_the_task(answers, words):
    with pytest.raises(SuiteError) as err:
        suite_from_data([{**TASK, "answers": answers}], "s")
    assert "(a1) answers" in str(err.value) and words in str(err.value)
