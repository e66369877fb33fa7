"""Hand-written plans for the generalisation sets' trickier tasks: each expectation can be
met with the registry's skills on its scene (written after the set was measured)."""

from __future__ import annotations

import pytest
from eval_helpers import move_plan

from langrobot.eval.checker import check, predicted_record
from langrobot.eval.suite import load_suite

GOOD: dict[tuple[str, str], list[tuple[str, str, str]]] = {
    ("generalisation_b", "GB03"): [
        ("red", "center", "storage area"),
        ("green", "center", "storage area"),
    ],
    ("generalisation_b", "GB05"): [
        ("blue", "center", "storage area"),
        ("blue", "right", "storage area"),
        ("red", "center", "storage area"),
        ("red", "center", "storage area"),
        ("green", "center", "storage area"),
        ("green", "right", "storage area"),
    ],
    ("generalisation_b", "GB09"): [
        ("red", "center", "red plane"),
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("green", "right", "green plane"),
        ("blue", "center", "blue plane"),
    ],
    ("generalisation_b", "GB11"): [
        ("blue", "center", "green plane"),
        ("blue", "right", "green plane"),
        ("blue", "green plane", "random"),
    ],
    ("generalisation_b", "GB16"): [
        ("red", "green plane", "red plane"),
        ("blue", "blue plane", "left"),
        ("green", "blue plane", "green plane"),
        ("blue", "left", "blue plane"),
        ("red", "left", "red plane"),
        ("blue", "right", "blue plane"),
        ("green", "top", "green plane"),
    ],
    ("generalisation_b", "GB22"): [("red", "left", "top"), ("green", "top", "left")],
    ("generalisation_b", "GB27"): [("blue", "center", "green cube")],
    ("generalisation_b", "GB31"): [
        ("green", "storage", "green plane"),
        ("blue", "storage", "green plane"),
    ],
    ("generalisation_b", "GB32"): [
        ("green", "storage", "green plane"),
        ("blue", "storage", "blue plane"),
        ("red", "storage", "red plane"),
        ("green", "storage", "green plane"),
    ],
    ("generalisation_c", "GC10"): [
        ("red", "center", "storage area"),
        ("red", "center", "storage area"),
        ("green", "center", "storage area"),
        ("blue", "center", "storage area"),
        ("green", "right", "storage area"),
        ("blue", "right", "storage area"),
    ],
    ("generalisation_c", "GC11"): [
        ("red", "center", "blue plane"),
        ("red", "center", "blue plane"),
        ("green", "right", "blue plane"),
    ],
    ("generalisation_c", "GC16"): [
        ("green", "center", "red plane"),
        ("green", "right", "storage area"),
    ],
    ("generalisation_c", "GC20"): [
        ("red", "center", "red plane"),
        ("red", "center", "red plane"),
        ("green", "center", "green plane"),
        ("green", "right", "green plane"),
        ("blue", "center", "blue plane"),
        ("blue", "right", "blue plane"),
    ],
    ("generalisation_c", "GC22"): [
        ("green", "red plane", "left"),
        ("red", "blue plane", "red plane"),
        ("blue", "green plane", "blue plane"),
        ("green", "left", "green plane"),
    ],
    ("generalisation_c", "GC24"): [
        ("blue", "green plane", "left"),
        ("red", "blue plane", "green plane"),
        ("blue", "left", "blue plane"),
    ],
    ("generalisation_c", "GC26"): [
        ("blue", "center", "storage area"),
        ("red", "center", "storage area"),
        ("green", "center", "storage area"),
    ],
    ("generalisation_c", "GC31"): [
        ("blue", "right", "blue plane"),
        ("blue", "top", "blue plane"),
        ("green", "left", "blue plane"),
        ("green", "top", "blue plane"),
    ],
    ("generalisation_c", "GC37"): [
        ("blue", "storage", "blue plane"),
        ("red", "storage", "red plane"),
        ("green", "storage", "green plane"),
    ],
    ("generalisation_c", "GC39"): [
        ("blue", "storage", "left"),
        ("red", "storage", "top"),
        ("green", "storage", "red plane"),
        ("red", "top", "red plane"),
        ("blue", "left", "red plane"),
    ],
    ("generalisation_c", "GC40"): [
        ("blue", "storage", "green plane"),
        ("red", "storage", "green plane"),
        ("green", "storage", "green plane"),
    ],
    ("generalisation_c", "GC43"): [("blue", "storage", "right"), ("blue", "storage", "center")],
    ("generalisation_c", "GC44"): [
        ("green", "center", "storage area"),
        ("green", "right", "storage area"),
    ],
    ("generalisation_c", "GC47"): [("red", "center", "red plane")],
    ("generalisation_c", "GC48"): [
        ("red", "left", "storage area"),
        ("green", "center", "storage area"),
        ("blue", "right", "storage area"),
    ],
    ("generalisation_c", "GC50"): [
        ("red", "left", "green plane"),
        ("green", "center", "blue plane"),
        ("blue", "right", "red plane"),
    ],
    ("generalisation_a", "GA21"): [
        ("red", "red plane", "left"),
        ("green", "storage", "red plane"),
        ("red", "left", "storage area"),
    ],
    ("generalisation_a", "GA17"): [
        ("red", "red plane", "top"),
        ("blue", "red plane", "blue plane"),
        ("red", "top", "red plane"),
        ("green", "storage", "green plane"),
        ("red", "storage", "red plane"),
        ("blue", "left", "blue plane"),
    ],
}


@pytest.mark.parametrize(("suite", "task_id"), sorted(GOOD), ids=lambda v: str(v))
def test_a_correct_plan_meets_the_expectation(suite, task_id):
    task = load_suite(suite).task(task_id)
    record = predicted_record(move_plan(*GOOD[suite, task_id]), task.scene, instruction=task.text)
    assert record["status"] == "predicted", record["message"]
    verdict = check(task.expect, record)
    assert verdict.ok, f"{task_id}: {task.text}\n" + "\n".join(verdict.failures)
