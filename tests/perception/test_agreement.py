"""The world model and the simulator agree on random legal move sequences.

Each sequence starts from a seeded scene. Every move: the arm goes home, the
camera scans (merged into the memory), a random exposed cube is chosen and
selected with the world model's rule, the cell picks it at the perceived x/y,
the world model resolves a random legal destination, the cell places it there,
and the memory is updated with the model's pick/place. At the end the memory
must equal the simulator's ground truth, and a last scan must agree with both.

A second test replays :data:`NOISY_SEQUENCES` sequences with 3 mm of added
position noise (the picks and places then use noisy x/y).
"""

from __future__ import annotations

import random

import pytest
from perception_helpers import same_final

from langrobot.cell.interface import OpStatus
from langrobot.perception import scan
from langrobot.world.effects import (
    SearchZone,
    SkillFailure,
    pick,
    place,
    resolve_destination,
    select_target,
)
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

SEQUENCES = 100
NOISY_SEQUENCES = 5
MOVES = 10


def sequence_scene(index: int):
    """Seeded start: 5 to 8 surface cubes, and a stack of up to 3 on two of the plates."""
    rng = random.Random(f"agreement:{index}")
    colors = list(Color)
    cubes: dict[str, list[str]] = {}
    for zone in rng.sample(list(Zone), 4):
        cubes[zone.value] = [rng.choice(colors).value for _ in range(rng.randint(1, 2))]
    for plate in rng.sample(list(Plate), 2):
        cubes[plate.value] = [rng.choice(colors).value for _ in range(rng.randint(0, 3))]
    return scene_from_dict({"seed": index, "cubes": cubes})


def search_zone_of(location) -> SearchZone:
    if location is Plate.STORAGE:
        return SearchZone.STORAGE
    if location in COLOR_PLATES:
        return SearchZone.STACK
    return SearchZone(location.value)


DESTINATIONS = (
    [p.value for p in Plate] + [f"{c.value} cube" for c in Color] + ["random", "sort_planes"]
)


def run(cell, actor, op) -> None:
    while op.advance(1.0).status is OpStatus.RUNNING:
        pass
    assert op.result.status is OpStatus.SUCCEEDED, f"{actor}: {op.result.reason}"


def play(cell, index: int, noise_mm: float = 0.0) -> None:
    """Sequence ``index``: MOVES random legal moves in both the model and the simulator."""
    layout = cell.layout
    scene = sequence_scene(index)
    cell.reset(scene)
    rng = random.Random(index)
    noise = random.Random(f"noise:{index}")
    memory = WorldState.from_scene(scene, layout)
    for move in range(MOVES):
        where = f"sequence {index}, move {move}"
        run(cell, where, cell.go_home())
        result = scan(cell.capture(), memory, layout, noise_mm=noise_mm, rng=noise)
        assert result.discrepancies == [], where
        state = result.state
        exposed = sorted(c for c, _ in state.exposed())
        wanted = rng.choice(exposed)
        color, zone = state.color_of(wanted), search_zone_of(state.location_of(wanted))
        cube = select_target(state, color, zone)
        state.selected = cube
        x, y = state.pile_of(cube).xy
        run(cell, f"{where}: pick {cube}", cell.pick(x, y))
        pick(state)
        options = DESTINATIONS[:]
        rng.shuffle(options)
        for target in options:
            try:
                dest = resolve_destination(state, target)
            except SkillFailure:
                continue
            break
        else:
            pytest.fail(f"{where}: no legal destination")
        release_z = layout.support_z(dest.location) + dest.level * layout.cube_size
        run(
            cell,
            f"{where}: place {cube} on {target}",
            cell.place(dest.xy[0], dest.xy[1], release_z),
        )
        place(state, target)
        memory = state
        assert same_final(memory.final(), cell.ground_truth_final()), (
            f"{where}: {cube} to {target}: model {memory.final()} "
            f"simulator {cell.ground_truth_final()}"
        )
    run(cell, f"sequence {index}: home", cell.go_home())
    last = scan(cell.capture(), memory, layout)
    assert last.discrepancies == [], index
    assert same_final(last.state.final(), cell.ground_truth_final()), index


def test_world_model_and_simulator_agree_on_random_move_sequences(cell):
    for index in range(SEQUENCES):
        play(cell, index)


def test_they_still_agree_with_3_mm_of_perception_noise(cell):
    for index in range(NOISY_SEQUENCES):
        play(cell, index, noise_mm=3.0)
