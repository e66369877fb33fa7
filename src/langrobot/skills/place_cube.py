"""PlaceCube: carry and put down the held cube, check the place, recover from a drop or a fall.

The skill runs as a chain of named steps, one per :class:`Phase`
(:data:`PlaceCube.steps`). A tick runs the current phase's step; a step returns
a status to end the tick, or None when it has moved to the next phase and that
phase's step should run in the same tick. The phases, in the order a place
goes through them:

- ``START`` (:meth:`PlaceCube.set_off`): resolve the destination, start the
  place operation;
- ``TRANSPORT`` (:meth:`PlaceCube.carry`): carry and release; a drop on the way
  goes to :meth:`PlaceCube.dropped`;
- ``PROBE`` (:meth:`PlaceCube.probe`) and ``CHECK_HOME``
  (:meth:`PlaceCube.look`): the check after the release, by the proximity
  sensor and then the camera, judged by :meth:`PlaceCube.judge`;
- ``REBUILD_PICK`` (:meth:`PlaceCube.pick_fallen`) and ``REBUILD_PLACE``
  (:meth:`PlaceCube.put_back`): a cube that fell off the pile is put back, then
  the check runs again;
- ``RESCAN``, ``REFIND`` (:meth:`PlaceCube.refind`) and ``REPICK``
  (:meth:`PlaceCube.repick`): after a drop, find the cube where it fell and pick
  it again, then set off once more.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

from py_trees.common import Status

from langrobot.cell.interface import OpResult, OpStatus
from langrobot.errors import LangrobotError
from langrobot.skills.perceive import cube_xyz, perceive
from langrobot.skills.place_check import (
    PROBE_CLEARANCE,
    PlaceCheck,
    Sight,
    adopt_dropped,
    describe_check,
    find_dropped,
    find_fallen,
    rebuild_refusal,
    sight,
)
from langrobot.skills.skill import Phase, Skill
from langrobot.world import effects
from langrobot.world.effects import FailureReason
from langrobot.world.locations import Color, Location
from langrobot.world.state import Pile


@dataclass(frozen=True)
class Drop:
    """A cube that fell off the cup in transport, and the memory's piles when it fell."""

    cube: str
    color: str
    held_from: Location | None
    """Where the cube had been picked (it keeps that origin when picked again)."""
    before: list[tuple[tuple[float, float], str | None]]
    """Every non-empty pile's position and top cube at the drop."""
    known: set[str]
    """The cubes the memory knew at the drop."""


