"""PickUpCube: travel, guarded descent, suction, lift, sensor check; retries after a rescan."""

from __future__ import annotations

from py_trees.common import Status

from langrobot.cell.interface import OpStatus
from langrobot.skills.perceive import cube_xyz
from langrobot.skills.skill import Phase, Skill
from langrobot.world import effects
from langrobot.world.effects import FailureReason, SkillFailure


class PickUpCube(Skill):
    """Pick the targeted cube: travel, guarded descent, suction, lift, sensor check.

    RUNNING while the arm moves; SUCCESS when the proximity sensor confirms the
    cube on the cup; FAILURE ``pick_failed`` when no cube is targeted, one is
    already held, or the cube did not attach (after the bounded retries: rescan,
    select the same colour in the same zone, pick again).
    """

    skill_name = "PickUpCube"
    default_reason = FailureReason.PICK_FAILED

    def start(self) -> None:
        """Forget the attempts of an earlier run."""
        self.attempts = 0
        self._retarget: list[float] | None = None
        self._last_reason = ""

    def tick_skill(self) -> Status:
        """Pick at the selected position; on a failed pick, rescan and pick the same colour again."""
        if self.phase == Phase.RESCAN and not self.tick_rescan():
            return Status.RUNNING
        if self.phase == Phase.RESELECT:
            search = self.ctx.last_search or {}
            try:
                cube = effects.targeted_search(self.state, search.get("color"), search.get("zone"))
            except SkillFailure as exc:
                return self.fail(
                    FailureReason.PICK_FAILED,
                    f"{self._last_reason}; after a rescan: {exc}",
                )
            self.ctx.last_search = {**search, "cube": cube}
            self._retarget = cube_xyz(self.state, cube)
            self.phase = Phase.START
        if self.phase == Phase.START:
            if self.state.held is not None or self.ctx.cell.holding():
                held = self.state.held or "a cube"
                return self.fail(
                    FailureReason.PICK_FAILED, f"the tool already holds {held}; place it first"
                )
            if self.state.selected is None:
                return self.fail(
                    FailureReason.PICK_FAILED,
                    "no cube is selected: a TargetedSearch must come first",
                )
            target = self.read("current_color_pos")
            xyz = self._retarget or (target[1] if target else None)
            if not xyz:
                return self.fail(FailureReason.PICK_FAILED, "current_color_pos is empty")
            x, y = float(xyz[0]), float(xyz[1])
            self.op = self.ctx.cell.pick(x, y)
            self.phase = Phase.PICK
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        if result.status is OpStatus.SUCCEEDED and self.ctx.cell.holding():
            return self.picked()
        reason = result.reason or "the proximity sensor does not see a cube on the cup"
        self._last_reason = f"pick of {self.state.selected} failed: {reason}"
        if self.ctx.cell.vacuum() and not self.ctx.cell.holding():
            self.ctx.cell.set_vacuum(False)
        policy = self.ctx.recovery
        if policy.enabled and self.attempts < policy.pick_retries:
            self.attempts += 1
            self.ctx.record_recovery(
                "retry_pick",
                self.index,
                self.skill_name,
                attempt=self.attempts,
                cube=self.state.selected,
                problem=reason,
            )
            self.extend_budget(self.spec.time_limit_s)
            self.begin_rescan(then=Phase.RESELECT)
            return Status.RUNNING
        return self.fail(FailureReason.PICK_FAILED, self._last_reason)

    def picked(self) -> Status:
        """After the sensor confirmed the cube: update the memory and the pickup history."""
        cube = self.state.selected
        source = self.state.location_of(cube)
        xyz = cube_xyz(self.state, cube)
        effects.pick(self.state)
        entry = {
            "cube": cube,
            "color": self.state.color_of(cube).value,
            "from": source.value if source else None,
            "pos": xyz,
            "sim_time": round(self.ctx.cell.time(), 3),
        }
        history = list(self.read("pickup_history") or [])
        history.append(entry)
        self.ctx.pickup_history.append(entry)
        self.write("pickup_history", history)
        self.write("picked_up", True)
        self.write_map()
        return Status.SUCCESS
