"""``check_cell``: the MuJoCo cell keeps the contract; a cell that breaks one rule fails it.

Each misbehaving cell below is the real MuJoCo cell with one thing done wrong on
purpose, and must fail with a message naming exactly that rule.
"""

from __future__ import annotations

import dataclasses
import random

import mujoco
import numpy as np
import pytest

from langrobot.cell.check import CHECK_SCENE, CellContractError, Rule, check_cell
from langrobot.cell.interface import CameraFrame, Operation, OpResult, OpStatus
from langrobot.cell.mjcf import DEFAULT_PARAMS, Suction
from langrobot.cell.sim import MujocoCell
from langrobot.world.scene import DEFAULT_SCENE


def test_the_mujoco_cell_passes_every_rule(cell):
    assert check_cell(cell) == list(Rule)
    # the checker leaves the cell reset to its scene, ready for use
    assert cell.scene == CHECK_SCENE and cell.time() == 0.0 and not cell.truth_moves()


@pytest.mark.parametrize(
    "variant",
    [
        {"params": dataclasses.replace(DEFAULT_PARAMS, suction=Suction.ADHESION)},
        {"render_size": (320, 240)},
    ],
    ids=["adhesion-suction", "320x240-camera"],
)
def test_other_configurations_of_the_cell_pass_too(variant):
    with MujocoCell(DEFAULT_SCENE, **variant) as other:
        assert check_cell(other) == list(Rule)


class _Wrapped(Operation):
    """An operation of the real cell seen through ``edit(result) -> result``."""

    def __init__(self, inner: Operation, edit):
        self.inner, self.edit = inner, edit

    def advance(self, sim_seconds: float) -> OpResult:
        return self.edit(self.inner.advance(sim_seconds))

    def cancel(self) -> None:
        self.inner.cancel()

    @property
    def result(self) -> OpResult:
        return self.edit(self.inner.result)


class ClockNotReset(MujocoCell):
    """reset() leaves the clock running from where the settling ended."""

    def reset(self, scene=None):
        super().reset(scene)
        self.idle(0.2)


class StartsInTheWrongPlace(MujocoCell):
    """reset() puts the first cube one grid cell further away than the scene says."""

    def reset(self, scene=None):
        super().reset(scene)
        first = self.scene.cube_specs()[0].id
        adr = self._cube_qadr[first]
        self.data.qpos[adr] += self.layout.cell_size
        mujoco.mj_forward(self.model, self.data)


class AdvanceOverruns(MujocoCell):
    """Every operation runs five budgets per advance."""

    def pick(self, x, y):
        inner = super().pick(x, y)
        op = _Wrapped(inner, lambda r: r)
        op.advance = lambda dt: inner.advance(5 * dt)
        return op


class ProximityOffByFiveCentimetres(MujocoCell):
    """The proximity sensor reads 5 cm too far."""

    def proximity(self):
        reading = super().proximity()
        return None if reading is None else reading + 0.05


class IdleIgnored(MujocoCell):
    """idle() does nothing."""

    def idle(self, sim_seconds):
        return None


class VagueFailures(MujocoCell):
    """A failed pick says only "error"."""

    def pick(self, x, y):
        def edit(r: OpResult) -> OpResult:
            return OpResult(OpStatus.FAILED, "error") if r.status is OpStatus.FAILED else r

        return _Wrapped(super().pick(x, y), edit)


class NeverSaysHolding(MujocoCell):
    """holding() is always False, whatever the sensor reads."""

    def holding(self):
        return False


class PlacesNothing(MujocoCell):
    """A place with nothing held reports success."""

    def place(self, x, y, release_z):
        inner = super().place(x, y, release_z)
        if super().holding():
            return inner
        return _Wrapped(inner, lambda r: OpResult(OpStatus.SUCCEEDED) if r.done else r)


