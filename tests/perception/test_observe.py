"""The camera against the simulator's ground truth on 50 seeded scenes with stacks of 1 to 6."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from perception_helpers import ground_truth_tops, same_final, stacked_scene

from langrobot.cell.interface import OpStatus
from langrobot.errors import PerceptionError
from langrobot.perception import observe, scan
from langrobot.world.effects import pick, place, resolve_destination, targeted_search
from langrobot.world.locations import Plate
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec
from langrobot.world.state import WorldState

N_SCENES = 50
MAX_ERROR_M = 0.010


def _match(seen, truth):
    """Pair every ground-truth top with the nearest seen top (each used once)."""
    pairs = []
    free = list(seen)
    for gt in truth:
        best = min(free, key=lambda c: math.dist(c.position[:2], gt[4][:2]))
        free.remove(best)
        pairs.append((gt, best))
    return pairs


def test_every_visible_cube_and_plate_is_found_on_50_scenes(cell):
    errors: list[float] = []
    heights_seen: dict[str, set[int]] = {p.value: set() for p in Plate}
    for index in range(N_SCENES):
        scene = stacked_scene(index)
        cell.reset(scene)
        frame = cell.capture()
        obs = observe(frame, cell.layout)
        truth = ground_truth_tops(cell)
        assert len(obs.cubes) == len(truth), (index, obs.rejected)
        for (cid, color, loc, height, pos), seen in _match(obs.cubes, truth):
            where = f"scene {index}, {cid}"
            assert seen.color.value == color, where
            assert seen.location.value == loc, where
            assert seen.height == height, where
            err = math.dist(seen.position, pos)
            assert err <= MAX_ERROR_M, f"{where}: {err * 1000:.1f} mm"
            errors.append(err)
            if loc in heights_seen:
                heights_seen[loc].add(height)
        assert [p.plate for p in obs.plates] == list(Plate), index
        for p in obs.plates:
            cx, cy = cell.layout.center_of(p.plate)
            assert math.dist(p.position[:2], (cx, cy)) <= MAX_ERROR_M
            assert (
                abs(p.position[2] - (cell.layout.table_top_z + cell.layout.plate_thickness)) < 0.003
            )
    # the suite really covers stacks of 1 to 6 on every plate
    assert all(h == set(range(1, 7)) for h in heights_seen.values()), heights_seen
    print(
        f"\n{len(errors)} cube tops on {N_SCENES} scenes: position error "
        f"mean {1000 * np.mean(errors):.2f} mm, max {1000 * np.max(errors):.2f} mm"
    )


@pytest.mark.parametrize("index", [0, 3, 11, 26])
def test_scan_with_the_scene_as_memory_keeps_ids_and_agrees_with_the_simulator(cell, index):
    scene = stacked_scene(index)
    cell.reset(scene)
    result = scan(cell.capture(), WorldState.from_scene(scene, cell.layout), cell.layout)
    assert result.discrepancies == []
    assert same_final(result.state.final(), cell.ground_truth_final())
    assert result.detected == len(ground_truth_tops(cell)) + 4
    poses = cell.cube_poses()
    for cid, pile in result.state.exposed():
        assert math.dist(pile.xy, poses[cid][0][:2]) <= MAX_ERROR_M, cid
    # every cube in the simulator is in the map with its own id, bottom -> top
    levels = cell.cube_levels()
    for pile in result.state.piles:
        if isinstance(pile.location, Plate):
            assert [levels[c] for c in pile.cubes] == [
                (pile.location.value, i) for i in range(len(pile.cubes))
            ]


def test_scan_without_memory_names_surface_cubes_in_observation_order(cell):
    surface_only = {k: v for k, v in stacked_scene(4).cubes.items() if k not in set(Plate)}
    scene = SceneSpec(seed=4, cubes=surface_only)
    cell.reset(scene)
    first = scan(cell.capture(), None, cell.layout)
    again = scan(cell.capture(), None, cell.layout)
    assert first.state.to_dict() == again.state.to_dict()
    assert first.discrepancies == []
    for color in ("red", "green", "blue"):
        ids = [c for c in first.state.cubes if c.startswith(color)]
        assert sorted(ids) == [f"{color}-{i}" for i in range(1, len(ids) + 1)]
    order = [cid for cid, _ in first.state.exposed()]
    numbers = {}
    for cid in order:  # ids of each colour count up in observation order
        col, n = cid.rsplit("-", 1)
        assert int(n) == numbers.get(col, 0) + 1
        numbers[col] = int(n)
    assert same_final(first.state.final(), cell.ground_truth_final())


def test_scan_without_memory_refuses_to_invent_cubes_under_a_stack(cell):
    scene = stacked_scene(1)
    assert any(len(v) > 1 for k, v in scene.cubes.items() if k in set(Plate))
    cell.reset(scene)
    with pytest.raises(PerceptionError, match="unknown"):
        scan(cell.capture(), None, cell.layout)


def test_noise_moves_positions_by_about_the_asked_amount_and_is_seeded(cell):
    cell.reset(stacked_scene(7))
    frame = cell.capture()
    clean = observe(frame, cell.layout)
    sigma_mm = 4.0
    dx: list[float] = []
    for seed in range(25):
        noisy = observe(frame, cell.layout, noise_mm=sigma_mm, rng=random.Random(seed))
        assert [c.location for c in noisy.cubes] == [c.location for c in clean.cubes]
        for a, b in zip(noisy.cubes, clean.cubes, strict=True):
            dx += [1000 * (a.position[0] - b.position[0]), 1000 * (a.position[1] - b.position[1])]
            assert a.position[2] == b.position[2] and a.height == b.height
        for a, b in zip(noisy.plates, clean.plates, strict=True):
            dx += [1000 * (a.position[0] - b.position[0]), 1000 * (a.position[1] - b.position[1])]
    assert len(dx) >= 400
    assert abs(np.std(dx) - sigma_mm) < 0.15 * sigma_mm
    assert abs(np.mean(dx)) < 0.5
    one = observe(frame, cell.layout, noise_mm=sigma_mm, rng=random.Random(42))
    two = observe(frame, cell.layout, noise_mm=sigma_mm, rng=random.Random(42))
    other = observe(frame, cell.layout, noise_mm=sigma_mm, rng=random.Random(43))
    assert [c.position for c in one.cubes] == [c.position for c in two.cubes]
    assert [c.position for c in one.cubes] != [c.position for c in other.cubes]
    # no noise asked: exactly the clean measurement, whatever the generator
    assert [c.position for c in observe(frame, cell.layout, rng=random.Random(1)).cubes] == [
        c.position for c in clean.cubes
    ]


def test_piles_hidden_by_the_arm_are_kept_and_the_held_cube_is_not_seen(cell):
    def finish(op) -> None:
        while op.advance(1.0).status is OpStatus.RUNNING:
            pass
        assert op.result.status is OpStatus.SUCCEEDED, op.result.reason

    cell.reset(DEFAULT_SCENE)
    memory = scan(
        cell.capture(), WorldState.from_scene(DEFAULT_SCENE, cell.layout), cell.layout
    ).state
    cube = targeted_search(memory, None, "right")
    finish(cell.pick(*memory.pile_of(cube).xy))
    pick(memory)
    # the arm holds the cube above the table: the held cube is not taken for a top
    holding = scan(cell.capture(), memory, cell.layout)
    assert holding.discrepancies == []
    assert all(cube not in p.cubes for p in holding.state.piles)
    dest = resolve_destination(holding.state, "green cube")
    release = cell.layout.support_z(dest.location) + dest.level * cell.layout.cube_size
    finish(cell.place(dest.xy[0], dest.xy[1], release))
    place(holding.state, "green cube")
    # straight after the place the arm is above the new stack in the center: kept as remembered
    after = scan(cell.capture(), holding.state, cell.layout)
    assert f"center: {dest.on_cube}, {cube} at" in " ".join(after.discrepancies)
    assert all("hidden from the camera; kept as remembered" in n for n in after.discrepancies)
    assert after.state.pile_of(cube).cubes == [dest.on_cube, cube]
    finish(cell.go_home())
    clear = scan(cell.capture(), after.state, cell.layout)
    assert clear.discrepancies == []
    assert clear.state.pile_of(cube).cubes == [dest.on_cube, cube]
    assert same_final(clear.state.final(), cell.ground_truth_final())
