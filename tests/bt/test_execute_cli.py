"""``langrobot execute``: output and exit codes (real cell, in-process)."""

from __future__ import annotations

import json
from pathlib import Path

from langrobot.cli.main import ExitCode, main
from record_schema import assert_valid_record

FIG18 = Path(__file__).resolve().parents[2] / "examples" / "plans" / "fig18_green_to_red.json"


def test_execute_shows_progress_the_tree_and_the_outcome(capsys):
    assert main(["execute", str(FIG18)]) == ExitCode.OK
    out = capsys.readouterr().out
    assert "[3/4] PickUpCube: success" in out
    assert "4 PlaceCube(target_loc=red plane) [✓]" in out
    assert "status: succeeded: placed 1 cube" in out
    assert "green-1 (green): center -> red plane" in out


def test_execute_json_prints_only_the_run_record(capsys, tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text("cubes:\n  center: [green]\n  right: [red]\n")
    assert main(["execute", str(FIG18), "--json", "--scene", str(scene), "--seed", "4"]) == 0
    record = assert_valid_record(json.loads(capsys.readouterr().out))
    assert record["status"] == "succeeded"
    assert record["scene"] == {"seed": 4, "cubes": {"center": ["green"], "right": ["red"]}}
    assert record["final"]["red plane"] == ["green"]


def test_execute_exit_codes(capsys, tmp_path):
    invalid = tmp_path / "invalid.json"
    invalid.write_text(
        json.dumps({"children": [{"behaviour": "PlaceCube", "target_loc": "red plane"}]})
    )
    refusal = tmp_path / "refusal.json"
    refusal.write_text(json.dumps({"warning": "instruction unclear or invalid: no such cube"}))
    broken = tmp_path / "broken.json"
    broken.write_text('{"children": [')
    assert main(["execute", str(invalid)]) == ExitCode.REJECTED
    assert "step 1 PlaceCube: nothing is held" in capsys.readouterr().out
    assert main(["execute", str(refusal), "--json"]) == ExitCode.REJECTED
    assert assert_valid_record(json.loads(capsys.readouterr().out))["status"] == "rejected"
    assert main(["execute", str(broken)]) == ExitCode.USAGE
    assert "not valid JSON" in capsys.readouterr().err
    assert main(["execute", str(tmp_path / "missing.json")]) == ExitCode.USAGE
    failing = tmp_path / "failing.json"
    failing.write_text(FIG18.read_text())
    empty = tmp_path / "empty.yaml"
    empty.write_text("cubes:\n  right: [green]\n")
    # the plan asks for a green cube in center, the scene has none: validation refuses it
    assert main(["execute", str(failing), "--scene", str(empty)]) == ExitCode.REJECTED
