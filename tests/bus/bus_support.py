"""Helpers of the bus tests: plans, instructions, service processes.

The bus tests run the real planner (rules) and the real executor (MuJoCo cell)
from :mod:`langrobot.pipeline`, in this process and in service subprocesses.

(A module of its own, not conftest.py: test modules cannot import conftest
reliably when several test directories have one.)
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from langrobot.runtime import JSON

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent

GOOD = "Pick up {} cube and place it on {} plane"
"""An instruction every planner should plan (fill in two colours)."""


def move_plan(*pairs: tuple[str, str]) -> JSON:
    """A valid plan moving one cube of each ``(colour, plate colour)`` pair."""
    steps: list[JSON] = []
    for color, plate in pairs:
        steps += [
            {"behaviour": "TargetedSearch", "target_color": color, "zone": "any"},
            {"behaviour": "PickUpCube"},
            {"behaviour": "PlaceCube", "target_loc": f"{plate} plane"},
        ]
    return {"children": steps}


LONG_PLAN = move_plan(("green", "red"), ("blue", "green"), ("red", "blue"))
"""Three moves: long enough to be stopped (or killed) while it runs."""


def service_env(
    prefix: str, pipeline: str, url: str | None = None, redis_dir: str | None = None
) -> dict[str, str]:
    """Environment for subprocesses: this Redis, this prefix, the test pipeline."""
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env.pop("LANGROBOT_REDIS_DIR", None)
    if url:
        env["LANGROBOT_REDIS_URL"] = url
    if redis_dir:
        env["LANGROBOT_REDIS_DIR"] = str(redis_dir)
    env["LANGROBOT_REDIS_PREFIX"] = prefix
    env["LANGROBOT_PIPELINE"] = pipeline
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (str(HERE), str(REPO / "src"), env.get("PYTHONPATH", "")) if p
    )
    env.setdefault("MUJOCO_GL", "egl")
    return env


def langrobot(*args: str) -> list[str]:
    return [sys.executable, "-m", "langrobot.cli.main", *args]


class Procs:
    """Subprocesses started by a test; all are killed at its end."""

    def __init__(self) -> None:
        self.procs: list[subprocess.Popen] = []

    def start(self, cmd: list[str], env: dict[str, str], **kw: Any) -> subprocess.Popen:
        p = subprocess.Popen(
            cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw
        )
        self.procs.append(p)
        return p

    def cleanup(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                p.kill()
            with contextlib.suppress(Exception):
                p.communicate(timeout=10)


def wait_until(predicate: Callable[[], Any], timeout: float = 20.0, what: str = "condition"):
    """Poll ``predicate`` (each call may block briefly) until truthy or ``timeout``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.01)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")