class SuctionLeftOn(MujocoCell):
    """A successful place switches the suction back on at the end."""

    def place(self, x, y, release_z):
        def edit(r: OpResult) -> OpResult:
            if r.status is OpStatus.SUCCEEDED:
                self._vacuum = True  # the switch only: the cup is far above the cube by now
            return r

        return _Wrapped(super().place(x, y, release_z), edit)


class StaleTruth(MujocoCell):
    """truth() reports the cubes as they were at the last reset."""

    def reset(self, scene=None):
        super().reset(scene)
        self._snapshot = super().truth()

    def truth(self):
        snap = self._snapshot
        return dataclasses.replace(snap, held=self._attached)


class ForgetsMoves(MujocoCell):
    """truth_moves() is always empty."""

    def truth_moves(self):
        return []


class NoIntrinsics(MujocoCell):
    """Frames without a focal length."""

    def capture(self) -> CameraFrame:
        return dataclasses.replace(super().capture(), fx=0.0)


class WrongCameraPose(MujocoCell):
    """Frames whose camera position is 30 cm off."""

    def capture(self) -> CameraFrame:
        frame = super().capture()
        return dataclasses.replace(frame, cam_pos=frame.cam_pos + np.array([0.3, 0.0, 0.0]))


class Jitter(MujocoCell):
    """reset() nudges every cube by up to 2 mm at random: not reproducible from the seed."""

    def reset(self, scene=None):
        super().reset(scene)
        rng = random.Random()
        for adr in self._cube_qadr.values():
            self.data.qpos[adr] += rng.uniform(-0.002, 0.002)
            self.data.qpos[adr + 1] += rng.uniform(-0.002, 0.002)
        mujoco.mj_forward(self.model, self.data)


@pytest.mark.parametrize(
    ("cls", "rule", "words"),
    [
        (ClockNotReset, Rule.RESET, "after reset, not 0"),
        (StartsInTheWrongPlace, Rule.RESET, "the scene puts it at center"),
        (AdvanceOverruns, Rule.OPERATION_PROTOCOL, "advance(0.1) let"),
        (IdleIgnored, Rule.IDLE, "idle(0.5) let 0.000 s"),
        (ProximityOffByFiveCentimetres, Rule.MOVE_TOOL, "the proximity sensor reads 0.25"),
        (VagueFailures, Rule.PICK_PRECONDITIONS, "(error)"),
        (NeverSaysHolding, Rule.PICK_POSTCONDITIONS, "pick of red-1"),
        (PlacesNothing, Rule.PLACE_PRECONDITIONS, "a place with nothing held ended succeeded"),
        (SuctionLeftOn, Rule.PLACE_POSTCONDITIONS, "the suction is on after the place"),
        (StaleTruth, Rule.GROUND_TRUTH, "truth() puts it at center"),
        (ForgetsMoves, Rule.GROUND_TRUTH, "truth_moves() lists []"),
        (NoIntrinsics, Rule.CAMERA, "focal length fx is 0.0"),
        (WrongCameraPose, Rule.CAMERA, "intrinsics and pose put its top"),
        (Jitter, Rule.SAME_SEED_SAME_ROLLOUT, "rollouts of the same seed"),
    ],
    ids=lambda v: v.__name__ if isinstance(v, type) else None,
)
def test_a_cell_breaking_one_rule_fails_with_that_rule(cls, rule, words):
    with cls(DEFAULT_SCENE) as bad, pytest.raises(CellContractError) as err:
        check_cell(bad)
    assert err.value.rule is rule, str(err.value)
    assert f"rule {rule.value!r} broken" in str(err.value)
    assert words in str(err.value)


def test_something_that_is_not_a_cell_is_refused():
    class Blind:
        """Not a Cell at all."""

    with pytest.raises(CellContractError, match="Blind is not a Cell") as err:
        check_cell(Blind())  # type: ignore[arg-type]
    assert err.value.rule is Rule.RESET


def test_the_cell_the_pipeline_builds_passes():
    from langrobot.pipeline import default_executor

    executor = default_executor(None)
    try:
        assert check_cell(executor.cell) == list(Rule)
    finally:
        executor.cell.close()
