"""Pictures of the simulated cell for people: the overhead camera and a perspective view.

These are colour images only (no depth), at a size chosen for a dashboard or a
recording, rendered on demand from the cell's current state. Perception never
uses them; the skills' camera is :meth:`MujocoCell.capture`.

A renderer's OpenGL context belongs to the thread that first renders with it:
create and use a :class:`CellViews` in the thread that drives the cell.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from enum import StrEnum

import mujoco
import numpy as np

from langrobot.cell.sim import MujocoCell

log = logging.getLogger(__name__)


class View(StrEnum):
    """The views a :class:`CellViews` renders."""

    OVERHEAD = "overhead"
    """The fixed overhead camera the skills scan with (image top = far side of the table)."""
    PERSPECTIVE = "perspective"
    """A free camera across the table from the robot, looking down onto the work area and the arm."""


@dataclass(frozen=True)
class PerspectiveCamera:
    """Where the perspective view looks from (MuJoCo free-camera parameters)."""

    azimuth: float = 200.0
    """Degrees around the vertical axis (0 looks along +x)."""
    elevation: float = -40.0
    """Degrees above (negative: looking down onto) the work area."""
    distance: float = 2.9
    """Metres from the look-at point."""
    lookat_z: float = 0.4
    """Height of the look-at point (m), above the centre of the work grid."""


RECORDING_CAMERA = PerspectiveCamera(azimuth=210.0, elevation=-25.0, distance=3.9, lookat_z=0.75)
"""The recordings' view: further back and higher, so the whole arm and the table are in it."""
RECORDING_SIZE = (640, 480)
"""A recording's default (width, height); the model's offscreen buffer allows up to 640."""


class CellViews:
    """Renders :class:`View` images of one :class:`MujocoCell`.

    Args:
        cell: the cell to show (its current state is drawn; nothing is stepped).
        width, height: image size in pixels (at most the model's offscreen buffer, 640).
        camera: the perspective view's camera.
    """

    views: tuple[str, ...] = tuple(v.value for v in View)

    def __init__(
        self,
        cell: MujocoCell,
        width: int = 320,
        height: int = 240,
        camera: PerspectiveCamera = PerspectiveCamera(),
    ) -> None:
        self.cell = cell
        self.width, self.height = int(width), int(height)
        self.camera = camera
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}
        self._model: mujoco.MjModel | None = None

    def size(self, view: View) -> tuple[int, int]:
        """(width, height) of a view's images: the overhead camera's are square (its field
        of view is), ``height`` x ``height``; the perspective view's ``width`` x ``height``."""
        return (self.height, self.height) if view is View.OVERHEAD else (self.width, self.height)

    def _ensure(self, view: View) -> mujoco.Renderer:
        model = self.cell.model
        if self._model is not model:  # the cell rebuilt its model (another scene)
            self.close()
            self._model = model
        w, h = self.size(view)
        if (w, h) not in self._renderers:
            self._renderers[(w, h)] = mujoco.Renderer(model, height=h, width=w)
        return self._renderers[(w, h)]

    def _free_camera(self) -> mujoco.MjvCamera:
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        gx, gy = self.cell.layout.grid_center
        cam.lookat[:] = (gx, gy, self.camera.lookat_z)
        cam.azimuth = self.camera.azimuth
        cam.elevation = self.camera.elevation
        cam.distance = self.camera.distance
        return cam

    def render(self, view: str) -> np.ndarray:
        """An (H, W, 3) uint8 image of ``view`` (a :class:`View` value) as the cell is now."""
        try:
            which = View(view)
        except ValueError:
            raise ValueError(
                f"unknown view {view!r}; the views are: {', '.join(self.views)}"
            ) from None
        renderer = self._ensure(which)
        camera: mujoco.MjvCamera | str = (
            "overhead" if which is View.OVERHEAD else self._free_camera()
        )
        opt = mujoco.MjvOption()
        opt.sitegroup[:] = 0
        opt.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False
        renderer.update_scene(self.cell.data, camera=camera, scene_option=opt)
        return renderer.render()

    def time(self) -> float:
        """The cell's simulated time (seconds since its last reset)."""
        return self.cell.time()

    def close(self) -> None:
        """Free the renderer (from the thread that rendered with it)."""
        for renderer in self._renderers.values():
            try:
                renderer.close()
            except Exception:  # noqa: BLE001 - EGL raises its own error types
                log.debug("view renderer closed from another thread; left to process exit")
        self._renderers = {}
        self._model = None
