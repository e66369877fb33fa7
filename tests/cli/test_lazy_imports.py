"""A command imports only what it uses (issue 24): ``plan`` and ``run`` with the offline
planner never load the LLM SDK, the web stack or the plotting library. Each command runs
in a fresh interpreter (a test process has imported everything already), through the
same ``main`` the ``langrobot`` command calls."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src"
HEAVY = ["openai", "fastapi", "uvicorn", "starlette", "matplotlib"]
"""Libraries that only the LLM planner, ``serve`` and the bench report need."""

PROBE = """
import json, sys
from langrobot.cli.main import main
code = main(sys.argv[2:])
loaded = [name for name in json.loads(sys.argv[1]) if name in sys.modules]
print("PROBE " + json.dumps({"code": code, "loaded": loaded}))
"""


def loaded_by(tmp_path: Path, *argv: str, env: dict[str, str] | None = None) -> dict:
    e = dict(os.environ)
    e.pop("LANGROBOT_REDIS_URL", None)
    e.pop("LANGROBOT_PLANNER", None)
    e["LANGROBOT_REDIS_DIR"] = str(tmp_path / "redis")
    e["LANGROBOT_LLM_CONFIG"] = str(tmp_path / "no-llm.toml")
    e["PYTHONPATH"] = os.pathsep.join(p for p in (str(SRC), e.get("PYTHONPATH", "")) if p)
    e.setdefault("MUJOCO_GL", "egl")
    e.update(env or {})
    cmd = [sys.executable, "-c", PROBE, json.dumps(HEAVY), *argv]
    done = subprocess.run(cmd, env=e, capture_output=True, text=True, timeout=300)
    assert "Traceback" not in done.stderr, done.stderr
    line = next(x for x in done.stdout.splitlines() if x.startswith("PROBE "))
    return json.loads(line.removeprefix("PROBE "))


@pytest.mark.parametrize("command", ["plan", "run"])
def test_the_offline_planner_path_loads_no_sdk_web_stack_or_plots(tmp_path, command):
    got = loaded_by(tmp_path, command, "Pick up green cube and place it on red plane")
    assert got == {"code": 0, "loaded": []}


def test_auto_loads_the_llm_sdk_only_when_the_model_is_asked(tmp_path):
    """``auto`` with a model configured: the offline planner understands the instruction,
    so no request is sent and the SDK stays unloaded."""
    env = {"LANGROBOT_LLM_MODEL": "m", "LANGROBOT_LLM_BASE_URL": "http://127.0.0.1:1/v1"}
    got = loaded_by(
        tmp_path,
        "plan",
        "--planner",
        "auto",
        "Pick up green cube and place it on red plane",
        env=env,
    )
    assert got == {"code": 0, "loaded": []}


FIRST_LINE_PROBE = """
import json, sys
from langrobot.cli.main import main

class FirstWrite:
    def __init__(self, out):
        self.out, self.seen = out, None
    def write(self, text):
        if self.seen is None and text.strip():
            self.seen = [n for n in json.loads(sys.argv[1]) if n in sys.modules]
        return self.out.write(text)
    def __getattr__(self, name):  # encoding, isatty ... of the real stream
        return getattr(self.out, name)

probe = FirstWrite(sys.stdout)
sys.stdout = probe
code = main(sys.argv[2:])
sys.stdout = probe.out
print("PROBE " + json.dumps({"code": code, "loaded": probe.seen}))
"""
SLOW = [
    "langrobot.planning.rules",
    "lark",
    "mujoco",
    "py_trees",
    "redis",
    "langrobot.bus.executor_service",
]
"""What building the planner, the cell and the Redis connection loads: none of it before
the first line."""


@pytest.mark.parametrize("command", ["plan", "run"])
def test_the_first_line_comes_before_the_planner_and_the_cell_are_loaded(tmp_path, command):
    e = dict(os.environ)
    e.pop("LANGROBOT_REDIS_URL", None)
    e.pop("LANGROBOT_PLANNER", None)
    e["LANGROBOT_REDIS_DIR"] = str(tmp_path / "redis")
    e["PYTHONPATH"] = os.pathsep.join(p for p in (str(SRC), e.get("PYTHONPATH", "")) if p)
    e.setdefault("MUJOCO_GL", "egl")
    instruction = "Pick up green cube and place it on red plane"
    cmd = [sys.executable, "-c", FIRST_LINE_PROBE, json.dumps(SLOW), command, instruction]
    done = subprocess.run(cmd, env=e, capture_output=True, text=True, timeout=300)
    assert "Traceback" not in done.stderr, done.stderr
    assert done.stdout.startswith("planner: rules (offline; no LLM configured)\n")
    line = next(x for x in done.stdout.splitlines() if x.startswith("PROBE "))
    assert json.loads(line.removeprefix("PROBE ")) == {"code": 0, "loaded": []}
