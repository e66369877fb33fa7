"""A picture of a predicted state: the MuJoCo scene with every cube where a plan says.

Before anything moves, a person can compare the camera's "now" with "after": the
validator's dry run gives a :class:`WorldState` (every pile's place on the table
and its cubes bottom to top); this module builds the scene's cell, puts each cube
at its pile's (x, y) and its level's height, and renders the perspective view
without stepping the physics (nothing settles, nothing moves). The arm stays at
home.
"""

from __future__ import annotations

import numpy as np

from langrobot.cell.sim import MujocoCell
from langrobot.cell.views import CellViews, PerspectiveCamera, View
from langrobot.world.scene import SceneSpec
from langrobot.world.state import WorldState


def place_cubes(cell: MujocoCell, state: WorldState) -> None:
    """Put the cell's cubes where ``state`` has them (a held cube stays where it was)."""
    import mujoco

    model, data = cell.model, cell.data
    for pile in state.piles:
        x, y = pile.xy
        for level, cube in enumerate(pile.cubes):
            adr = model.jnt_qposadr[model.joint(f"cube:{cube}").id]
            z = cell.layout.cube_center_z(pile.location, level)
            data.qpos[adr : adr + 7] = (x, y, z, 1.0, 0.0, 0.0, 0.0)
    mujoco.mj_forward(model, data)


def predicted_picture(
    scene: SceneSpec,
    state: WorldState,
    *,
    width: int = 640,
    height: int = 480,
    camera: PerspectiveCamera | None = None,
) -> np.ndarray:
    """An (H, W, 3) image of ``scene`` with its cubes placed as in ``state``, from the
    perspective view's camera (the dashboard's by default)."""
    cell = MujocoCell(scene)
    views = CellViews(cell, width=width, height=height, camera=camera or PerspectiveCamera())
    try:
        place_cubes(cell, state)
        return views.render(View.PERSPECTIVE.value)
    finally:
        views.close()
        cell.close()
