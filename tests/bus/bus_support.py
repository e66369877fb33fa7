"""Helpers of the bus tests: the stand-in planner and executor, plans, processes.

The stand-ins are small but real implementations of the runtime Protocols, used
until the real planner and executor are switched in (``PIPELINE`` in conftest.py).
As a module with ``default_planner`` / ``default_executor`` this file is also the
``--pipeline bus_support`` of the service subprocesses.

(A module of its own, not conftest.py: test modules cannot import conftest
reliably when several test directories have one.)
"""

from __future__ import annotations

import contextlib
import os
import re
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from langrobot.runtime import JSON, ExecutionHooks, PlanResult

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
STEP_SECONDS_ENV = "LANGROBOT_FAKE_STEP_SECONDS"
"""Seconds the stand-in executor takes per step in a subprocess (a robot moving)."""

# ---------------------------------------------------------------------------------
# Stand-in planner and executor (real implementations of the runtime Protocols)
# ---------------------------------------------------------------------------------

COLORS = ("red", "green", "blue")
PLATES = ("red plane", "green plane", "blue plane", "storage area")
ZONES = ("left", "right", "top", "bottom", "center")
SKILLS: dict[str, dict[str, tuple[str, ...] | None]] = {
    "ScanSearchArea": {"colors": None},
    "StackingInit": {"stack_color_order": None, "target_loc": None},
    "StackingAdvance": {},
    "TargetedSearch": {
        "target_color": COLORS,
        "zone": (*ZONES, "any", "stack", "storage"),
    },
    "PickUpCube": {},
    "PlaceCube": {
        "target_loc": (*PLATES, "red cube", "green cube", "blue cube", "random", "sort_planes")
    },
}
DEFAULT_CUBES = {"center": ["red", "red", "green", "blue"], "right": ["green", "blue"]}

_INSTRUCTION = re.compile(
    r"^\s*pick(?: up)? (?:the |a |one )?(red|green|blue) cube and place it on (?:the )?"
    r"(red|green|blue) plane\.?\s*$",
    re.IGNORECASE,
)


class PatternPlanner:
    """Plans "pick <colour> cube and place it on <colour> plane"; refuses the rest."""

    def plan(self, instruction: str, scene_map: JSON | None) -> PlanResult:
        t0 = time.perf_counter()
        match = _INSTRUCTION.match(instruction)
        if match:
            color, plate = match.group(1).lower(), match.group(2).lower()
            plan: JSON = {
                "children": [
                    {"behaviour": "TargetedSearch", "target_color": color, "zone": "any"},
                    {"behaviour": "PickUpCube"},
                    {"behaviour": "PlaceCube", "target_loc": f"{plate} plane"},
                ]
            }
        else:
            plan = {
                "warning": "instruction unclear or invalid: only 'pick <colour> cube and "
                "place it on <colour> plane' is understood"
            }
        return PlanResult(
            plan=plan,
            planner={"name": "pattern", "model": None},
            planning={
                "attempts": 1,
                "seconds": round(time.perf_counter() - t0, 6),
                "prompt_tokens": 0,
                "completion_tokens": 0,
            },
        )


