"""StackingAdvance: move the stacking sequence to its next colour (no motion)."""

from __future__ import annotations

from py_trees.common import Status

from langrobot.skills.skill import Skill
from langrobot.world import effects
from langrobot.world.effects import FailureReason, SkillFailure


class StackingAdvance(Skill):
    """Advance the stacking sequence pointer: SUCCESS, or FAILURE without a sequence."""

    skill_name = "StackingAdvance"
    default_reason = FailureReason.SEQUENCE_INVALID

    def tick_skill(self) -> Status:
        """Move the stacking sequence to its next colour (one tick)."""
        if not self.read("in_sequence") or self.read("color_order") is None:
            raise SkillFailure(
                FailureReason.SEQUENCE_INVALID, "StackingAdvance needs a StackingInit first"
            )
        effects.stacking_advance(self.state)
        self.write("stack_index", self.state.stack_index)
        return Status.SUCCESS
