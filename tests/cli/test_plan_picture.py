"""``langrobot plan --picture``: the predicted final state rendered as the cell."""

from __future__ import annotations

import numpy as np
from PIL import Image

from langrobot.cell.prediction import predicted_picture
from langrobot.cell.sim import MujocoCell
from langrobot.cell.views import CellViews
from langrobot.cli.main import main
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState

SORT = "Sort all cubes by color"


def test_the_picture_of_a_sort_shows_the_cubes_moved(tmp_path, capsys):
    out = tmp_path / "after.png"
    assert main(["plan", SORT, "--picture", str(out)]) == 0
    assert "picture: " in capsys.readouterr().err
    with Image.open(out) as im:
        after = np.asarray(im.convert("RGB")).astype(int)
    assert after.shape == (480, 640, 3)
    now = predicted_picture(DEFAULT_SCENE, WorldState.from_scene(DEFAULT_SCENE)).astype(int)
    assert abs(after - now).mean() > 0.3  # the cubes are elsewhere ...
    assert abs(after - now).mean() < 10  # ... in the same cell, from the same viewpoint


def test_the_start_state_pictured_is_the_cell_as_it_starts():
    cell = MujocoCell(DEFAULT_SCENE)  # cubes at their seeded start poses, settled
    views = CellViews(cell, width=640, height=480)
    try:
        real = views.render("perspective").astype(int)
    finally:
        views.close()
        cell.close()
    pictured = predicted_picture(DEFAULT_SCENE, WorldState.from_scene(DEFAULT_SCENE)).astype(int)
    assert abs(real - pictured).mean() < 0.5


def test_no_picture_for_a_refusal_and_a_usage_error_for_another_format(tmp_path, capsys):
    out = tmp_path / "after.png"
    assert main(["plan", "make me a sandwich", "--picture", str(out)]) == 3
    assert not out.exists() and "none drawn" in capsys.readouterr().err
    assert main(["plan", SORT, "--picture", str(tmp_path / "after.jpg")]) == 2
    assert "use a .png file" in capsys.readouterr().err
