"""Hand-written plans for the corpus's composite, history and ordering tasks: each
expectation is satisfiable with the registry's skills on its scene (the correct plan
meets it), and a near miss does not."""

from __future__ import annotations

import pytest
from eval_helpers import move_plan

from langrobot.eval.checker import check, predicted_record
from langrobot.eval.suite import load_suite

SUITE = load_suite("corpus")

GOOD: dict[str, list[tuple[str, str, str]]] = {
    # swaps: one cube waits on a named zone when both ends are plates
    "C153": [("green", "center", "right"), ("blue", "right", "center")],
    "C154": [
        ("red", "red plane", "left"),
        ("green", "storage", "red plane"),
        ("red", "left", "storage area"),
    ],
    "C155": [("red", "top", "bottom"), ("blue", "bottom", "top")],
    "C156": [("blue", "storage", "right"), ("red", "right", "storage area")],
    "C173": [("blue", "blue plane", "center"), ("red", "center", "blue plane")],
    # reversing a stack, moving a whole stack
    "C157": [
        ("blue", "storage", "left"),
        ("green", "storage", "top"),
        ("red", "storage", "bottom"),
        ("blue", "left", "storage area"),
        ("green", "top", "storage area"),
        ("red", "bottom", "storage area"),
    ],
    "C158": [
        ("red", "red plane", "left"),
        ("green", "red plane", "right"),
        ("red", "left", "red plane"),
        ("green", "right", "red plane"),
    ],
    "C174": [
        ("green", "storage", "left"),
        ("blue", "storage", "right"),
        ("green", "left", "storage area"),
        ("blue", "right", "storage area"),
    ],
    "C160": [
        ("blue", "storage", "left"),
        ("green", "storage", "top"),
        ("red", "storage", "green plane"),
        ("green", "top", "green plane"),
        ("blue", "left", "green plane"),
    ],
    "C164": [
        ("blue", "storage", "left"),
        ("green", "storage", "top"),
        ("red", "storage", "blue plane"),
        ("green", "top", "blue plane"),
        ("blue", "left", "blue plane"),
    ],
    "C161": [
        ("blue", "storage", "red plane"),
        ("green", "storage", "red plane"),
        ("red", "storage", "red plane"),
    ],
    "C162": [
        ("red", "red plane", "left"),
        ("green", "red plane", "blue plane"),
        ("red", "left", "blue plane"),
    ],
    "C163": [("green", "storage", "green plane"), ("blue", "storage", "green plane")],
    "C047": [
        ("blue", "storage", "random"),
        ("green", "storage", "random"),
        ("red", "storage", "random"),
    ],
    # restoring, putting back
    "C165": [
        ("red", "center", "storage area"),
        ("red", "center", "storage area"),
        ("red", "storage", "center"),
        ("red", "storage", "center"),
    ],
    "C168": [("blue", "right", "green plane"), ("blue", "green plane", "right")],
    # stack orders the grammar may not know yet
    "C070": [
        ("green", "center", "red plane"),
        ("red", "center", "red plane"),
        ("blue", "center", "red plane"),
    ],
    "C085": [("red", "center", "green plane"), ("blue", "blue plane", "green plane")],
    "C098": [
        ("blue", "center", "storage area"),
        ("blue", "right", "storage area"),
        ("green", "center", "storage area"),
        ("green", "right", "storage area"),
        ("red", "center", "storage area"),
        ("red", "center", "storage area"),
    ],
    # after earlier instructions (the scene is the cell as they left it)
    "C195": [("red", "storage", "center"), ("red", "storage", "center")],
    "C200": [("blue", "green plane", "right")],
    "C205": [("green", "storage", "center")] * 3,
    "C209": [
        ("green", "storage", "center"),
        ("red", "left", "red plane"),
        ("green", "storage", "green plane"),
        ("green", "storage", "green plane"),
        ("green", "center", "green plane"),
        ("blue", "right", "blue plane"),
        ("blue", "right", "blue plane"),
    ],
}

NEAR_MISS: dict[str, list[tuple[str, str, str]]] = {
    # the swap's waiting cube never comes back
    "C154": [("red", "red plane", "left"), ("green", "storage", "red plane")],
    # a whole stack moved top first reverses it
    "C160": [
        ("blue", "storage", "green plane"),
        ("green", "storage", "green plane"),
        ("red", "storage", "green plane"),
    ],
    # undo in the wrong order is impossible; undoing only the bottom's move is not undo
    "C195": [("red", "storage", "center")],
    # "put it back" then sort, without putting it back first
    "C209": [
        ("red", "left", "red plane"),
        ("green", "storage", "green plane"),
        ("green", "storage", "green plane"),
        ("green", "storage", "green plane"),
        ("blue", "right", "blue plane"),
        ("blue", "right", "blue plane"),
    ],
}


@pytest.mark.parametrize("task_id", sorted(GOOD))
def test_a_correct_plan_meets_the_expectation(task_id):
    task = SUITE.task(task_id)
    record = predicted_record(move_plan(*GOOD[task_id]), task.scene, instruction=task.text)
    assert record["status"] == "predicted", record["message"]
    verdict = check(task.expect, record)
    assert verdict.ok, f"{task_id}: {task.text}\n" + "\n".join(verdict.failures)


@pytest.mark.parametrize("task_id", sorted(NEAR_MISS))
def test_a_near_miss_does_not(task_id):
    task = SUITE.task(task_id)
    record = predicted_record(move_plan(*NEAR_MISS[task_id]), task.scene, instruction=task.text)
    assert not check(task.expect, record).ok
