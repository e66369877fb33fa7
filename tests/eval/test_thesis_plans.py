"""Hand-written thesis plans, dry-run by the validator and judged by the checker.

A correct plan for a task must pass its expectation, and a plan with one of the
thesis's failure modes (wrong stack order, wrong phase order, extra or missing
moves) must fail it. This holds the thesis suite's expectations against the world
model until the rules planner exists.
"""

from __future__ import annotations

import pytest
from eval_helpers import move_plan

from langrobot.eval.checker import check, predicted_record
from langrobot.eval.suite import load_suite
from langrobot.plans.validator import validate_plan

THESIS = load_suite("thesis")

SORT_CENTER_FIRST = [
    ("red", "center", "red plane"),
    ("red", "center", "red plane"),
    ("green", "center", "green plane"),
    ("blue", "center", "blue plane"),
    ("green", "right", "green plane"),
    ("blue", "right", "blue plane"),
]
SORT_BLUE_GREEN_RED = [
    ("blue", "center", "blue plane"),
    ("blue", "right", "blue plane"),
    ("green", "center", "green plane"),
    ("green", "right", "green plane"),
    ("red", "center", "red plane"),
    ("red", "center", "red plane"),
]
ALTERNATING = [
    ("red", "center", "red plane"),
    ("green", "center", "green plane"),
    ("blue", "center", "blue plane"),
    ("red", "center", "red plane"),
    ("green", "right", "green plane"),
    ("blue", "right", "blue plane"),
]

GOOD: dict[str, list[tuple[str, str, str]]] = {
    "T01": SORT_CENTER_FIRST,
    "T32": SORT_BLUE_GREEN_RED,
    "T34": SORT_CENTER_FIRST,
    "T37": SORT_BLUE_GREEN_RED,
    "T51": ALTERNATING,
    "T52": [
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("green", "right", "green plane"),
        ("blue", "right", "blue plane"),
        ("blue", "center", "blue plane"),
        ("red", "center", "red plane"),
    ],
    "T53": [
        ("green", "right", "green plane"),
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("blue", "center", "blue plane"),
        ("red", "center", "red plane"),
        ("blue", "right", "blue plane"),
    ],
    "T56": [
        ("red", "center", "red plane"),
        ("green", "right", "green plane"),
        ("blue", "right", "blue plane"),
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("blue", "center", "blue plane"),
    ],
    "T57": [
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("red", "center", "red plane"),
        ("green", "right", "green plane"),
        ("blue", "center", "blue plane"),
        ("blue", "right", "blue plane"),
    ],
    "T58": ALTERNATING,
    "T02": SORT_CENTER_FIRST
    + [("red", "stack", "random"), ("green", "stack", "random"), ("blue", "stack", "random")],
    "T08": SORT_CENTER_FIRST + [("green", "stack", "random"), ("green", "any", "green plane")],
    "T15": SORT_CENTER_FIRST + [("green", "stack", "red plane"), ("blue", "stack", "red plane")],
    "T20": SORT_CENTER_FIRST
    + [("blue", "stack", "storage area"), ("blue", "storage", "red plane")],
    "T29": SORT_CENTER_FIRST
    + [
        ("blue", "stack", "storage area"),
        ("red", "stack", "storage area"),
        ("red", "storage", "red plane"),
        ("blue", "storage", "blue plane"),
    ],
    "T65": SORT_CENTER_FIRST + [("blue", "stack", "red plane"), ("green", "stack", "red plane")],
    "T68": SORT_CENTER_FIRST
    + [("green", "stack", "random"), ("red", "stack", "random"), ("green", "any", "green plane")],
    "T04": [
        ("red", "any", "red plane"),
        ("green", "any", "red plane"),
        ("blue", "any", "red plane"),
    ],
    "T05": [
        ("red", "any", "red plane"),
        ("green", "any", "red plane"),
        ("blue", "any", "red plane"),
        ("red", "any", "blue plane"),
        ("green", "any", "blue plane"),
        ("blue", "any", "blue plane"),
    ],
    "T40": [
        ("green", "right", "green plane"),
        ("blue", "right", "green plane"),
        ("red", "center", "storage area"),
        ("blue", "center", "storage area"),
        ("green", "center", "storage area"),
    ],
    "T10": [
        ("blue", "any", "storage area"),
        ("red", "any", "storage area"),
        ("green", "any", "storage area"),
        ("green", "storage", "green plane"),
        ("red", "storage", "red plane"),
        ("blue", "storage", "blue plane"),
    ],
    "T24": [
        ("red", "any", "storage area"),
        ("green", "any", "storage area"),
        ("blue", "any", "storage area"),
        ("blue", "storage", "random"),
        ("green", "storage", "random"),
        ("red", "storage", "random"),
    ],
    "T28": [
        ("blue", "center", "storage area"),
        ("green", "right", "storage area"),
        ("red", "center", "storage area"),
        ("red", "storage", "red plane"),
        ("green", "storage", "green plane"),
        ("blue", "storage", "blue plane"),
    ],
    "T79": [
        ("blue", "center", "storage area"),
        ("red", "center", "storage area"),
        ("red", "storage", "red plane"),
        ("blue", "storage", "blue plane"),
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("green", "right", "green plane"),
        ("blue", "right", "blue plane"),
    ],
    "T85": [
        ("green", "center", "storage area"),
        ("blue", "center", "storage area"),
        ("blue", "storage", "blue plane"),
        ("green", "storage", "green plane"),
        ("red", "center", "red plane"),
        ("red", "center", "red plane"),
    ],
}


