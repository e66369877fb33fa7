"""The refusal prefix is written once, and its builder never doubles it."""

from __future__ import annotations

from pathlib import Path

from langrobot.plans.refusal import REFUSAL_PREFIX, refusal_plan
from langrobot.runtime import PlanResult, RefusalKind

SRC = Path(__file__).resolve().parents[2] / "src" / "langrobot"


def test_the_builder_adds_the_prefix_once():
    assert refusal_plan("no purple cube") == {"warning": REFUSAL_PREFIX + "no purple cube"}
    assert refusal_plan(REFUSAL_PREFIX + "no purple cube") == refusal_plan("no purple cube")


def test_the_prefix_is_written_in_one_module_only():
    holders = [
        str(path.relative_to(SRC))
        for path in SRC.rglob("*.py")
        if f'"{REFUSAL_PREFIX}' in path.read_text(encoding="utf-8")
    ]
    assert holders == ["runtime.py"]


def test_a_refusal_result_names_its_planner_and_costs_no_tokens():
    result = PlanResult.refusal("no purple cube", planner="rules", seconds=0.12345678)
    assert result.refused
    assert result.plan == refusal_plan("no purple cube")
    assert result.planner == {"name": "rules", "model": None}
    assert result.planning == {
        "attempts": 1,
        "seconds": 0.123457,
        "prompt_tokens": 0,
        "completion_tokens": 0,
    }
    assert result.refusal_kind is None
    kind = PlanResult.refusal("x", planner="rules", kind=RefusalKind.IMPOSSIBLE).refusal_kind
    assert kind is RefusalKind.IMPOSSIBLE


def test_a_plan_no_planner_made_counts_no_attempt():
    result = PlanResult.of({"children": []}, planner="manual", attempts=0)
    assert not result.refused
    assert result.planning == {
        "attempts": 0,
        "seconds": 0.0,
        "prompt_tokens": 0,
        "completion_tokens": 0,
    }
