"""What the layers above may use of a robot cell: operations, camera frames, the cell.

Skills drive the arm only through this interface, so that another backend
(CoppeliaSim, a real robot) can replace the MuJoCo cell. Nothing here imports
MuJoCo. An :class:`Operation` is one multi-step arm action (pick, place, go
home) that the caller advances tick by tick; simulated time only passes while
the caller advances an operation or calls :meth:`Cell.idle`.

Ground truth is a separate contract, :class:`GroundTruth`: where every cube
really is, what rests on what, what the tool holds. Only a simulator can
offer it; the executor uses it for the run record (``final``, ``moves``,
``loose_cubes``) and to hold ``succeeded`` to the plan's prediction. Skills
never read it: a robot cannot see ground truth.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from enum import Enum
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from langrobot.world.layout import CellLayout
from langrobot.world.scene import SceneSpec


class OpStatus(Enum):
    """State of an :class:`Operation` after a call to :meth:`Operation.advance`."""

    RUNNING = "running"
    """The operation has not finished yet; call ``advance`` again."""
    SUCCEEDED = "succeeded"
    """The operation finished and its sensor check passed."""
    FAILED = "failed"
    """The operation stopped without reaching its goal; ``OpResult.reason`` says why."""


# --- the documented operation outcomes (reasons of FAILED results, notes on success) ---

NOTHING_SENSED = "nothing sensed under the cup"
"""Pick failure: the sensor found no cube top below the cup."""
NOT_ATTACHED = "cube not attached after lift"
"""Pick failure: after the lift the sensor no longer sees a cube against the cup."""
ALREADY_HOLDING = "already holding a cube"
"""Pick failure: the sensor sees a cube on the cup before the pick starts."""
NOT_HOLDING = "no cube held"
"""Place failure: the sensor sees no cube on the cup at the start."""
STILL_ATTACHED = "cube still attached after release"
"""Place failure: the cube did not stay behind after the suction went off."""
LOST = "cube lost during transport"
"""Place failure: the sensor no longer sees the cube on the cup when above the target."""
BLOCKED = "blocked above the release height"
"""Place note (on success): the held cube touched something before the release height
and was released there."""
CANCELLED = "cancelled"
"""Failure reason of a cancelled operation."""

PICK_FAILURES: tuple[str, ...] = (NOTHING_SENSED, NOT_ATTACHED, ALREADY_HOLDING, CANCELLED)
"""The documented reasons a :meth:`Cell.pick` operation fails with (an unreachable
target fails with the backend's own message)."""
PLACE_FAILURES: tuple[str, ...] = (NOT_HOLDING, LOST, STILL_ATTACHED, CANCELLED)
"""The documented reasons a :meth:`Cell.place` operation fails with (an unreachable
target fails with the backend's own message)."""


@dataclass(frozen=True)
class OpResult:
    """Outcome of one ``advance`` call: the status and, for failures, a reason.

    A SUCCEEDED result may carry a note in ``reason`` (e.g. a place that met an
    obstacle above the release height and let go there).
    """

    status: OpStatus
    reason: str | None = None

    @property
    def done(self) -> bool:
        """True once the operation has ended (succeeded or failed)."""
        return self.status is not OpStatus.RUNNING


class Operation(ABC):
    """One multi-step arm action, advanced by the caller (a BT skill) tick by tick."""

    @abstractmethod
    def advance(self, sim_seconds: float) -> OpResult:
        """Step physics for up to ``sim_seconds`` of simulated time.

        Returns early, as soon as the operation has finished. Calling it again
        after the end returns the final result without stepping.
        """

    @abstractmethod
    def cancel(self) -> None:
        """Stop the arm where it is; the vacuum stays as it is. The result becomes FAILED."""

    @property
    @abstractmethod
    def result(self) -> OpResult:
        """The latest result (RUNNING before the first ``advance``)."""


@dataclass(frozen=True)
class CameraFrame:
    """One overhead camera image with depth and the camera's calibration.

    Pixel ``(u, v)`` is column ``u``, row ``v`` of the arrays (row 0 is the image
    top, which faces +x, the far side of the table; column 0 faces +y). The
    principal point uses pixel-index coordinates: the centre of the image is
    ``((W - 1) / 2, (H - 1) / 2)``.
    """

    rgb: np.ndarray
    """(H, W, 3) uint8 colour image."""
    depth: np.ndarray
    """(H, W) float32 depth in metres along the optical axis (not along the ray)."""
    fx: float
    """Focal length in pixels, horizontal."""
    fy: float
    """Focal length in pixels, vertical."""
    cx: float
    """Principal point, column (pixel index coordinates)."""
    cy: float
    """Principal point, row (pixel index coordinates)."""
    cam_pos: np.ndarray = field(repr=False)
    """(3,) camera position in the world frame."""
    cam_rot: np.ndarray = field(repr=False)
    """(3, 3) world_from_camera rotation, MuJoCo convention: the camera looks along
    its -z axis, the image's up direction is its +y axis, right is +x."""
    time: float = 0.0
    """Simulated time at which the frame was taken."""

    def pixel_to_camera(self, u: float, v: float, depth: float) -> np.ndarray:
        """3D point in the camera frame (MuJoCo convention) of pixel (u, v) at ``depth``."""
        xc = (u - self.cx) / self.fx * depth
        yc = -(v - self.cy) / self.fy * depth
        return np.array([xc, yc, -depth])

    def pixel_to_world(self, u: float, v: float, depth: float) -> np.ndarray:
        """World point (3,) seen at pixel (u, v) (column, row) at ``depth`` metres."""
        return self.cam_pos + self.cam_rot @ self.pixel_to_camera(u, v, depth)

    def world_to_pixel(self, point: np.ndarray) -> tuple[float, float, float]:
        """(u, v, depth) of a world point: the inverse of :meth:`pixel_to_world`."""
        pc = self.cam_rot.T @ (np.asarray(point, dtype=float) - self.cam_pos)
        depth = -pc[2]
        u = self.cx + self.fx * pc[0] / depth
        v = self.cy - self.fy * pc[1] / depth
        return (float(u), float(v), float(depth))

    def point_cloud(self) -> np.ndarray:
        """(H, W, 3) world coordinates of every pixel (vectorised ``pixel_to_world``)."""
        return self._camera_points() @ self.cam_rot.T + self.cam_pos

    def heights(self) -> np.ndarray:
        """(H, W) world z of every pixel: the third coordinate of :meth:`point_cloud`,
        without computing the other two."""
        return self._camera_points() @ self.cam_rot[2] + self.cam_pos[2]

    def _camera_points(self) -> np.ndarray:
        h, w = self.depth.shape
        u = np.arange(w, dtype=np.float64)[None, :]
        v = np.arange(h, dtype=np.float64)[:, None]
        d = self.depth.astype(np.float64)
        return np.stack([(u - self.cx) / self.fx * d, -(v - self.cy) / self.fy * d, -d], axis=-1)


class Cell(ABC):
    """A robot cell as the skills see it: operations, sensors, camera, time.

    The executor also resets and closes it. A backend proves it keeps this
    contract with :func:`langrobot.cell.check.check_cell`.
    """

    layout: CellLayout
    """Geometry of the work area (grid, plates, cube size)."""

    @abstractmethod
    def reset(self, scene: SceneSpec | None = None) -> None:
        """Start over with ``scene`` (default: the current one): cubes where the scene and
        its seed put them, the arm at home, the suction off, the clock at 0, no moves.

        The same scene with the same seed gives the same rollout, operation by operation.
        """

    @abstractmethod
    def close(self) -> None:
        """Release what the cell holds (renderer, viewer window, connection).

        Calling it twice is harmless; the cell is not used afterwards.
        """

    @abstractmethod
    def time(self) -> float:
        """Simulated seconds since the last reset."""

    @abstractmethod
    def pick(self, x: float, y: float) -> Operation:
        """Sensor-guided vacuum pick of whatever is under world point (x, y).

        Nothing moves until the operation is advanced. SUCCEEDED: the cube is on the
        cup, ``holding()`` and ``vacuum()`` are True. FAILED reasons: ``ALREADY_HOLDING``
        (a cube is on the cup at the start: nothing moves), ``NOTHING_SENSED`` (no cube
        top below the cup: the suction ends off and nothing is held), ``NOT_ATTACHED``.
        """

    @abstractmethod
    def place(self, x: float, y: float, release_z: float) -> Operation:
        """Put the held cube down at (x, y) with its bottom face at ``release_z``, then release.

        SUCCEEDED: the cube stays there, ``holding()`` and ``vacuum()`` are False (a note
        starting with ``BLOCKED`` tells a release above ``release_z``). FAILED reasons:
        ``NOT_HOLDING`` (no cube on the cup at the start: nothing moves), ``LOST``,
        ``STILL_ATTACHED``.
        """

    @abstractmethod
    def move_tool(self, x: float, y: float, z: float) -> Operation:
        """Move the tool point (cup face) to (x, y, z), pointing down, via the travel height."""

    @abstractmethod
    def go_home(self) -> Operation:
        """Move the arm to its home pose, out of the overhead camera's view."""

    @abstractmethod
    def holding(self) -> bool:
        """True when the vacuum is on and the proximity sensor sees a cube against the cup."""

    @abstractmethod
    def proximity(self) -> float | None:
        """Distance (m) the tool-axis proximity sensor reads; None when nothing is in range."""

    @abstractmethod
    def set_vacuum(self, on: bool) -> None:
        """Switch the suction on or off directly."""

    @abstractmethod
    def vacuum(self) -> bool:
        """Whether the suction is switched on."""

    @abstractmethod
    def capture(self) -> CameraFrame:
        """Take an overhead RGB + depth image now (no simulated time passes)."""

    @abstractmethod
    def idle(self, sim_seconds: float) -> None:
        """Let ``sim_seconds`` of simulated time pass with the arm holding still."""


# --- ground truth ---------------------------------------------------------------------

HELD = "held"
"""Extra key of :meth:`CellTruth.final` for the cube on the suction cup."""
LOOSE = "loose"
"""Extra key of :meth:`CellTruth.final` (and ``to`` of a move) for a cube that is
neither in a plate's single stack nor resting flat in a zone."""


class CubeTruth(NamedTuple):
    """Where one cube really is, and what it rests on."""

    id: str
    """Stable cube id (``red-1``)."""
    color: str
    """Colour name."""
    position: tuple[float, float, float]
    """Centre of the cube in the world frame (m)."""
    tilt_deg: float
    """Angle between the world's vertical and the cube's nearest axis (0 = flat)."""
    location: str | None
    """Zone or plate name whose stack (or surface) the cube belongs to; None when held or loose."""
    level: int
    """Number of cubes below it in its pile (0 = on the plate or the table); 0 when held or loose."""
    on: str | None
    """Id of the cube it rests on; None on a plate, on the table, held or loose."""


class LooseCube(NamedTuple):
    """A cube that is neither in a plate's single stack nor lying flat in a zone."""

    id: str
    color: str
    where: str
    """The grid cell its centre is over (a zone or plate name) or ``"off_table"``."""
    position: tuple[float, float, float]
    """Centre of the cube (m)."""
    reason: str
    """Why it does not count as placed, e.g. ``"tilted 38 deg"``,
    ``"on the table beside the red plane's stack"``, ``"on the floor"``."""


class TruthMove(NamedTuple):
    """One cube gripped at one place and released at another (ground truth)."""

    cube: str
    color: str
    source: str
    """Location name (or ``"loose"``) where it was when gripped."""
    dest: str
    """Location name (or ``"loose"``) where it came to rest after the release."""

    def as_record(self) -> dict[str, str]:
        """The run record's form: ``{"cube", "color", "from", "to"}``."""
        return {"cube": self.cube, "color": self.color, "from": self.source, "to": self.dest}


@dataclass(frozen=True)
class CellTruth:
    """A snapshot of where every cube is, by physical support.

    A plate holds one stack: the cubes resting on it inside its footprint, each
    on the one below. A zone holds the cubes that rest on the table in its grid
    cell (or flat on such a cube). Everything else is :attr:`loose`.
    """

    cubes: tuple[CubeTruth, ...]
    """Every cube, in scene order."""
    stacks: dict[str, tuple[str, ...]]
    """Every location name -> cube ids, bottom -> top (zones: pile by pile)."""
    held: str | None
    """The cube on the suction cup, if any."""
    loose: tuple[LooseCube, ...]
    """Cubes that are in no location, with where they are and why."""

    def final(self) -> dict[str, list[str]]:
        """The run record's ``final``: every location -> colours, plus ``held`` / ``loose`` when used."""
        color = {c.id: c.color for c in self.cubes}
        out = {loc: [color[c] for c in ids] for loc, ids in self.stacks.items()}
        if self.held is not None:
            out[HELD] = [color[self.held]]
        if self.loose:
            out[LOOSE] = [c.color for c in self.loose]
        return out

    def location_of(self, cube: str) -> str:
        """Location name of a cube, or ``"held"`` / ``"loose"``."""
        if cube == self.held:
            return HELD
        for c in self.cubes:
            if c.id == cube:
                return c.location if c.location is not None else LOOSE
        raise KeyError(cube)

    def loose_records(self) -> list[dict]:
        """``loose_cubes`` of the run record (JSON-able)."""
        return [
            {
                "cube": c.id,
                "color": c.color,
                "where": c.where,
                "position": [round(v, 4) for v in c.position],
                "reason": c.reason,
            }
            for c in self.loose
        ]


@runtime_checkable
class GroundTruth(Protocol):
    """What a simulated cell knows that a robot cannot see: the real state of the cubes."""

    def truth(self) -> CellTruth:
        """Where every cube is now, what it rests on, and what the tool holds."""
        ...

    def truth_moves(self) -> list[TruthMove]:
        """Every cube released somewhere other than where it was gripped, since the last reset."""
        ...
