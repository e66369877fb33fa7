"""Offscreen rendering of the overhead camera: RGB and metric depth from one render pass.

``mujoco.Renderer`` renders the scene once for colour and once more for depth;
this renderer draws once and reads both buffers, which halves the cost of a
capture on the CPU (llvmpipe) OpenGL of a headless machine.
"""

from __future__ import annotations

import logging
import math
import os

import mujoco
import numpy as np

from langrobot.cell.gl import no_context_error
from langrobot.cell.interface import CameraFrame

log = logging.getLogger(__name__)


class OverheadRenderer:
    """Renders one fixed camera of a model into :class:`CameraFrame` objects.

    Args:
        model: the compiled model (its offscreen buffer must be at least ``width`` x ``height``).
        camera: id of the fixed camera.
        width, height: image size in pixels.
    """

    def __init__(self, model: mujoco.MjModel, camera: int, width: int, height: int):
        self._model = model
        self.width, self.height = width, height
        self._gl = None
        try:
            self._gl = mujoco.GLContext(width, height)
            self._gl.make_current()
            self._ctx = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        except Exception as exc:  # noqa: BLE001 - each backend raises its own error types
            raise no_context_error(os.environ.get("MUJOCO_GL", ""), exc) from exc
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self._ctx.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._scene = mujoco.MjvScene(model, maxgeom=max(100, 2 * model.ngeom))
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = camera
        self._camera = camera
        self._opt = mujoco.MjvOption()
        self._opt.sitegroup[:] = 0  # no site markers in the images
        self._opt.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False  # nor the sensor's ray
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), dtype=np.uint8)
        self._zbuf = np.empty((height, width), dtype=np.float32)
        extent = model.stat.extent
        znear = np.float32(model.vis.map.znear * extent)
        zfar = np.float32(model.vis.map.zfar * extent)
        # reversed-Z perspective depth -> metric depth (as mujoco.Renderer does it)
        c = -(zfar + znear) / (zfar - znear)
        dcoef = -(np.float32(2) * zfar * znear) / (zfar - znear)
        self._c = float(np.float32(-0.5) * c - np.float32(0.5))
        self._d = float(np.float32(-0.5) * dcoef)
        fovy = math.radians(float(model.cam_fovy[camera]))
        self.focal = (height / 2) / math.tan(fovy / 2)
        """Focal length in pixels (square pixels)."""

    def render(self, data: mujoco.MjData, time: float) -> CameraFrame:
        """Draw the current state (kinematics must be up to date) and return the frame."""
        self._gl.make_current()
        mujoco.mjv_updateScene(
            self._model, data, self._opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self._scene
        )
        mujoco.mjr_render(self._rect, self._scene, self._ctx)
        mujoco.mjr_readPixels(self._rgb, self._zbuf, self._rect, self._ctx)
        rgb = np.flipud(self._rgb).copy()
        depth = (self._d / (np.flipud(self._zbuf).astype(np.float64) + self._c)).astype(np.float32)
        cam = self._camera
        return CameraFrame(
            rgb=rgb,
            depth=depth,
            fx=self.focal,
            fy=self.focal,
            cx=(self.width - 1) / 2,
            cy=(self.height - 1) / 2,
            cam_pos=data.cam_xpos[cam].copy(),
            cam_rot=data.cam_xmat[cam].reshape(3, 3).copy(),
            time=time,
        )

    def close(self) -> None:
        """Free the OpenGL resources."""
        if self._gl is None:
            return
        gl, self._gl = self._gl, None
        try:
            gl.make_current()
        except Exception:  # noqa: BLE001 - EGL raises its own error types
            # The context is current in the thread that rendered with it (e.g. an
            # executor thread); EGL frees it when that thread or the process ends.
            log.debug("renderer context is owned by another thread; left to process exit")
            return
        self._ctx.free()
        gl.free()
