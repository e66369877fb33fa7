"""PlaceCube: carry and put down the held cube, check the place, recover from a drop or a fall."""

from __future__ import annotations

from py_trees.common import Status

from langrobot.cell.interface import OpStatus
from langrobot.errors import LangrobotError
from langrobot.skills.context import JSON
from langrobot.skills.perceive import cube_xyz, perceive
from langrobot.skills.place_check import (
    PROBE_CLEARANCE,
    PROBE_TOLERANCE,
    adopt_dropped,
    describe_check,
    destination_piles,
    find_dropped,
    find_fallen,
)
from langrobot.skills.skill import Phase, Skill
from langrobot.world import effects
from langrobot.world.effects import FailureReason
from langrobot.world.locations import Color, Location
from langrobot.world.state import Pile

CHECK_PHASES = frozenset({Phase.PROBE, Phase.CHECK_HOME, Phase.REBUILD_PICK, Phase.REBUILD_PLACE})
"""PlaceCube phases of the check after a place and of the rebuild."""


class PlaceCube(Skill):
    """Place the held cube at ``target_loc`` (or the active StackingInit target), then check it.

    RUNNING while the cube is carried, put down and checked; SUCCESS once it is
    released and the check confirms it; FAILURE ``place_invalid`` when nothing
    is held or the destination is unknown or full. A cube dropped in transport
    is, with recovery on, found again by a rescan where it fell (same colour
    only) and picked again; otherwise the step fails with ``dropped``.

    The check after the release (perception, never ground truth): the
    proximity sensor, held just above where the placed cube's top must be,
    must see that top; then the arm moves out of view and a scan must show the
    destination's pile exactly as the world model says (on a plate: one pile
    with those colours bottom -> top). On a mismatch, with recovery on, the
    missing part of the pile is rebuilt: each missing cube, bottom first, is
    found where it fell (a cube of its colour that appeared since the place),
    picked and put back, and the check runs again (at most
    ``RecoveryPolicy.place_rebuilds`` cubes per step). Otherwise the step fails
    with ``place_unconfirmed`` and says what the check saw.
    """

    skill_name = "PlaceCube"
    default_reason = FailureReason.PLACE_INVALID

    def start(self) -> None:
        """Forget the drops, rebuilds and checks of an earlier run; note the piles before the place."""
        self.drops = 0
        self.rebuilds = 0
        self.dest: effects.Destination | None = None
        self._released = False
        self._drop: JSON = {}
        self._check: JSON = {}
        self._before = [(p.xy, p.top, len(p.cubes)) for p in self.state.piles if p.cubes]
        self._known = {c for p in self.state.piles for c in p.cubes}

    def tick_skill(self) -> Status:
        """Carry and put down the held cube; then check the place; recover from a drop."""
        if self.phase in CHECK_PHASES:
            return self.tick_check()
        if self.phase == Phase.RESCAN and not self.tick_rescan():
            return Status.RUNNING
        if self.phase == Phase.REFIND:
            status = self.refind()
            if status is not None:
                return status
        if self.phase == Phase.REPICK:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            if result.status is not OpStatus.SUCCEEDED or not self.ctx.cell.holding():
                return self.fail(
                    FailureReason.DROPPED,
                    f"the dropped {self._drop['color']} cube could not be picked again: "
                    f"{result.reason or 'not attached'}",
                )
            effects.pick(self.state)
            self.state.held_from = self._drop["held_from"]
            self.phase = Phase.START
        if self.phase == Phase.START:
            if self.state.held is None:
                return self.fail(
                    FailureReason.PLACE_INVALID, "nothing is held: a PickUpCube must come first"
                )
            if not self.ctx.cell.holding():
                return self.dropped()
            self.dest = effects.resolve_destination(self.state, self.params.get("target_loc"))
            layout = self.ctx.cell.layout
            release_z = layout.support_z(self.dest.location) + self.dest.level * layout.cube_size
            self.op = self.ctx.cell.place(self.dest.xy[0], self.dest.xy[1], release_z)
            self._released = False
            self.phase = Phase.TRANSPORT
        cell = self.ctx.cell
        if not self._released and not cell.vacuum():
            return self.dropped()  # the suction went off between ticks: not our release
        suction_before = cell.vacuum()
        result = self.advance()
        if suction_before and not cell.vacuum():
            self._released = True  # the place operation let go at the release height
        if not self._released and not cell.holding():
            return self.dropped()
        if not result.done:
            return Status.RUNNING
        if result.status is OpStatus.SUCCEEDED and not cell.holding():
            return self.placed()
        return self.fail(
            FailureReason.PLACE_INVALID,
            f"placing {self.state.held} at {self.dest.location.value} failed: {result.reason}",
        )

    def placed(self) -> Status:
        """After the release: update the memory and the stack history, emit ``move``, start the check."""
        cube = self.state.held
        source = self.state.held_from
        release_xy = self.dest.xy if self.dest is not None else None
        dest = effects.place(self.state, self.params.get("target_loc"))
        entry = {
            "cube": cube,
            "color": self.state.color_of(cube).value,
            "from": source.value if source else None,
            "to": dest.location.value,
            "level": dest.level,
            "on_cube": dest.on_cube,
            "pos": cube_xyz(self.state, cube),
            "target_loc": self.params.get("target_loc") or self.state.stack_target_loc,
            "sim_time": round(self.ctx.cell.time(), 3),
        }
        self.ctx.stack_history.append(entry)
        self.write("stack_history", list(self.ctx.stack_history))
        self.write("picked_up", False)
        self.write_map()
        if source != dest.location:
            self.ctx.emit(
                {
                    "type": "move",
                    "step": self.index,
                    "cube": cube,
                    "color": entry["color"],
                    "from": entry["from"],
                    "to": entry["to"],
                }
            )
        pile = self.state.pile_of(cube)
        self._check = {
            "cube": cube,
            "location": dest.location,
            "xy": release_xy or dest.xy,
            "expected": [self.state.color_of(c).value for c in pile.cubes] if pile else [],
        }
        return self.begin_check()

    # --- the check after a place, and the rebuild -------------------------------------

    def begin_check(self) -> Status:
        """Hold the proximity sensor just above where the pile's top must be."""
        check = self._check
        layout = self.ctx.cell.layout
        top_z = layout.support_z(check["location"]) + len(check["expected"]) * layout.cube_size
        check["probe_z"] = top_z + PROBE_CLEARANCE
        x, y = check["xy"]
        self.op = self.ctx.cell.move_tool(x, y, check["probe_z"])
        self.phase = Phase.PROBE
        self.extend_budget(self.ctx.registry.skill("ScanSearchArea").time_limit_s)
        return Status.RUNNING

    def tick_check(self) -> Status:
        """One tick of the check after a place (sensor probe, camera) and of a rebuild."""
        if self.phase == Phase.PROBE:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            reading = self.ctx.cell.proximity() if result.status is OpStatus.SUCCEEDED else None
            self._check["sensor"] = reading
            self.op = self.ctx.cell.go_home()
            self.phase = Phase.CHECK_HOME
            return Status.RUNNING
        if self.phase == Phase.CHECK_HOME:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            try:
                perceive(self.ctx)
            except LangrobotError as exc:
                return self.fail(
                    FailureReason.PLACE_UNCONFIRMED,
                    f"the check after placing {self._check['cube']} could not read the scene: {exc}",
                )
            self.write_map()
            return self.judge()
        if self.phase == Phase.REBUILD_PICK:
            result = self.advance()
            if not result.done:
                return Status.RUNNING
            if result.status is not OpStatus.SUCCEEDED or not self.ctx.cell.holding():
                if self.ctx.cell.vacuum():
                    self.ctx.cell.set_vacuum(False)
                why = (
                    f"rebuilding the {self._check['location'].value} pile: the fallen "
                    f"{self._rebuild['color']} cube could not be picked: "
                    f"{result.reason or 'not attached'}"
                )
                self.state.selected = None
                if self.rebuilds >= self.ctx.recovery.place_rebuilds:
                    return self.fail(FailureReason.PLACE_UNCONFIRMED, why)
                # look again: the next check finds the cube where it lies now and retries
                self._check["sensor"] = None
                self._check["pick_failed"] = why
                self.op = self.ctx.cell.go_home()
                self.phase = Phase.CHECK_HOME
                self.extend_budget(self.ctx.registry.skill("ScanSearchArea").time_limit_s)
                return Status.RUNNING
            pile = self.state.pile_of(self._rebuild["cube"])
            effects.pick(self.state)
            if pile is not None and not pile.cubes and pile is not self._rebuild["main"]:
                self.state.piles.remove(pile)
            self.op = self.ctx.cell.place(*self._rebuild["xy"], self._rebuild["release_z"])
            self.phase = Phase.REBUILD_PLACE
            return Status.RUNNING
        assert self.phase == Phase.REBUILD_PLACE
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        cube = self.state.held
        if result.status is OpStatus.SUCCEEDED and not self.ctx.cell.holding():
            main = self._rebuild["main"]
            if main is None:
                main = Pile(self._check["location"], self._rebuild["xy"])
                self.state.piles.append(main)
            main.cubes.append(cube)
            self.state.held, self.state.held_from, self.state.selected = None, None, None
        else:
            if self.ctx.cell.vacuum():
                self.ctx.cell.set_vacuum(False)
            self.state.held, self.state.held_from = None, None  # the next scan finds it
        self.write("picked_up", False)
        self._check["xy"] = self._rebuild["xy"]
        return self.begin_check()

    def judge(self) -> Status:
        """Compare the sensor reading and the fresh scan with the world model's pile."""
        check = self._check
        loc: Location = check["location"]
        expected: list[str] = check["expected"]
        main, others = destination_piles(self.state, loc, check["xy"], expected)
        actual = [self.state.color_of(c).value for c in main.cubes] if main else []
        reading = check["sensor"]
        sensor_ok = reading is not None and abs(reading - PROBE_CLEARANCE) <= PROBE_TOLERANCE
        if check.pop("pick_failed", None) is not None and actual == expected and not others:
            sensor_ok = True  # no probe after a failed rebuild pick; the camera decides
        camera_ok = actual == expected and not others
        self.ctx.emit(
            {
                "type": "place_check",
                "step": self.index,
                "cube": check["cube"],
                "location": loc.value,
                "expected": expected,
                "seen": actual,
                "beside": [[self.state.color_of(c).value for c in p.cubes] for p in others],
                "sensor_m": None if reading is None else round(reading, 4),
                "ok": sensor_ok and camera_ok,
            }
        )
        if sensor_ok and camera_ok:
            return Status.SUCCESS
        what = describe_check(loc, expected, actual, others, self.state, reading, sensor_ok)
        policy = self.ctx.recovery
        if not policy.enabled:
            return self.fail(FailureReason.PLACE_UNCONFIRMED, what)
        if actual != expected[: len(actual)]:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED, f"{what}; a wrong cube is in the pile"
            )
        missing = expected[len(actual) :]
        if not missing:
            return self.fail(FailureReason.PLACE_UNCONFIRMED, what)
        if self.rebuilds >= policy.place_rebuilds:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED,
                f"{what}; {self.rebuilds} cube(s) were put back already",
            )
        color = Color(missing[0])
        found = find_fallen(
            self.state, color, self._before, self._known, exclude=main, near=check["xy"]
        )
        if found is None:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED,
                f"{what}; no {color.value} cube that fell is in view to put back",
            )
        cube, pile = found
        self.rebuilds += 1
        layout = self.ctx.cell.layout
        height = len(main.cubes) if main else 0
        xy = main.xy if main else check["xy"]
        self._rebuild = {
            "cube": cube,
            "color": color.value,
            "main": main,
            "xy": (float(xy[0]), float(xy[1])),
            "release_z": layout.support_z(loc) + height * layout.cube_size,
        }
        self.ctx.record_recovery(
            "rebuild_stack",
            self.index,
            self.skill_name,
            location=loc.value,
            expected=expected,
            seen=actual,
            cube=cube,
            color=color.value,
            found_at=pile.location.value,
            problem=what,
        )
        self.extend_budget(
            self.spec.time_limit_s + self.ctx.registry.skill("PickUpCube").time_limit_s
        )
        self.state.selected = cube
        self.op = self.ctx.cell.pick(*pile.xy)
        self.phase = Phase.REBUILD_PICK
        return Status.RUNNING

    # --- drop recovery ------------------------------------------------------------------

    def dropped(self) -> Status:
        """The cube left the cup in transport: rescan to find it, or fail ``dropped``."""
        if self.op is not None and not self.op.result.done:
            self.op.cancel()
        if self.ctx.cell.vacuum():
            self.ctx.cell.set_vacuum(False)  # a new pick must switch the suction on again
        cube = self.state.held
        color = self.state.color_of(cube)
        policy = self.ctx.recovery
        if not policy.enabled or self.drops >= policy.drop_recoveries:
            # the memory no longer knows where the cube is: the next scan finds it
            self.state.held, self.state.held_from = None, None
            self.write("picked_up", False)
            return self.fail(
                FailureReason.DROPPED,
                f"{cube} ({color.value}) fell off the suction cup in transport"
                + ("" if not policy.enabled else f" {self.drops + 1} times"),
            )
        self.drops += 1
        self._drop = {
            "cube": cube,
            "color": color.value,
            "held_from": self.state.held_from,
            "before": [(p.xy, p.top) for p in self.state.piles if p.cubes],
            "known": {c for p in self.state.piles for c in p.cubes},
        }
        self.ctx.record_recovery(
            "dropped", self.index, self.skill_name, cube=cube, color=color.value, attempt=self.drops
        )
        self.extend_budget(
            self.spec.time_limit_s + self.ctx.registry.skill("PickUpCube").time_limit_s
        )
        self.begin_rescan(then=Phase.REFIND)
        return Status.RUNNING

    def refind(self) -> Status | None:
        """Find the dropped cube in the fresh scan (same colour, where it fell) and pick it."""
        drop = self._drop
        found = find_dropped(
            self.state, drop["cube"], Color(drop["color"]), drop["before"], drop["known"]
        )
        if found is None:
            self.state.held, self.state.held_from = None, None
            self.write("picked_up", False)
            return self.fail(
                FailureReason.DROPPED,
                f"{drop['cube']} ({drop['color']}) fell off the suction cup and a rescan did not "
                "find a cube of that colour where it fell",
            )
        cube, pile = found
        adopt_dropped(self.state, drop["cube"], cube, pile)
        self.ctx.recoveries[-1]["found_at"] = pile.location.value
        x, y = pile.xy
        self.op = self.ctx.cell.pick(x, y)
        self.phase = Phase.REPICK
        return None