CENTER_SORT = SORT_CENTER_FIRST[:4]
MORE_GOOD: dict[str, list[tuple[str, str, str]]] = {
    "T03": SORT_CENTER_FIRST + [("red", "stack", "green plane")],
    "T09": SORT_CENTER_FIRST + [("blue", "stack", "random"), ("red", "stack", "random")],
    "T14": SORT_CENTER_FIRST
    + [("blue", "stack", "random"), ("green", "stack", "random"), ("red", "stack", "random")],
    "T18": [
        ("green", "right", "storage area"),
        ("blue", "right", "storage area"),
        ("blue", "storage", "blue plane"),
        ("green", "storage", "green plane"),
        *CENTER_SORT,
    ],
    "T19": [
        ("green", "any", "storage area"),
        ("blue", "any", "storage area"),
        ("blue", "storage", "blue plane"),
        ("green", "storage", "green plane"),
    ],
    "T21": [
        ("green", "center", "storage area"),
        ("red", "center", "storage area"),
        ("red", "storage", "red plane"),
        ("green", "storage", "green plane"),
        ("red", "center", "red plane"),
        ("blue", "center", "blue plane"),
        ("green", "right", "green plane"),
        ("blue", "right", "blue plane"),
    ],
    "T23": SORT_CENTER_FIRST
    + [
        ("blue", "stack", "storage area"),
        ("green", "stack", "storage area"),
        ("red", "stack", "storage area"),
    ],
    "T27": [
        ("blue", "any", "storage area"),
        ("green", "any", "storage area"),
        ("red", "any", "storage area"),
        ("red", "storage", "red plane"),
    ],
    "T47": [
        ("blue", "center", "storage area"),
        ("blue", "right", "storage area"),
        ("blue", "storage", "blue plane"),
        ("blue", "storage", "blue plane"),
        ("red", "center", "red plane"),
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("green", "right", "green plane"),
    ],
    "T48": [
        ("red", "center", "storage area"),
        ("green", "center", "storage area"),
        ("green", "storage", "green plane"),
        ("red", "storage", "red plane"),
        ("red", "center", "red plane"),
        ("blue", "center", "blue plane"),
        ("green", "right", "green plane"),
        ("blue", "right", "blue plane"),
    ],
    "T59": SORT_CENTER_FIRST + [("blue", "stack", "random"), ("green", "stack", "random")],
    "T63": SORT_CENTER_FIRST + [("red", "stack", "random"), ("blue", "stack", "random")],
    "T64": SORT_CENTER_FIRST
    + [
        ("red", "stack", "storage area"),
        ("blue", "stack", "storage area"),
        ("blue", "storage", "blue plane"),
        ("red", "storage", "red plane"),
    ],
    "T66": SORT_CENTER_FIRST + [("red", "stack", "random"), ("red", "any", "red plane")],
    "T72": [
        ("red", "any", "red plane"),
        ("blue", "any", "red plane"),
        ("green", "any", "red plane"),
        ("green", "any", "storage area"),
        ("blue", "any", "storage area"),
    ],
    "T76": [
        ("blue", "any", "blue plane"),
        ("red", "any", "blue plane"),
        ("green", "any", "green plane"),
        ("blue", "any", "green plane"),
    ],
    "T78": [
        ("blue", "any", "storage area"),
        ("green", "any", "storage area"),
        ("red", "any", "storage area"),
        ("red", "any", "blue plane"),
        ("blue", "any", "blue plane"),
    ],
    "T83": [
        ("blue", "any", "storage area"),
        ("blue", "storage", "blue plane"),
        ("green", "any", "storage area"),
        ("green", "storage", "green plane"),
        ("red", "center", "red plane"),
        ("red", "center", "red plane"),
        ("green", "any", "green plane"),
        ("blue", "any", "blue plane"),
    ],
}
# lists joined by "and" or commas do not order their items
MORE_GOOD["T12"] = ALTERNATING
MORE_GOOD["T54"] = GOOD["T53"]
MORE_GOOD["T68"] = SORT_CENTER_FIRST + [
    ("red", "stack", "random"),
    ("green", "stack", "random"),
    ("green", "any", "green plane"),
]
GOOD.update(MORE_GOOD)


