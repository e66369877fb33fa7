"""The preview's picture of the predicted result: the cell rendered with every cube
where the plan puts it, beside the camera's image of the cell now.

The dashboard dry-runs the previewed plan again on the state the executor published
(the state the preview was planned on) and renders that state with
:func:`langrobot.cell.prediction.predicted_picture` (a MuJoCo cell of the dashboard's
scene, built for the picture and closed after it, in the request's thread).
"""

from __future__ import annotations

import io

from PIL import Image

from langrobot.plans.validator import validate_plan
from langrobot.runtime import JSON
from langrobot.world.scene import SceneSpec
from langrobot.world.scene_map import state_from_scene_map
from langrobot.world.state import WorldState

PICTURE_SIZE = (480, 360)
"""(width, height) of the preview's picture: about the size the page shows it."""


class NoPicture(Exception):
    """Why a preview has no picture (a sentence for the person)."""


def predicted_png(scene: SceneSpec | None, scene_map: JSON | None, plan: JSON) -> bytes:
    """The PNG of ``plan``'s predicted final state, or :class:`NoPicture`."""
    if scene is None:
        raise NoPicture("this dashboard does not know the cell's scene, so it draws no picture")
    state = state_from_scene_map(scene_map) if scene_map else WorldState.from_scene(scene)
    if set(state.cubes) != {c.id for c in scene.cube_specs()}:
        raise NoPicture("the cell's cubes are not this dashboard's scene; no picture")
    verdict = validate_plan(plan, state)
    if not verdict.ok or verdict.predicted is None:
        raise NoPicture("the plan does not pass the validator, so nothing is predicted")
    from langrobot.cell.prediction import predicted_picture

    width, height = PICTURE_SIZE
    rgb = predicted_picture(scene, verdict.predicted, width=width, height=height)
    out = io.BytesIO()
    Image.fromarray(rgb).save(out, format="PNG")
    return out.getvalue()
