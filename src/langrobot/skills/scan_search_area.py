"""ScanSearchArea: the arm out of view, then the overhead camera until something is seen."""

from __future__ import annotations

from typing import Any

from py_trees.common import Status

from langrobot.cell.interface import OpStatus
from langrobot.skills.perceive import perceive, scene_map_json
from langrobot.skills.skill import Phase, Skill
from langrobot.world import effects
from langrobot.world.effects import FailureReason
from langrobot.world.locations import Color, parse_color


def _colors(value: Any) -> list[Color] | None:
    if value is None:
        return None
    items = [value] if isinstance(value, str) else list(value)
    return [parse_color(c) for c in items]


class ScanSearchArea(Skill):
    """Scan the work area with the overhead camera and rebuild the scene map.

    The arm first moves home (out of the camera's view): RUNNING. Then every tick
    takes an image and runs perception; SUCCESS once something is detected,
    RUNNING while nothing is (simulated time passes), FAILURE
    ``nothing_detected`` at the time limit.
    """

    skill_name = "ScanSearchArea"
    default_reason = FailureReason.NOTHING_DETECTED

    def start(self) -> None:
        """Send the arm home, out of the camera's view."""
        self.op = self.ctx.cell.go_home()
        self.phase = Phase.HOME

    def tick_skill(self) -> Status:
        """RUNNING while the arm moves home; then scan once per tick until something is seen."""
        if self.phase == Phase.HOME:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            if result.status is OpStatus.FAILED:
                return self.fail(
                    FailureReason.NOTHING_DETECTED,
                    f"could not move the arm out of the camera's view: {result.reason}",
                )
            self.phase = Phase.LOOK
        outcome = perceive(self.ctx)
        if outcome.detected <= 0:
            self.ctx.cell.idle(self.ctx.tick_seconds)
            return Status.RUNNING
        effects.scan(self.state)
        colors = _colors(self.params.get("colors"))
        sm = scene_map_json(self.ctx.memory, colors)
        self.write("scene_map", sm["scene_map"])
        self.write("plane_pos", sm["plane_pos"])
        self.write("color_pos_dict", sm["color_pos_dict"])
        self.write("current_color_pos", None)
        self.write("stack_target_color", None)
        self.write("stack_pick_required", False)
        self.ctx.emit(
            {
                "type": "scan",
                "step": self.index,
                "detected": outcome.detected,
                "discrepancies": outcome.discrepancies,
            }
        )
        return Status.SUCCESS

    def timeout_reason(self) -> FailureReason:
        """Nothing seen within the limit is ``nothing_detected`` (Table 1), not a timeout."""
        return FailureReason.NOTHING_DETECTED

    def timeout_message(self) -> str:
        """Nothing was detected within the scan's limit."""
        return f"nothing was detected within the scan's time limit of {self._budget:g} s"
