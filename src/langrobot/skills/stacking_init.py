"""StackingInit: start a colour sequence for stacking (no motion)."""

from __future__ import annotations

from py_trees.common import Status

from langrobot.skills.skill import Skill
from langrobot.world import effects
from langrobot.world.effects import FailureReason


class StackingInit(Skill):
    """Start a colour sequence for stacking (no motion): SUCCESS at once, or FAILURE."""

    skill_name = "StackingInit"
    default_reason = FailureReason.SEQUENCE_INVALID

    def tick_skill(self) -> Status:
        """Start the stacking sequence on the memory and the blackboard (one tick)."""
        effects.stacking_init(
            self.state, self.params.get("stack_color_order"), self.params.get("target_loc")
        )
        s = self.state
        self.write("color_order", [c.value for c in s.color_order or []])
        self.write("in_sequence", True)
        self.write("stack_index", s.stack_index)
        self.write("stack_target_loc", s.stack_target_loc)
        self.write("current_color_pos", None)
        self.write("picked_up", s.held is not None)
        self.write("current_color_source", None)
        self.write("stack_pick_required", False)
        self.write("stack_target_color", None)
        return Status.SUCCESS