def stack(target: str, *colors: str) -> list[tuple[str, str, str]]:
    """Build a stack on ``target`` from surface cubes, bottom first."""
    return [(c, "any", target) for c in colors]


def via_storage(first: tuple[str, str], second: tuple[str, str]) -> list[tuple[str, str, str]]:
    """Stage two ``(colour, zone)`` cubes in storage, then unload them onto their plates."""
    return [
        (first[0], first[1], "storage area"),
        (second[0], second[1], "storage area"),
        (second[0], "storage", f"{second[0]} plane"),
        (first[0], "storage", f"{first[0]} plane"),
    ]


def sort_rest(*colors: str) -> list[tuple[str, str, str]]:
    return [(c, "any", f"{c} plane") for c in colors]


RIGHT_FIRST = [
    ("green", "right", "green plane"),
    ("blue", "right", "blue plane"),
    *SORT_CENTER_FIRST[:4],
]
GOOD.update(
    {
        "T06": RIGHT_FIRST,
        "T07": sort_rest("red", "red", "green", "green", "blue", "blue"),
        "T11": SORT_CENTER_FIRST,
        "T13": GOOD["T02"],
        "T16": SORT_CENTER_FIRST + [("red", "stack", "storage area")],
        "T17": stack("storage area", "red", "blue", "green"),
        "T22": stack("green plane", "green", "red", "blue"),
        "T25": GOOD["T18"],
        "T26": SORT_CENTER_FIRST
        + [("green", "stack", "storage area"), ("green", "storage", "green plane")],
        "T30": via_storage(("green", "any"), ("blue", "any"))
        + sort_rest("red", "red", "green", "blue"),
        "T31": RIGHT_FIRST,
        "T33": ALTERNATING,
        "T35": sort_rest("red", "red", "green", "green", "blue", "blue"),
        "T36": RIGHT_FIRST,
        "T38": stack("blue plane", "blue", "red", "green"),
        "T39": stack("storage area", "green", "red", "blue"),
        "T41": stack("blue plane", "red", "green", "blue"),
        "T42": stack("storage area", "blue", "green"),
        "T43": stack("red plane", "green", "blue", "red"),
        "T44": via_storage(("red", "center"), ("blue", "right"))
        + sort_rest("red", "green", "green", "blue"),
        "T45": via_storage(("green", "center"), ("blue", "center"))
        + sort_rest("red", "red", "green", "blue"),
        "T46": via_storage(("red", "any"), ("green", "any"))
        + sort_rest("red", "green", "blue", "blue"),
        "T49": SORT_CENTER_FIRST,
        "T50": SORT_BLUE_GREEN_RED,
        "T55": SORT_CENTER_FIRST,
        "T61": SORT_CENTER_FIRST
        + [("red", "stack", "random"), ("green", "stack", "random"), ("blue", "stack", "random")],
        "T62": SORT_CENTER_FIRST
        + [("green", "stack", "storage area"), ("green", "storage", "green plane")],
        "T67": SORT_CENTER_FIRST
        + [
            ("green", "stack", "storage area"),
            ("blue", "stack", "storage area"),
            ("blue", "storage", "blue plane"),
            ("green", "storage", "green plane"),
        ],
        "T69": stack("red plane", "blue", "green", "red"),
        "T70": stack("storage area", "red", "green", "blue"),
        "T71": stack("blue plane", "green", "red", "blue"),
        "T73": stack("storage area", "blue", "red"),
        "T74": stack("green plane", "blue", "green", "red"),
        "T75": stack("storage area", "green", "blue", "red"),
        "T77": stack("red plane", "red", "green", "blue"),
        "T80": via_storage(("green", "center"), ("blue", "right"))
        + sort_rest("red", "red", "green", "blue"),
        "T81": GOOD["T18"],
        "T82": [
            ("red", "center", "storage area"),
            ("green", "center", "storage area"),
            ("blue", "center", "storage area"),
            ("blue", "storage", "blue plane"),
            ("green", "storage", "green plane"),
            ("red", "storage", "red plane"),
        ],
        "T84": GOOD["T48"],
        "T86": via_storage(("red", "center"), ("blue", "center"))
        + sort_rest("red", "green", "green", "blue"),
        "T87": via_storage(("green", "right"), ("red", "center"))
        + sort_rest("red", "green", "blue", "blue"),
        "T88": via_storage(("blue", "any"), ("green", "any"))
        + sort_rest("red", "red", "green", "blue"),
    }
)


