"""TargetedSearch: select the next cube to pick on the memory, by colour and zone."""

from __future__ import annotations

from py_trees.common import Status

from langrobot.skills.perceive import cube_xyz, source_of
from langrobot.skills.skill import Phase, Skill
from langrobot.world import effects
from langrobot.world.effects import FailureReason, SkillFailure


class TargetedSearch(Skill):
    """Select the next cube to pick from the scene map (by colour and zone).

    SUCCESS: a pickable cube matches (``current_color_pos``). With recovery on, a
    search that finds nothing rescans once (RUNNING while the arm moves out of
    view) before it fails with ``target_not_found``. If nothing was ever
    perceived, it scans first: no position is used before a scan.
    """

    skill_name = "TargetedSearch"
    default_reason = FailureReason.TARGET_NOT_FOUND

    def start(self) -> None:
        """Select at once if the cell has been scanned, else scan first."""
        self.rescans = 0
        self.phase = Phase.SELECT if self.ctx.memory.perceived else Phase.FIRST_SCAN

    def tick_skill(self) -> Status:
        """Select the target with the world model's rule; rescan once if none is found."""
        if self.phase == Phase.FIRST_SCAN:
            self.ctx.emit({"type": "scan", "step": self.index, "why": "no scan yet"})
            self.begin_rescan(then=Phase.SELECT)
        if self.phase == Phase.RESCAN and not self.tick_rescan():
            return Status.RUNNING
        color = self.params.get("target_color")
        zone = self.params.get("zone")
        try:
            cube = effects.targeted_search(self.state, color, zone)
        except SkillFailure as exc:
            policy = self.ctx.recovery
            if (
                exc.reason is FailureReason.TARGET_NOT_FOUND
                and policy.enabled
                and self.rescans < policy.search_rescans
            ):
                self.rescans += 1
                self.ctx.record_recovery(
                    "rescan_search", self.index, self.skill_name, problem=str(exc)
                )
                self.begin_rescan(then=Phase.SELECT)
                return Status.RUNNING
            raise
        self.ctx.last_search = {
            "color": self.state.color_of(cube).value,
            "zone": zone,
            "cube": cube,
            "location": self.state.location_of(cube).value,
        }
        self.write(
            "current_color_pos", [self.state.color_of(cube).value, cube_xyz(self.state, cube)]
        )
        self.write("current_color_source", source_of(self.state, cube))
        return Status.SUCCESS
