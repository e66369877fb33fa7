"""The run record: one definition, a published schema that is current, strict about fields."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from langrobot.record import RunRecord, conform, run_record_schema
from record_schema import SCHEMA_FILE, schema_errors

ROOT = Path(__file__).resolve().parents[2]


def test_the_published_schema_is_the_generated_one():
    published = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
    assert published == run_record_schema(), "run python scripts/export_record_schema.py"
    check = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "export_record_schema.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert check.returncode == 0, check.stderr


def test_the_schema_describes_every_field_and_allows_no_other():
    schema = run_record_schema()
    assert schema["additionalProperties"] is False
    assert set(schema["required"]) == set(schema["properties"])
    for name in ("instruction", "status", "moves", "final", "execution"):
        assert name in schema["properties"]
    for name, prop in schema["properties"].items():
        assert prop.get("description"), name
    move = schema["$defs"]["MoveRecord"]
    assert move["required"] == ["cube", "color", "from", "to"]


def _record() -> dict:
    return RunRecord.new(
        instruction="pick up the green cube",
        scene={"seed": 0, "cubes": {"center": ["green"]}},
        plan={"children": []},
    ).to_json()


def test_a_new_record_has_every_field_and_meets_the_schema():
    record = _record()
    assert not schema_errors(record)
    assert record["planner"]["name"] == "manual" and record["planner"]["model"] is None
    assert record["moves"] == [] and record["final"] == {}


def test_a_field_written_outside_the_definition_is_refused():
    record = _record()
    record["sneaky"] = 1
    assert any("sneaky" in e for e in schema_errors(record))
    with pytest.raises(ValueError, match="sneaky"):
        conform(record)
    record = _record()
    record["execution"]["speed"] = 3
    with pytest.raises(ValueError, match="speed"):
        conform(record)


def test_a_field_the_executor_misspells_while_running_fails_at_once():
    record = RunRecord.new(instruction=None, scene=None, plan={"children": []})
    with pytest.raises(AttributeError):
        record.exection = None  # type: ignore[attr-defined]
    with pytest.raises(AttributeError):
        record.execution.failed_stp = 2  # type: ignore[attr-defined]


def test_the_ground_truth_is_set_from_its_json_forms():
    record = RunRecord.new(instruction=None, scene=None, plan={"children": []})
    move = {"cube": "green-1", "color": "green", "from": "center", "to": "red plane"}
    loose = {
        "cube": "red-1",
        "color": "red",
        "where": "left",
        "position": [0.1, 0.2, 0.03],
        "reason": "tilted 38 deg",
    }
    record.set_ground_truth(moves=[move], final={"red plane": ["green"]}, loose_cubes=[loose])
    data = record.to_json()
    assert data["moves"] == [move] and data["loose_cubes"] == [loose]
    assert data["final"] == {"red plane": ["green"]}
    record.set_ground_truth(moves=None, final=None, loose_cubes=[])
    assert record.to_json()["moves"] is None and record.to_json()["final"] is None
    with pytest.raises(ValueError, match="from"):
        record.set_ground_truth(
            moves=[{"cube": "g", "color": "g", "to": "x"}], final={}, loose_cubes=[]
        )


def test_a_bad_status_or_move_is_refused():
    record = _record()
    record["status"] = "done"
    assert schema_errors(record)
    with pytest.raises(ValueError, match="status"):
        conform(record)
    record = _record()
    record["moves"] = [{"cube": "green-1", "color": "green", "to": "red plane"}]
    assert any("from" in e for e in schema_errors(record))


def test_an_unknown_outcome_has_null_moves_and_final_not_guessed():
    record = RunRecord.unknown_outcome(
        instruction=None, plan={"children": []}, message="interrupted", failure_reason="interrupted"
    ).to_json()
    assert not schema_errors(record)
    assert record["moves"] is None and record["final"] is None and record["scene"] is None


def test_json_form_round_trips():
    record = _record()
    record["moves"] = [{"cube": "green-1", "color": "green", "from": "center", "to": "red plane"}]
    assert RunRecord.from_json(record).to_json() == record