BAD: dict[str, tuple[list[tuple[str, str, str]], str]] = {
    "T32": (SORT_CENTER_FIRST, "before:"),
    "T37": (SORT_CENTER_FIRST, "last:"),
    "T34": (GOOD["T53"], "before:"),
    "T51": (SORT_CENTER_FIRST, "first:"),
    "T56": (SORT_CENTER_FIRST, "consecutive:"),
    "T58": (SORT_BLUE_GREEN_RED, "no_repeat"),
    "T12": (SORT_CENTER_FIRST, "first:"),
    "T68": (
        SORT_CENTER_FIRST
        + [
            ("green", "stack", "random"),
            ("green", "any", "green plane"),
            ("red", "stack", "random"),
        ],
        "nth -1",
    ),
    "T04": (
        [("red", "any", "red plane"), ("blue", "any", "red plane"), ("green", "any", "red plane")],
        "final red plane",
    ),
    # thesis failure mode: an extra cube sorted after the stack is built
    "T40": (GOOD["T40"] + [("red", "center", "red plane")], "exactly 5 moves"),
    # the post-step before the sort is finished
    "T16": (
        SORT_CENTER_FIRST[:2]
        + [("red", "stack", "storage area")]
        + SORT_CENTER_FIRST[2:]
        + [("red", "any", "red plane")],
        "last:",
    ),
    # storage unloaded as if it were a queue: stops at the covered cube
    "T10": (GOOD["T10"][:3] + [("blue", "storage", "blue plane")], "final"),
    # the remaining cubes sorted although the text never asks for it
    "T82": (GOOD["T82"] + [("red", "center", "red plane")], "final red plane"),
    # the staged cubes unloaded onto each other's plates
    "T44": (
        [
            ("red", "center", "storage area"),
            ("blue", "right", "storage area"),
            ("blue", "storage", "red plane"),
        ],
        "final",
    ),
    "T87": (GOOD["T45"], "count:"),
    "T74": (stack("green plane", "blue", "green", "red") + [("red", "stack", "random")], "moves"),
}


@pytest.mark.parametrize("task_id", sorted(GOOD))
def test_a_correct_plan_meets_the_expectation(task_id):
    task = THESIS.task(task_id)
    rec = predicted_record(move_plan(*GOOD[task_id]), task.scene, instruction=task.text)
    assert rec["status"] == "predicted", rec["message"]
    result = check(task.expect, rec)
    assert result.ok, result.failures


@pytest.mark.parametrize("task_id", sorted(BAD))
def test_a_wrong_plan_fails_the_expectation(task_id):
    moves, words = BAD[task_id]
    task = THESIS.task(task_id)
    result = check(task.expect, predicted_record(move_plan(*moves), task.scene))
    assert not result.ok
    assert any(words in f for f in result.failures), result.failures


def test_t60_cannot_be_done_as_written():
    """The reason T60 expects a refusal: its last step finds no green cube on a stack."""
    task = THESIS.task("T60")
    plan = move_plan(
        *SORT_CENTER_FIRST, ("red", "stack", "green plane"), ("green", "stack", "blue plane")
    )
    result = validate_plan(plan, task.initial_state())
    assert not result.ok
    assert "no green cube is exposed in stack" in result.message
    assert task.expect.refused


def test_a_refusal_record_passes_only_a_refusal_expectation():
    task = THESIS.task("T60")
    refusal = {"warning": "instruction unclear or invalid: no green cube is exposed on a stack"}
    rec = predicted_record(refusal, task.scene)
    assert rec["moves"] == [] and rec["status"] == "rejected"
    assert check(task.expect, rec).ok
    assert not check(THESIS.task("T32").expect, rec).ok


def test_a_rejected_plan_moves_nothing():
    """A plan the validator rejects is not executed: the record keeps the starting state."""
    task = THESIS.task("T10")
    plan = move_plan(*GOOD["T10"][:3])
    plan["children"] += [{"behaviour": "TargetedSearch", "target_color": "blue", "zone": "storage"}]
    plan["children"] += [{"behaviour": "PickUpCube"}]
    rec = predicted_record(plan, task.scene)
    assert rec["status"] == "rejected" and "blue" in rec["message"]
    assert rec["moves"] == [] and rec["final"] == task.initial_state().final()
