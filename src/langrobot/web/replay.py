"""Replay a finished run from its record, step by step (docs/dashboard.md "Replay").

The run record keeps every event of the run in order (``events``: each step's start
and end with its simulated time, the moves, scans, checks, recoveries, the halt). From
them :func:`replay_of` rebuilds what the live tree showed: one frame per event, each
with the status of every node, the event as a line of text, the simulated time since
the run began and the blackboard panel's three lines. The picture of a frame is the
cell as the plan's steps that had ended by then leave it: the record's start scene with
those steps applied by the validator's effects (:func:`state_after`), rendered like
the preview's predicted picture. It is what was predicted, not a camera image; when
the run diverged from the prediction (a recovery, a failure) the later frames have no
picture.
"""

from __future__ import annotations

from typing import Any

from langrobot.bt.builder import ROOT_NAME
from langrobot.errors import LangrobotError
from langrobot.runtime import JSON
from langrobot.skills.skill import node_name
from langrobot.web.board import target_of
from langrobot.web.present import EventText
from langrobot.world.effects import apply_step
from langrobot.world.scene import SceneSpec, scene_from_dict
from langrobot.world.state import WorldState

SHOWN = frozenset(
    {
        "step_started",
        "step_ended",
        "move",
        "scan",
        "place_check",
        "recovery",
        "halted",
        "result_mismatch",
        "error",
        "held_at_start",
    }
)
"""The events that make a frame of the replay (the others carry nothing to see)."""
ENDED = {"success": "SUCCESS", "failure": "FAILURE", "halted": "STOPPED"}


def plan_steps(plan: Any) -> list[JSON]:
    """The plan's steps (dicts only)."""
    children = plan.get("children") if isinstance(plan, dict) else None
    return [s for s in children or [] if isinstance(s, dict)]


def start_scene(record: JSON) -> SceneSpec | None:
    """The scene the run started from, or None (a cell without ground truth)."""
    try:
        return scene_from_dict(record["scene"]) if isinstance(record.get("scene"), dict) else None
    except LangrobotError:
        return None


def state_after(record: JSON, steps_done: int) -> WorldState | None:
    """The cell as the first ``steps_done`` steps of the plan leave it, from the record's
    start scene (None when there is no scene or the effects cannot follow the plan)."""
    scene = start_scene(record)
    if scene is None:
        return None
    state = WorldState.from_scene(scene)
    try:
        for step in plan_steps(record.get("plan"))[:steps_done]:
            apply_step(state, step)
    except LangrobotError:
        return None
    return state


def _cube_text(state: WorldState, cube: str | None, where: str) -> str | None:
    if cube is None:
        return None
    loc = state.location_of(cube) if where == "in" else state.held_from
    place = f" {where} {loc.value}" if loc is not None else ""
    return f"{cube} ({state.color_of(cube).value}){place}"


class _Replayer:
    """Walks the record's events and collects the frames."""

    def __init__(self, record: JSON) -> None:
        self.record = record
        self.steps = plan_steps(record.get("plan"))
        names = [node_name(i, s) for i, s in enumerate(self.steps, start=1)]
        self.nodes: list[JSON] = [{"name": ROOT_NAME, "status": "idle"}]
        self.nodes += [{"name": n, "status": "idle"} for n in names]
        scene = start_scene(record)
        self.state = WorldState.from_scene(scene) if scene is not None else None
        self.steps_done = 0
        """Steps ended so far, while the effects still follow the plan (for the picture)."""
        self.follows = self.state is not None
        self.t0: float | None = None
        self.t = 0.0
        self.running: str | None = None
        self.text = EventText()
        self.frames: list[JSON] = []

    def frame(self, text: str, step: int | None) -> None:
        state = self.state if self.follows else None
        board = {
            "held": _cube_text(state, state.held, "from") if state else None,
            "target": target_of(
                {"stack_target_loc": state.stack_target_loc} if state else {}, self.running
            ),
            "detection": _cube_text(state, state.selected, "in") if state else None,
        }
        self.frames.append(
            {
                "t": round(self.t, 3),
                "text": text,
                "step": step,
                "nodes": [dict(n) for n in self.nodes],
                "board": board,
                "picture": self.steps_done if self.follows else None,
            }
        )

    def event(self, event: JSON) -> None:
        kind = event.get("type")
        if kind not in SHOWN:
            return
        sim = event.get("sim_time")
        if isinstance(sim, int | float):
            self.t0 = float(sim) if self.t0 is None else self.t0
            self.t = float(sim) - self.t0
        step = event.get("step") if isinstance(event.get("step"), int) else None
        line = self.text("replay", event)
        if kind == "step_started" and step is not None and 0 < step < len(self.nodes):
            self.nodes[0]["status"] = "RUNNING"
            self.nodes[step]["status"] = "RUNNING"
            self.running = self.nodes[step]["name"]
        elif kind == "step_ended" and step is not None and 0 < step < len(self.nodes):
            status = ENDED.get(str(event.get("status")), "FAILURE")
            self.nodes[step]["status"] = status
            self.running = None
            self._effects(step, status)
        self.frame(line, step)

    def _effects(self, step: int, status: str) -> None:
        if not self.follows or self.state is None:
            return
        if status != "SUCCESS" or step != self.steps_done + 1:
            self.follows = False
            return
        try:
            apply_step(self.state, self.steps[step - 1])
        except LangrobotError:
            self.follows = False
            return
        self.steps_done = step

    def end(self) -> None:
        record = self.record
        status = str(record.get("status"))
        stopped = (record.get("execution") or {}).get("failure_reason") == "stopped"
        ending = "STOPPED" if stopped else "FAILURE"
        for node in self.nodes[1:]:
            if node["status"] == "RUNNING":
                node["status"] = ending
        self.nodes[0]["status"] = "SUCCESS" if status == "succeeded" else ending
        self.running = None
        self.frame(f"the run {status}: {record.get('message') or ''}".rstrip(": "), None)


def replay_of(record: JSON) -> JSON:
    """The replay of a finished run: ``{status, message, steps, frames}`` (see the module)."""
    replayer = _Replayer(record)
    replayer.frame("before the first tick", None)
    for event in record.get("events") or []:
        if isinstance(event, dict):
            replayer.event(event)
    replayer.end()
    return {
        "status": record.get("status"),
        "message": record.get("message"),
        "instruction": record.get("instruction"),
        "steps": len(replayer.steps),
        "pictures": replayer.state is not None,
        "frames": replayer.frames,
    }
