"""The command line's shared behaviour: version, -v, exit codes, --json output, run-time errors."""

from __future__ import annotations

import json
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import pytest

from langrobot.cli.common import ExitCode, exit_codes_help
from langrobot.cli.main import build_parser, main

FIG18 = Path(__file__).resolve().parents[2] / "examples" / "plans" / "fig18_green_to_red.json"
README = Path(__file__).resolve().parents[2] / "README.md"


def test_version_comes_from_the_package_metadata(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.strip() == f"langrobot {version('langrobot')}"


def test_verbose_is_accepted_before_and_after_the_subcommand():
    parser = build_parser()
    args = parser.parse_args(["-v", "scene", "-v"])
    assert (args.verbose, args.sub_verbose) == (1, 1)
    args = parser.parse_args(["plan", "-vv", "sort all cubes"])
    assert (args.verbose, args.sub_verbose) == (0, 2)


def test_every_exit_code_is_in_the_help_of_every_command_and_in_the_readme(capsys):
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    readme = README.read_text()
    for prog in [parser, *sub.choices.values()]:
        text = prog.format_help()
        for code in ExitCode:
            assert f"  {code.value}  {code.meaning}" in text, (prog.prog, code)
    for code in ExitCode:
        assert f"| {code.value} | `{code.name}` |" in readme, code
    assert exit_codes_help().count("\n") == len(ExitCode)


def test_json_mode_keeps_stdout_for_the_record_and_progress_on_stderr(capsys):
    assert main(["execute", str(FIG18), "--json"]) == ExitCode.OK
    captured = capsys.readouterr()
    record = json.loads(captured.out)  # stdout is exactly one JSON document
    assert record["status"] == "succeeded"
    assert "[3/4] PickUpCube: success" in captured.err


def test_a_cell_error_at_run_time_is_not_a_usage_error(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setenv("MUJOCO_GL", "egl")
    assert main(["execute", str(FIG18), "--viewer"]) == ExitCode.CELL
    err = capsys.readouterr().err
    assert "langrobot execute: error: the live viewer needs a display" in err


def test_a_bad_scene_file_is_a_usage_error(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("cubes:\n  centre-ish: [red]\n")
    assert main(["scene", "--scene", str(bad)]) == ExitCode.USAGE
    assert "langrobot scene: error:" in capsys.readouterr().err


def test_the_module_entry_point_prints_the_version():
    out = subprocess.run(
        [sys.executable, "-m", "langrobot", "--version"], capture_output=True, text=True, check=True
    )
    assert out.stdout.startswith("langrobot ")
