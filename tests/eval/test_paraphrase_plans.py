"""Hand-written plans for paraphrase tasks on their own scenes: a correct plan meets
the expectation, a near miss does not."""

from __future__ import annotations

import pytest
from eval_helpers import move_plan

from langrobot.eval.checker import check, predicted_record
from langrobot.eval.suite import load_suite

SUITE = load_suite("paraphrases")

GOOD: dict[str, list[tuple[str, str, str]]] = {
    "P01": [
        ("red", "left", "red plane"),
        ("blue", "left", "blue plane"),
        ("green", "top", "green plane"),
        ("green", "top", "green plane"),
        ("blue", "bottom", "blue plane"),
    ],
    "P03": [("blue", "bottom", "blue plane"), ("blue", "left", "blue plane")],
    "P05": [
        ("blue", "any", "green plane"),
        ("red", "any", "green plane"),
        ("green", "any", "green plane"),
    ],
    "P08": [("blue", "bottom", "storage area"), ("blue", "storage", "blue plane")],
    "P10": [("red", "storage", "red plane"), ("blue", "storage", "blue plane")],
    "P12": [("red", "storage", "green plane")],
    "P13": [("red", "storage", "red plane"), ("blue", "storage", "blue plane")],
    "P15": [
        ("red", "center", "red plane"),
        ("green", "left", "green plane"),
        ("blue", "center", "blue plane"),
    ],
    "P16": [("red", "storage", "random"), ("blue", "storage", "random")],
    "P17": [
        ("blue", "stack", "blue plane"),
        ("green", "stack", "green plane"),
        ("red", "bottom", "red plane"),
        ("red", "bottom", "red plane"),
    ],
    "P19": [("blue", "stack", "random")],
    "P21": [("red", "bottom", "blue cube")],
    "P22": [
        ("red", "bottom", "storage area"),
        ("red", "bottom", "storage area"),
        ("red", "storage", "red plane"),
        ("red", "storage", "red plane"),
    ],
    "P27": [
        ("red", "center", "red plane"),
        ("green", "left", "green plane"),
        ("red", "center", "red plane"),
        ("blue", "left", "blue plane"),
        ("red", "center", "red plane"),
        ("green", "top", "green plane"),
        ("blue", "left", "blue plane"),
    ],
    "P28": [("green", "top", "green plane"), ("green", "left", "green plane")],
    "P32": [("blue", "top", "storage area"), ("blue", "storage", "blue plane")],
    "P33": [("blue", "top", "red plane"), ("blue", "stack", "green plane")],
    "P34": [
        ("green", "stack", "storage area"),
        ("red", "stack", "red plane"),
        ("green", "stack", "green plane"),
        ("green", "storage", "green plane"),
        ("blue", "center", "blue plane"),
        ("red", "center", "red plane"),
    ],
    "P36": [("blue", "center", "blue plane")],
    "P37": [("green", "stack", "storage area"), ("red", "stack", "red plane")],
    "P42": [
        ("red", "center", "red plane"),
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("green", "right", "green plane"),
        ("red", "stack", "random"),
    ],
    "P45": [
        ("red", "center", "storage area"),
        ("red", "center", "storage area"),
        ("green", "any", "green plane"),
        ("green", "any", "green plane"),
        ("blue", "any", "blue plane"),
        ("blue", "any", "blue plane"),
    ],
}
DEFAULT_SORT = [
    ("green", "right", "green plane"),
    ("blue", "right", "blue plane"),
    ("red", "center", "red plane"),
    ("red", "center", "red plane"),
    ("green", "center", "green plane"),
    ("blue", "center", "blue plane"),
]
GOOD.update(
    {
        "P02": [("red", "left", "red plane")],
        "P04": [("green", "top", "storage area"), ("green", "top", "storage area")],
        "P06": [GOOD["P01"][i] for i in (0, 1, 4, 2, 3)],
        "P07": [("blue", "left", "blue plane"), ("blue", "bottom", "blue plane")],
        "P09": [GOOD["P01"][i] for i in (2, 3, 0, 1, 4)],
        "P11": [
            ("red", "storage", "red plane"),
            ("blue", "storage", "blue plane"),
            ("green", "left", "green plane"),
            ("red", "center", "red plane"),
            ("blue", "center", "blue plane"),
        ],
        "P14": [("green", "left", "storage area")],
        "P18": GOOD["P17"] + [("green", "right", "green plane")],
        "P20": [("green", "right", "red plane")],
        "P23": [
            ("blue", "left", "blue plane"),
            ("blue", "left", "blue plane"),
            ("green", "left", "green plane"),
            ("green", "top", "green plane"),
            ("red", "center", "red plane"),
            ("red", "center", "red plane"),
            ("red", "center", "red plane"),
        ],
        "P24": [("red", "center", "red plane")] * 3,
        "P25": [
            ("green", "any", "storage area"),
            ("blue", "any", "storage area"),
            ("red", "any", "storage area"),
        ],
        "P26": [
            ("green", "left", "green plane"),
            ("blue", "left", "blue plane"),
            ("blue", "left", "blue plane"),
        ],
        "P29": [
            ("red", "center", "red plane"),
            ("red", "center", "storage area"),
            ("red", "center", "red plane"),
        ],
        "P30": [
            ("red", "any", "green plane"),
            ("green", "any", "green plane"),
            ("red", "any", "blue plane"),
            ("blue", "any", "blue plane"),
        ],
        "P31": [("blue", "any", "blue plane")],
        "P35": [("red", "center", "green plane")],
        "P38": DEFAULT_SORT,
        "P39": [
            ("red", "any", "blue plane"),
            ("green", "any", "blue plane"),
            ("blue", "any", "blue plane"),
        ],
        "P40": [
            ("blue", "any", "storage area"),
            ("blue", "any", "storage area"),
            ("blue", "storage", "blue plane"),
            ("blue", "storage", "blue plane"),
        ],
        "P41": [DEFAULT_SORT[i] for i in (0, 2, 3, 4)],
        "P43": [("green", "right", "red plane"), ("green", "center", "red plane")],
        "P44": [
            ("blue", "center", "blue plane"),
            ("blue", "right", "blue plane"),
            ("red", "center", "red plane"),
            ("red", "center", "red plane"),
            ("green", "center", "green plane"),
            ("green", "right", "green plane"),
        ],
    }
)