@dataclass(frozen=True)
class Rebuild:
    """A fallen cube being put back on the destination pile."""

    cube: str
    color: str
    main: Pile | None
    """The pile it goes back on (None: nothing is left there; a new pile is made)."""
    xy: tuple[float, float]
    release_z: float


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
        self._drop: Drop | None = None
        self._check: PlaceCheck | None = None
        self._rebuild: Rebuild | None = None
        self._before = [(p.xy, p.top, len(p.cubes)) for p in self.state.piles if p.cubes]
        self._known = {c for p in self.state.piles for c in p.cubes}

    def tick_skill(self) -> Status:
        """Run the current phase's step, and the next one's while a step hands over."""
        while True:
            status = self.steps[self.phase](self)
            if status is not None:
                return status

    @property
    def check(self) -> PlaceCheck:
        """The check of the last release (set once the cube is placed)."""
        assert self._check is not None, "PlaceCube has not placed its cube yet"
        return self._check

    # --- carrying and putting down ------------------------------------------------------

    def set_off(self) -> Status | None:
        """START: resolve the destination and start carrying the held cube there."""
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
        return None

    def carry(self) -> Status:
        """TRANSPORT: one tick of the place operation; a cube lost before the release is a drop."""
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
        assert self.dest is not None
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
        self._check = PlaceCheck(
            cube=cube,
            location=dest.location,
            xy=release_xy or dest.xy,
            expected=[self.state.color_of(c).value for c in pile.cubes] if pile else [],
        )
        return self.begin_check()

    # --- the check after a place ----------------------------------------------------------

    def begin_check(self) -> Status:
        """Hold the proximity sensor just above where the pile's top must be."""
        check = self.check
        layout = self.ctx.cell.layout
        top_z = layout.support_z(check.location) + len(check.expected) * layout.cube_size
        x, y = check.xy
        self.op = self.ctx.cell.move_tool(x, y, top_z + PROBE_CLEARANCE)
        self.phase = Phase.PROBE
        self.extend_budget(self.ctx.registry.skill("ScanSearchArea").time_limit_s)
        return Status.RUNNING

    def probe(self) -> Status:
        """PROBE: once the cup is above the pile, read the sensor, then move out of view."""
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        reading = self.ctx.cell.proximity() if result.status is OpStatus.SUCCEEDED else None
        self.check.sensor = reading
        self.op = self.ctx.cell.go_home()
        self.phase = Phase.CHECK_HOME
        return Status.RUNNING

    def look(self) -> Status:
        """CHECK_HOME: once the arm is out of view, scan and judge the place."""
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        try:
            perceive(self.ctx)
        except LangrobotError as exc:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED,
                f"the check after placing {self.check.cube} could not read the scene: {exc}",
            )
        self.write_map()
        return self.judge()

    def judge(self) -> Status:
        """SUCCESS when the sensor and the scan agree with the world model; else rebuild or fail."""
        check = self.check
        after_failed_pick = check.pick_failed is not None
        check.pick_failed = None
        seen = sight(self.state, check, after_failed_pick=after_failed_pick)
        self.emit_check(seen)
        if seen.ok:
            return Status.SUCCESS
        what = describe_check(
            check.location,
            check.expected,
            seen.actual,
            seen.others,
            self.state,
            check.sensor,
            seen.sensor_ok,
        )
        refusal = rebuild_refusal(what, seen, check.expected, self.rebuilds, self.ctx.recovery)
        if refusal is not None:
            return self.fail(FailureReason.PLACE_UNCONFIRMED, refusal)
        color = Color(check.expected[len(seen.actual)])
        found = find_fallen(
            self.state, color, self._before, self._known, exclude=seen.main, near=check.xy
        )
        if found is None:
            return self.fail(
                FailureReason.PLACE_UNCONFIRMED,
                f"{what}; no {color.value} cube that fell is in view to put back",
            )
        cube, pile = found
        return self.begin_rebuild(seen, color, cube, pile, what)

    def emit_check(self, seen: Sight) -> None:
        """The ``place_check`` event: what the check expected and what it saw."""
        check = self.check
        self.ctx.emit(
            {
                "type": "place_check",
                "step": self.index,
                "cube": check.cube,
                "location": check.location.value,
                "expected": check.expected,
                "seen": seen.actual,
                "beside": [[self.state.color_of(c).value for c in p.cubes] for p in seen.others],
                "sensor_m": None if check.sensor is None else round(check.sensor, 4),
                "ok": seen.ok,
            }
        )

    # --- the rebuild: a cube that fell off the pile is put back -----------------------------

    def begin_rebuild(self, seen: Sight, color: Color, cube: str, pile: Pile, what: str) -> Status:
        """Record the ``rebuild_stack`` recovery and start picking the fallen ``cube`` off ``pile``."""
        check = self.check
        main = seen.main
        self.rebuilds += 1
        layout = self.ctx.cell.layout
        height = len(main.cubes) if main else 0
        xy = main.xy if main else check.xy
        self._rebuild = Rebuild(
            cube=cube,
            color=color.value,
            main=main,
            xy=(float(xy[0]), float(xy[1])),
            release_z=layout.support_z(check.location) + height * layout.cube_size,
        )
        self.ctx.record_recovery(
            "rebuild_stack",
            self.index,
            self.skill_name,
            location=check.location.value,
            expected=check.expected,
            seen=seen.actual,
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

    def pick_fallen(self) -> Status:
        """REBUILD_PICK: once the fallen cube is on the cup, carry it back to the pile."""
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        if result.status is not OpStatus.SUCCEEDED or not self.ctx.cell.holding():
            return self.fallen_pick_failed(result)
        rebuild = self._rebuild
        assert rebuild is not None
        pile = self.state.pile_of(rebuild.cube)
        effects.pick(self.state)
        if pile is not None and not pile.cubes and pile is not rebuild.main:
            self.state.piles.remove(pile)
        self.op = self.ctx.cell.place(*rebuild.xy, rebuild.release_z)
        self.phase = Phase.REBUILD_PLACE
        return Status.RUNNING

    def fallen_pick_failed(self, result: OpResult) -> Status:
        """The fallen cube could not be picked: fail, or look again and retry from the check."""
        if self.ctx.cell.vacuum():
            self.ctx.cell.set_vacuum(False)
        assert self._rebuild is not None
        why = (
            f"rebuilding the {self.check.location.value} pile: the fallen "
            f"{self._rebuild.color} cube could not be picked: "
            f"{result.reason or 'not attached'}"
        )
        self.state.selected = None
        if self.rebuilds >= self.ctx.recovery.place_rebuilds:
            return self.fail(FailureReason.PLACE_UNCONFIRMED, why)
        # look again: the next check finds the cube where it lies now and retries
        self.check.sensor = None
        self.check.pick_failed = why
        self.op = self.ctx.cell.go_home()
        self.phase = Phase.CHECK_HOME
        self.extend_budget(self.ctx.registry.skill("ScanSearchArea").time_limit_s)
        return Status.RUNNING

    def put_back(self) -> Status:
        """REBUILD_PLACE: once released, the cube is on the pile again (or lost); check again."""
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        rebuild = self._rebuild
        assert rebuild is not None
        cube = self.state.held
        if result.status is OpStatus.SUCCEEDED and not self.ctx.cell.holding():
            main = rebuild.main
            if main is None:
                main = Pile(self.check.location, rebuild.xy)
                self.state.piles.append(main)
            main.cubes.append(cube)
            self.state.held, self.state.held_from, self.state.selected = None, None, None
        else:
            if self.ctx.cell.vacuum():
                self.ctx.cell.set_vacuum(False)
            self.state.held, self.state.held_from = None, None  # the next scan finds it
        self.write("picked_up", False)
        self.check.xy = rebuild.xy
        return self.begin_check()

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
        self._drop = Drop(
            cube=cube,
            color=color.value,
            held_from=self.state.held_from,
            before=[(p.xy, p.top) for p in self.state.piles if p.cubes],
            known={c for p in self.state.piles for c in p.cubes},
        )
        self.ctx.record_recovery(
            "dropped", self.index, self.skill_name, cube=cube, color=color.value, attempt=self.drops
        )
        self.extend_budget(
            self.spec.time_limit_s + self.ctx.registry.skill("PickUpCube").time_limit_s
        )
        self.begin_rescan(then=Phase.REFIND)
        return Status.RUNNING

    def rescan(self) -> Status | None:
        """RESCAN: the arm moves out of view, then the camera looks again (then REFIND)."""
        return None if self.tick_rescan() else Status.RUNNING

    def refind(self) -> Status | None:
        """REFIND: find the dropped cube in the fresh scan (same colour, where it fell) and pick it."""
        drop = self._drop
        assert drop is not None
        found = find_dropped(self.state, drop.cube, Color(drop.color), drop.before, drop.known)
        if found is None:
            self.state.held, self.state.held_from = None, None
            self.write("picked_up", False)
            return self.fail(
                FailureReason.DROPPED,
                f"{drop.cube} ({drop.color}) fell off the suction cup and a rescan did not "
                "find a cube of that colour where it fell",
            )
        cube, pile = found
        adopt_dropped(self.state, drop.cube, cube, pile)
        self.ctx.recoveries[-1]["found_at"] = pile.location.value
        x, y = pile.xy
        self.op = self.ctx.cell.pick(x, y)
        self.phase = Phase.REPICK
        return None

    def repick(self) -> Status | None:
        """REPICK: once the dropped cube is on the cup again, set off once more."""
        result = self.advance()
        if not result.done:
            return Status.RUNNING
        drop = self._drop
        assert drop is not None
        if result.status is not OpStatus.SUCCEEDED or not self.ctx.cell.holding():
            return self.fail(
                FailureReason.DROPPED,
                f"the dropped {drop.color} cube could not be picked again: "
                f"{result.reason or 'not attached'}",
            )
        effects.pick(self.state)
        self.state.held_from = drop.held_from
        self.phase = Phase.START
        return None

    steps: ClassVar[dict[Phase, Callable[[PlaceCube], Status | None]]] = {
        Phase.START: set_off,
        Phase.TRANSPORT: carry,
        Phase.PROBE: probe,
        Phase.CHECK_HOME: look,
        Phase.REBUILD_PICK: pick_fallen,
        Phase.REBUILD_PLACE: put_back,
        Phase.RESCAN: rescan,
        Phase.REFIND: refind,
        Phase.REPICK: repick,
    }
    """The step each phase runs; :meth:`tick_skill` dispatches on it."""
