"""``langrobot bench`` end to end: an outside suite file, local workers, the files it writes."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from bench_support import subprocess_env

from langrobot.cli.main import main
from langrobot.eval.bench.queue import BenchKeys

OUTSIDE = [
    {"id": "first", "text": "Pick up green cube and place it on red plane"},
    {
        "id": "second",
        "text": "move the blue cube to the storage area",
        "scene": {"seed": 3, "cubes": {"left": ["blue"], "top": ["red"]}},
    },
    {"id": "third", "text": "make me a sandwich"},
]


@pytest.mark.parametrize("bus_config", ["embedded"], indirect=True)  # one server kind is enough
def test_outside_suite_without_expectations(conn, tmp_path):
    suite = tmp_path / "mine.json"
    suite.write_text(json.dumps(OUTSIDE))
    out = tmp_path / "out"
    cmd = [
        sys.executable, "-m", "langrobot", "bench", "--suite", str(suite), "--workers", "2",
        "--out", str(out), "--redis-url", conn.url, "--prefix", conn.prefix,
    ]  # fmt: skip
    proc = subprocess.run(cmd, env=subprocess_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    records = {p.stem: json.loads(p.read_text()) for p in out.glob("*.json") if p.stem != "summary"}
    assert set(records) == {"first", "second", "third"}
    assert records["second"]["scene"]["cubes"] == {"left": ["blue"], "top": ["red"]}
    assert records["second"]["status"] == "succeeded"
    assert records["third"]["status"] == "rejected" and records["third"]["moves"] == []
    summary = json.loads((out / "summary.json").read_text())
    assert summary["totals"]["unjudged"] == 3 and summary["totals"]["judged"] == 0
    assert summary["worker_seconds"] > 0 and 0 < summary["parallelism"] <= 2.05
    assert summary["complete"] is True and summary["runs_expected"] == 3
    assert {r["outcome"] for r in summary["runs"]} == {"unjudged"}
    results = conn.client.xrange(BenchKeys(conn.prefix).results(summary["run"]))
    assert sorted(f["key"] for _, f in results) == ["first", "second", "third"]
    report = (out / "report.md").read_text()
    for png in ("success_by_class.png", "planning_per_task.png", "failure_reasons.png"):
        assert (out / png).stat().st_size > 0 and f"]({png})" in report
    assert "3/3" in proc.stderr and "failures=0" in proc.stderr  # the progress bar
    assert "not judged 3" in proc.stdout


def test_bad_options_are_refused_before_anything_runs(tmp_path, capsys):
    assert main(["bench", "--suite", "nope", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "cannot read suite 'nope'" in err and "'thesis'" in err
    assert main(["bench", "--suite", "thesis", "--seeds", "5-2", "--out", str(tmp_path)]) == 2
    assert "the range 5-2 is empty" in capsys.readouterr().err
    assert main(["bench", "--suite", "thesis", "--noise-mm", "x", "--out", str(tmp_path)]) == 2
    assert "not a number of millimetres" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
