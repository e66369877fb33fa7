"""Helpers of the bench tests (a module of its own: test modules cannot import
conftest reliably when several test directories have one)."""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def subprocess_env() -> dict[str, str]:
    env = dict(os.environ)
    for name in ("LANGROBOT_REDIS_URL", "LANGROBOT_REDIS_DIR", "LANGROBOT_REDIS_PREFIX"):
        env.pop(name, None)
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (str(REPO / "src"), env.get("PYTHONPATH", "")) if p
    )
    env.setdefault("MUJOCO_GL", "egl")
    env["OMP_NUM_THREADS"] = "1"
    return env
