"""Concepts people use (issue 21), each read as a wording the planner knew already: relative
clauses with "not" ("every cube that isn't blue", "that is not on a plate"), "what is on P",
"leave X on the table", "and leave everything else", "do the same for X", "the next one
down", hedges
("actually") and contractions, "flip" (reverse a stack) and "unpack" (unload)."""

from __future__ import annotations

import pytest

from langrobot.planning.rules import RulesPlanner
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, scene_from_dict

# default scene: center [red-1, red-2, green-1, blue-1], right [green-2, blue-2]
PLATES = scene_from_dict(
    {
        "seed": 1,
        "cubes": {
            "red plane": ["blue", "green"],
            "blue plane": ["red"],
            "center": ["red", "green", "blue"],
        },
    }
)
STORAGE_STACK = scene_from_dict(
    {
        "seed": 1,
        "cubes": {
            "storage area": ["blue", "green", "red"],
            "center": ["red", "green"],
            "right": ["blue"],
        },
    }
)


def _plan(text: str, scene: SceneSpec = DEFAULT_SCENE):
    return RulesPlanner(scene).plan(text)


@pytest.mark.parametrize(
    ("text", "known", "scene"),
    [
        # each cube's own plate
        (
            "Put each cube on the plate of the same colour as the cube.",
            "Put each cube on its matching plate.",
            DEFAULT_SCENE,
        ),
        (
            "Put every cube on the plate with its own colour.",
            "Put every cube on its matching plate.",
            DEFAULT_SCENE,
        ),
        (
            "Put each cube on the plate that has the same colour.",
            "Put each cube on its matching plate.",
            DEFAULT_SCENE,
        ),
        (
            "Move the red cubes to storage and do nothing else.",
            "Move the red cubes to storage and nothing else.",
            DEFAULT_SCENE,
        ),
        # "together" on one place
        (
            "Put the blue cubes together on the storage area.",
            "Put the blue cubes on the storage area.",
            DEFAULT_SCENE,
        ),
        # relative clauses with "not": the cubes named, less those
        (
            "Put every cube that is not blue in storage.",
            "Put every cube except the blue ones in storage.",
            DEFAULT_SCENE,
        ),
        (
            "Put the cubes that aren't red on the storage area.",
            "Put the cubes except the red ones on the storage area.",
            DEFAULT_SCENE,
        ),
        (
            "Move every cube that is not on a plate to storage.",
            "Move every cube on the table to storage.",
            PLATES,
        ),
        (
            "Sort the cubes that are not in the center.",
            "Sort the cubes except the ones in the center.",
            PLATES,
        ),
        # "what is on P": the cubes there
        (
            "Move what's on the red plate to storage.",
            "Move the cubes on the red plate to storage.",
            PLATES,
        ),
        (
            "Put everything that is in the center on the storage area.",
            "Put the cubes in the center on the storage area.",
            PLATES,
        ),
        # what stays
        (
            "Sort the cubes but leave the blue ones on the table.",
            "Sort the cubes but leave the blue ones where they are.",
            DEFAULT_SCENE,
        ),
        (
            "Move the red cubes to storage and leave everything else.",
            "Move the red cubes to storage and leave everything else alone.",
            DEFAULT_SCENE,
        ),
        # "do the same for X": the clause before, for other cubes
        (
            "Move the red cubes to storage, then do the same for the blue cubes.",
            "Move the red cubes to storage, then move the blue cubes to storage.",
            DEFAULT_SCENE,
        ),
        (
            "Sort the red cubes and do the same with the green ones.",
            "Sort the red cubes and sort the green cubes.",
            DEFAULT_SCENE,
        ),
        # hedges and contractions
        ("Actually, put the red cubes in storage.", "Put the red cubes in storage.", DEFAULT_SCENE),
        ("Let's sort the cubes.", "Sort the cubes.", DEFAULT_SCENE),
        ("Sort the cubes if you don't mind.", "Sort the cubes.", PLATES),
        (
            "Put every cube that isn't green on the storage area.",
            "Put every cube except the green ones on the storage area.",
            DEFAULT_SCENE,
        ),
        # operations
        ("Flip the storage stack.", "Reverse the storage stack.", STORAGE_STACK),
        ("Turn the storage stack upside down.", "Reverse the storage stack.", STORAGE_STACK),
        (
            "Put the stack on the storage area upside down.",
            "Reverse the storage stack.",
            STORAGE_STACK,
        ),
        (
            "Move the top cube of the storage stack to the red plate, then the next one down "
            "to the green plate.",
            "Move the top cube of the storage stack to the red plate, then the cube that was "
            "under it to the green plate.",
            STORAGE_STACK,
        ),
        (
            "Unpack the storage area onto the matching plates.",
            "Unload the storage area onto the matching plates.",
            STORAGE_STACK,
        ),
    ],
)
def test_a_concept_reads_as_the_wording_it_means(text, known, scene):
    want = _plan(known, scene)
    got = _plan(text, scene)
    assert not want.refused, want.plan["warning"]
    assert not got.refused, got.plan["warning"]  # before: refused
    assert got.plan == want.plan
    assert "corrections" not in got.planning


@pytest.mark.parametrize(
    ("text", "scene", "said"),
    [
        # the red cube is on the blue plate: "on the table" would move it
        ("Sort the cubes but keep the red cubes on the table.", PLATES, "not on the table"),
        # "do the same" names where the cubes come from only for the clause before
        (
            "Move the red cube from the center to storage and do the same for the blue one.",
            DEFAULT_SCENE,
            "come from",
        ),
        ("Do the same for the blue cubes.", DEFAULT_SCENE, "do the same"),
        # which plate "together on a plate" means is not said
        ("Put the green cubes together on a plate.", DEFAULT_SCENE, "together"),
        # "flip" turns a stack over, not a cube
        ("Flip the red cube.", DEFAULT_SCENE, "the red cube"),
        ("Turn the red cube.", DEFAULT_SCENE, "not something this cell can do"),
        ("Turn the blue cube upside down.", DEFAULT_SCENE, "not something this cell can do"),
    ],
)
def test_a_concept_that_does_not_fit_is_refused_saying_why(text, scene, said):
    result = _plan(text, scene)
    assert result.refused
    assert said in result.plan["warning"]