BAD: dict[str, tuple[list[tuple[str, str, str]], str]] = {
    "P03": ([("blue", "left", "blue plane"), ("blue", "bottom", "blue plane")], "first:"),
    "P05": (
        [
            ("blue", "any", "green plane"),
            ("green", "any", "green plane"),
            ("red", "any", "green plane"),
        ],
        "final green plane",
    ),
    "P15": (
        [
            ("red", "storage", "red plane"),
            ("red", "center", "red plane"),
            ("green", "left", "green plane"),
            ("blue", "center", "blue plane"),
        ],
        "should be unchanged",
    ),
    "P27": (
        [
            ("red", "center", "red plane"),
            ("red", "center", "red plane"),
            ("red", "center", "red plane"),
            ("green", "left", "green plane"),
            ("blue", "left", "blue plane"),
            ("blue", "left", "blue plane"),
            ("green", "top", "green plane"),
        ],
        "no_repeat",
    ),
    "P28": ([("green", "left", "green plane"), ("green", "top", "green plane")], "first:"),
    "P09": (GOOD["P01"], "first:"),
    "P44": (DEFAULT_SORT, "before:"),
    "P35": ([("red", "center", "red plane")], "final green plane"),
    # the tidy-up done with a detour: one move more than needed
    "P34": (
        [
            ("blue", "center", "random"),
            *GOOD["P34"][:4],
            ("blue", "any", "blue plane"),
            GOOD["P34"][5],
        ],
        "exactly 6 moves",
    ),
}


@pytest.mark.parametrize("task_id", sorted(GOOD))
def test_a_correct_plan_meets_the_expectation(task_id):
    task = SUITE.task(task_id)
    rec = predicted_record(move_plan(*GOOD[task_id]), task.scene, instruction=task.text)
    assert rec["status"] == "predicted", rec["message"]
    result = check(task.expect, rec)
    assert result.ok, result.failures


@pytest.mark.parametrize("task_id", sorted(BAD))
def test_a_wrong_plan_fails_the_expectation(task_id):
    moves, words = BAD[task_id]
    task = SUITE.task(task_id)
    rec = predicted_record(move_plan(*moves), task.scene)
    assert rec["status"] == "predicted", rec["message"]
    result = check(task.expect, rec)
    assert any(words in f for f in result.failures), result.failures
