"""``langrobot plan`` and ``langrobot run``: the main job, end to end, on embedded Redis."""

from __future__ import annotations

import json

import pytest

from langrobot.cli.main import ExitCode, main
from record_schema import assert_valid_record

T32 = "Sort all cubes by color. Complete the blue plane first, then the green plane, and finally the red plane."


@pytest.fixture
def embedded(tmp_path, monkeypatch):
    """A private embedded Redis for this test (never the user's, never the machine's)."""
    monkeypatch.delenv("LANGROBOT_REDIS_URL", raising=False)
    monkeypatch.setenv("LANGROBOT_REDIS_DIR", str(tmp_path / "redis"))
    return tmp_path


def test_plan_prints_program_plan_verdict_and_prediction(capsys):
    code = main(["plan", "Pick up green cube and place it on red plane"])
    out = capsys.readouterr().out
    assert code == ExitCode.OK
    assert "planner: rules (offline; no LLM configured)" in out
    assert "TargetedSearch(target_color='green', zone='center')" in out
    assert "validation: ok" in out
    assert "red plane     green" in out


def test_plan_json_refuses_an_unknown_colour_without_moving(capsys):
    code = main(["plan", "--json", "put the purple cube on the red plane"])
    out = json.loads(capsys.readouterr().out)
    assert code == ExitCode.REJECTED
    assert out["plan"]["warning"].startswith("instruction unclear or invalid")
    assert "purple" in out["plan"]["warning"]


def test_run_sorts_in_the_asked_plate_order(embedded, capsys):
    code = main(["run", "--json", T32])
    record = assert_valid_record(json.loads(capsys.readouterr().out))
    assert code == ExitCode.OK, record
    assert record["status"] == "succeeded"
    assert record["planner"]["name"] == "rules" and record["planner"]["model"] is None
    assert record["final"]["blue plane"] == ["blue", "blue"]
    assert record["final"]["green plane"] == ["green", "green"]
    assert record["final"]["red plane"] == ["red", "red"]
    assert record["final"]["center"] == [] and record["final"]["right"] == []
    plates = [m["to"] for m in record["moves"]]
    assert plates == ["blue plane"] * 2 + ["green plane"] * 2 + ["red plane"] * 2


def test_run_text_mode_shows_steps_tree_and_outcome(embedded, capsys):
    code = main(["run", "--seed", "3", "Pick up green cube and place it on red plane"])
    out = capsys.readouterr().out
    assert code == ExitCode.OK
    assert "planner: rules (offline; no LLM configured)" in out
    assert "[3] PickUpCube: success" in out
    assert "4 PlaceCube(target_loc=red plane) [✓]" in out
    assert "status: succeeded" in out


def test_run_refusal_is_rejected_and_nothing_moves(embedded, capsys):
    code = main(["run", "--json", "throw the blue cube across the room"])
    record = assert_valid_record(json.loads(capsys.readouterr().out))
    assert code == ExitCode.REJECTED
    assert record["status"] == "rejected"
    assert record["moves"] == []


def test_run_names_an_unreachable_redis(capsys):
    code = main(["run", "--redis-url", "redis://127.0.0.1:1/0", "sort all cubes by colour"])
    err = capsys.readouterr().err
    assert code == ExitCode.UNAVAILABLE
    assert "127.0.0.1:1" in err
