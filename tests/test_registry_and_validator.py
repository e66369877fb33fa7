"""The registry is the single source of skill names and values; the validator checks plans with it."""

from __future__ import annotations

import pytest

from langrobot.plans.registry import load_registry
from langrobot.plans.validator import parse_plan, validate_plan
from langrobot.world.effects import FailureReason, SearchZone, resolve_destination_name
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState

FIG18 = {
    "children": [
        {"behaviour": "ScanSearchArea"},
        {"behaviour": "TargetedSearch", "target_color": "green", "zone": "center"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "red plane"},
    ]
}


@pytest.fixture
def state() -> WorldState:
    return WorldState.from_scene(DEFAULT_SCENE)


def test_registry_lists_the_six_thesis_skills_with_corrected_values():
    reg = load_registry()
    assert reg.names == [
        "ScanSearchArea",
        "StackingInit",
        "StackingAdvance",
        "TargetedSearch",
        "PickUpCube",
        "PlaceCube",
    ]
    assert "storage" in reg.skill("TargetedSearch").params["zone"].allowed_values
    assert "sort_planes" in reg.skill("PlaceCube").params["target_loc"].allowed_values


def test_world_model_understands_every_registry_value():
    reg = load_registry()
    assert set(reg.skill("TargetedSearch").params["zone"].allowed_values) == {
        z.value for z in SearchZone
    }
    for value in reg.skill("PlaceCube").params["target_loc"].allowed_values:
        assert resolve_destination_name(value) == value


def test_fig18_plan_is_valid_and_predicts_its_effect(state):
    result = validate_plan(FIG18, state)
    assert result.ok, result.message
    assert result.predicted.final()["red plane"] == ["green"]
    assert [m.to_dict() for m in result.predicted.moves] == [
        {"cube": "green-1", "color": "green", "from": "center", "to": "red plane"}
    ]
    assert state.final()["red plane"] == []  # the caller's state is untouched


@pytest.mark.parametrize(
    ("plan", "needle"),
    [
        (
            {"children": [{"behaviour": "Teleport"}]},
            "step 1 Teleport: unknown behaviour 'Teleport'; allowed: ScanSearchArea",
        ),
        (
            {"children": [{"behaviour": "PlaceCube", "target_loc": "moon"}]},
            "target_loc='moon' is not allowed; allowed values: red plane",
        ),
        (
            {"children": [{"behaviour": "TargetedSearch", "colour": "red"}]},
            "unknown parameter 'colour'; TargetedSearch takes: target_color, zone",
        ),
        (
            {"children": [{"behaviour": "StackingInit"}]},
            "missing required parameter 'stack_color_order'",
        ),
        ({"children": []}, "non-empty list"),
        ({"steps": []}, "exactly one key"),
        (
            {"children": [{"behaviour": "PlaceCube", "target_loc": "red plane"}]},
            "step 1 PlaceCube: nothing is held",
        ),
        (
            {"children": [{"behaviour": "TargetedSearch", "target_color": "red", "zone": "left"}]},
            "step 1 TargetedSearch: no red cube is exposed in left; exposed red cubes: center",
        ),
        ({"children": [{"behaviour": "PickUpCube"}]}, "step 1 PickUpCube: no cube is selected"),
        (
            {
                "children": [
                    {"behaviour": "TargetedSearch", "target_color": "red"},
                    {"behaviour": "PickUpCube"},
                ]
            },
            "still on the suction cup",
        ),
    ],
)
def test_invalid_plans_name_the_step_and_the_problem(state, plan, needle):
    result = validate_plan(plan, state)
    assert not result.ok
    assert needle in result.message


def test_refusal_is_not_executable(state):
    result = validate_plan({"warning": "instruction unclear or invalid: unknown colour"}, state)
    assert not result.ok and result.refusal.startswith("instruction unclear")


def test_stack_order_errors_are_caught_before_anything_moves(state):
    # build green on storage, then try to take the red cube that is not on top
    plan = {
        "children": [
            {"behaviour": "TargetedSearch", "target_color": "red", "zone": "center"},
            {"behaviour": "PickUpCube"},
            {"behaviour": "PlaceCube", "target_loc": "storage area"},
            {"behaviour": "TargetedSearch", "target_color": "green", "zone": "center"},
            {"behaviour": "PickUpCube"},
            {"behaviour": "PlaceCube", "target_loc": "storage area"},
            {"behaviour": "TargetedSearch", "target_color": "red", "zone": "storage"},
        ]
    }
    result = validate_plan(plan, state)
    assert not result.ok
    assert result.errors[0].step == 7
    assert result.errors[0].reason is FailureReason.TARGET_NOT_FOUND
    assert "1 covered by other cubes" in result.errors[0].message


def test_parse_plan_reports_malformed_json():
    with pytest.raises(ValueError, match="not valid JSON"):
        parse_plan('{"children": [')


def test_a_parameter_allows_exactly_what_its_json_schema_allows() -> None:
    from langrobot.plans.registry import load_registry, schema_error

    registry = load_registry()
    checked = 0
    for skill in registry.skills.values():
        for spec in skill.params.values():
            allowed = list(spec.allowed_values)
            candidates: list[object] = [
                *allowed,
                *(v.upper() for v in allowed),
                "",
                "nowhere",
                None,
                0,
                1.5,
                True,
                {"a": 1},
                [],
                [None],
                [allowed[0]],
                allowed,
                [allowed[0], "nowhere"],
                [[allowed[0]]],
                (allowed[0],),
                [allowed[0], allowed[0]],
            ]
            for value in candidates:
                expected = schema_error(value, spec.json_schema()) is None
                assert spec.allows(value) is expected, (skill.name, spec.name, value)
                checked += 1
    assert checked > 100