class SymbolicExecutor:
    """A symbolic cell: validates the plan's structure, runs its steps on a dict of
    stacks, calls the hooks per step and honours ``should_stop`` before each step.

    ``step_seconds`` stands for the time a real robot takes per step.
    """

    def __init__(self, cubes: dict[str, list[str]] | None = None, step_seconds: float = 0.0):
        self.locations: dict[str, list[str]] = {loc: [] for loc in (*PLATES, *ZONES)}
        counts: dict[str, int] = {}
        for loc, colors in (cubes or DEFAULT_CUBES).items():
            for color in colors:
                counts[color] = counts.get(color, 0) + 1
                self.locations[loc].append(f"{color}-{counts[color]}")
        self.held: str | None = None
        self.held_from: str | None = None
        self.step_seconds = step_seconds
        self.executed: list[str | None] = []

    def scene_map(self) -> JSON:
        return {
            "locations": {loc: list(ids) for loc, ids in self.locations.items()},
            "held": self.held,
        }

    def _final(self) -> JSON:
        return {loc: [c.split("-")[0] for c in ids] for loc, ids in self.locations.items()}

    def _errors(self, plan: Any) -> list[str]:
        if not isinstance(plan, dict) or not isinstance(plan.get("children"), list):
            return ['a plan is {"children": [steps]} or {"warning": reason}']
        errors = []
        for i, step in enumerate(plan["children"], start=1):
            name = step.get("behaviour") if isinstance(step, dict) else None
            if name not in SKILLS:
                errors.append(f"step {i}: unknown behaviour {name!r}; allowed: {sorted(SKILLS)}")
                continue
            for key, value in step.items():
                if key == "behaviour":
                    continue
                if key not in SKILLS[name]:
                    errors.append(f"step {i} {name}: unknown parameter {key!r}")
                elif SKILLS[name][key] and value not in SKILLS[name][key]:
                    errors.append(f"step {i} {name}: {key}={value!r} is not allowed")
        return errors

    def _record(self, plan, instruction, planning, status, message, **execution) -> JSON:
        return {
            "instruction": instruction,
            "scene": {"seed": 0, "cubes": DEFAULT_CUBES},
            "planner": planning.planner if planning else None,
            "status": status,
            "message": message,
            "plan": plan,
            "planning": planning.planning if planning else None,
            "execution": {
                "bt_steps": execution.get("bt_steps", 0),
                "sim_seconds": execution.get("sim_seconds", 0.0),
                "wall_seconds": execution.get("wall_seconds", 0.0),
                "failed_behaviour": execution.get("failed_behaviour"),
                "failure_reason": execution.get("failure_reason"),
                "holding": self.held,
            },
            "moves": execution.get("moves", []),
            "final": self._final(),
        }

    def execute(
        self,
        plan: JSON,
        *,
        instruction: str | None = None,
        planning: PlanResult | None = None,
        hooks: ExecutionHooks | None = None,
    ) -> JSON:
        hooks = hooks or ExecutionHooks()
        self.executed.append(instruction)
        if isinstance(plan, dict) and "warning" in plan:
            return self._record(plan, instruction, planning, "rejected", str(plan["warning"]))
        errors = self._errors(plan)
        if errors:
            return self._record(plan, instruction, planning, "rejected", "; ".join(errors))
        t0 = time.perf_counter()
        moves: list[JSON] = []
        target: str | None = None
        steps = 0
        for i, step in enumerate(plan["children"], start=1):
            name = step["behaviour"]
            if hooks.should_stop():
                return self._record(
                    plan,
                    instruction,
                    planning,
                    "failed",
                    f"stopped before step {i}"
                    + (f"; {self.held} is still held" if self.held else ""),
                    bt_steps=steps,
                    failed_behaviour=name,
                    failure_reason="stopped",
                    moves=moves,
                    wall_seconds=time.perf_counter() - t0,
                )
            hooks.on_event({"type": "step_started", "step": i, "behaviour": name})
            failure = None
            if name == "TargetedSearch":
                color = step.get("target_color")
                exposed = [
                    cube
                    for loc, ids in self.locations.items()
                    for cube in (ids if loc in ZONES else ids[-1:])
                ]
                target = next((c for c in exposed if c.startswith(f"{color}-")), None)
                if target is None:
                    failure = f"no {color} cube can be picked"
            elif name == "PickUpCube":
                if target is None or self.held:
                    failure = "nothing selected to pick"
                else:
                    self.held_from = next(
                        loc for loc, ids in self.locations.items() if target in ids
                    )
                    self.locations[self.held_from].remove(target)
                    self.held, target = target, None
            elif name == "PlaceCube":
                dest = step.get("target_loc")
                if self.held is None:
                    failure = "no cube is held"
                elif dest not in self.locations:
                    failure = f"cannot place on {dest!r} in this stand-in"
                else:
                    self.locations[dest].append(self.held)
                    if dest != self.held_from:
                        move = {
                            "cube": self.held,
                            "color": self.held.split("-")[0],
                            "from": self.held_from,
                            "to": dest,
                        }
                        moves.append(move)
                        hooks.on_event({"type": "move", **move})
                    self.held = None
            if self.step_seconds:
                time.sleep(self.step_seconds)  # the robot moving, not a wait for something
            hooks.on_tick(
                {
                    "tick": i,
                    "nodes": [{"name": name, "status": "FAILURE" if failure else "SUCCESS"}],
                    "blackboard": {"target": target, "held": self.held, "step": i},
                }
            )
            hooks.on_event(
                {
                    "type": "step_ended",
                    "step": i,
                    "behaviour": name,
                    "status": "FAILURE" if failure else "SUCCESS",
                }
            )
            if failure:
                hooks.on_event({"type": "error", "step": i, "message": failure})
                return self._record(
                    plan,
                    instruction,
                    planning,
                    "failed",
                    failure,
                    bt_steps=steps + 1,
                    failed_behaviour=name,
                    failure_reason=failure,
                    moves=moves,
                    wall_seconds=time.perf_counter() - t0,
                )
            steps += 1
        return self._record(
            plan,
            instruction,
            planning,
            "succeeded",
            f"placed {len(moves)} cube(s)",
            bt_steps=steps,
            moves=moves,
            wall_seconds=time.perf_counter() - t0,
        )


def default_planner(scene: Any = None) -> PatternPlanner:
    """``--pipeline bus_support``: the stand-in planner."""
    return PatternPlanner()


def default_executor(scene: Any = None, *, viewer: bool = False, **_: Any) -> SymbolicExecutor:
    """``--pipeline bus_support``: the stand-in executor (step time from the environment)."""
    return SymbolicExecutor(step_seconds=float(os.environ.get(STEP_SECONDS_ENV, "0")))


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
