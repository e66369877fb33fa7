"""'Back where it was' for a cube that a step set aside and put back (a sort that had to
uncover a cube): its latest pick-up spot is not where it was before, and returning each
cube once would not restore the layout. Both are refused, never executed wrongly."""

from __future__ import annotations

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import scene_from_dict

# the red cube lies on the green one on the red plate: a sort moves it aside and back
COVERED = {"red plane": ["green", "red"], "center": ["blue"]}


def _moves(result):
    return [(m["cube"], m["from"], m["to"]) for m in result.validation["predicted_moves"]]


def test_a_sort_sets_the_covering_cube_aside_and_puts_it_back():
    result = RulesPlanner(scene_from_dict({"cubes": COVERED})).plan("Sort the cubes by colour.")
    assert not result.refused
    red = [m for m in _moves(result) if m[0] == "red-1"]
    assert len(red) == 2 and red[0][1] == red[1][2] == "red plane"


def test_back_where_they_were_after_such_a_sort_is_refused():
    result = RulesPlanner(scene_from_dict({"cubes": COVERED})).plan(
        "Sort the cubes by colour, then put them back where they were."
    )
    assert result.refused
    assert "red-1 was moved more than once" in result.plan["warning"]


def test_undoing_such_a_sort_from_the_history_is_refused():
    planner = RulesPlanner(scene_from_dict({"cubes": COVERED}))
    sort = planner.plan("Sort the cubes by colour.")
    history = [dict(m, job="sort") for m in sort.validation["predicted_moves"]]
    after = {"cubes": {k: v for k, v in sort.validation["predicted_final"].items() if v}}
    for text in ("Undo that.", "Put them back where they came from.", "Put it back."):
        result = RulesPlanner(scene_from_dict(after)).plan(text, after, history)
        assert result.refused, text  # before: the red plate ended [red, green], not [green, red]
        assert "more than once" in result.plan["warning"], text


def test_cubes_moved_once_still_go_back_and_restore_the_stack():
    planner = RulesPlanner(scene_from_dict({"cubes": COVERED}))
    first = planner.plan("Move the red cube and the green cube to the storage area.")
    history = [dict(m, job="j1") for m in first.validation["predicted_moves"]]
    after = {"cubes": {k: v for k, v in first.validation["predicted_final"].items() if v}}
    undo = RulesPlanner(scene_from_dict(after)).plan("Undo that.", after, history)
    assert not undo.refused, undo.plan
    assert undo.validation["predicted_final"]["red plane"] == ["green", "red"]
