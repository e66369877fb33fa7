"""The refusal prefix is written once, and its builder never doubles it."""

from __future__ import annotations

from pathlib import Path

from langrobot.plans.refusal import REFUSAL_PREFIX, refusal_plan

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
    assert holders == ["plans/refusal.py"]
