"""Task program structures: JSON round trip, schema agreement, actionable errors."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from langrobot.planning.program import (
    AlternateConstraint,
    ContiguousConstraint,
    CountGoal,
    CubeSet,
    GroupStep,
    MoveSet,
    MoveStep,
    OrderConstraint,
    Pick,
    Position,
    ProgramError,
    RefOrder,
    ReturnStep,
    SortStep,
    Source,
    StackStep,
    StartsWithConstraint,
    Target,
    TaskProgram,
    UnstackStep,
    program_schema,
    step_to_dict,
)
from langrobot.planning.program.schema import field_docs
from langrobot.world.locations import Color, Plate, Zone

ROOT = Path(__file__).resolve().parents[2]

FULL = TaskProgram(
    steps=(
        MoveStep(
            Target.RANDOM,
            1,
            CubeSet((Color.GREEN,), (Source.GREEN_PLANE,)),
            bind="it",
        ),
        ReturnStep("it", Target.ORIGIN),
        SortStep(CubeSet(sources=(Source.CENTER,)), id="sort"),
        StackStep(Plate.STORAGE, (Color.RED, Color.GREEN)),
        UnstackStep((Plate.RED, Plate.BLUE), to=Target.STORAGE, bind="both"),
        MoveStep(Target.MATCHING, "all", CubeSet(ref="both"), order=RefOrder.REVERSE),
    ),
    constraints=(
        OrderConstraint(
            (MoveSet(colors=(Color.GREEN,)), MoveSet(colors=(Color.RED,), pick=Pick.NTH, n=2))
        ),
        StartsWithConstraint((MoveSet(colors=(Color.RED,), to=(Plate.RED,)),), within="sort"),
        ContiguousConstraint(MoveSet(sources=(Source.RIGHT,)), Position.MIDDLE),
        AlternateConstraint(),
    ),
    text="an instruction",
)


def test_round_trip_through_json_keeps_every_field():
    text = FULL.to_json()
    again = TaskProgram.from_json(text)
    assert again == FULL
    assert again.to_dict() == json.loads(text)


def test_json_form_matches_the_published_schema():
    schema = program_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(FULL.to_dict(), schema)
    minimal = TaskProgram((SortStep(),)).to_dict()
    assert minimal == {"version": 1, "steps": [{"op": "sort"}]}
    jsonschema.validate(minimal, schema)


def test_schema_rejects_what_from_dict_rejects():
    schema = program_schema()
    bad = {"steps": [{"op": "move", "to": "under the table"}]}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)
    with pytest.raises(ProgramError, match="allowed: .*'matching'"):
        TaskProgram.from_dict(bad)


def test_synonyms_are_accepted_in_json():
    program = TaskProgram.from_dict(
        {
            "steps": [
                {"op": "move", "cubes": {"colors": ["R"], "from": ["centre"]}, "to": "storage"},
                {"op": "stack", "at": "yellow plate", "order": ["b", "g"]},
            ]
        }
    )
    move, stack = program.steps
    assert isinstance(move, MoveStep) and isinstance(stack, StackStep)
    assert move.cubes == CubeSet((Color.RED,), (Source.CENTER,))
    assert move.to == Target.STORAGE
    assert stack.at == Plate.STORAGE and stack.order == (Color.BLUE, Color.GREEN)
    assert stack.sources == (Source.SURFACE,)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"steps": []}, "non-empty list"),
        ({"steps": [{"op": "shuffle"}]}, "unknown op 'shuffle'; allowed: 'sort', 'move'"),
        ({"steps": [{"op": "return", "ref": "it"}]}, "reference 'it' is not bound"),
        ({"steps": [{"op": "stack", "at": "center", "order": ["red"]}]}, "'center' is not a plate"),
        ({"steps": [{"op": "stack", "at": "red plane", "order": []}]}, "at least one colour"),
        ({"steps": [{"op": "move", "count": 0, "to": "random"}]}, "positive integer or 'all'"),
        ({"steps": [{"op": "sort", "cubes": {"colors": ["yellow"]}}]}, "unknown colour 'yellow'"),
        ({"steps": [{"op": "sort", "colour": "red"}]}, "unknown key"),
        (
            {"steps": [{"op": "sort"}, {"op": "sort", "id": "a"}, {"op": "sort", "id": "a"}]},
            "duplicate step id",
        ),
        (
            {
                "steps": [{"op": "sort"}],
                "constraints": [{"kind": "order", "groups": [{"step": "x"}, {}]}],
            },
            "no step has id 'x'",
        ),
        (
            {
                "steps": [{"op": "sort"}],
                "constraints": [{"kind": "order", "groups": [{"pick": "nth"}, {}]}],
            },
            "needs n",
        ),
        (
            {"steps": [{"op": "sort"}], "constraints": [{"kind": "order", "groups": [{}]}]},
            "at least two",
        ),
        ({"version": 7, "steps": [{"op": "sort"}]}, "version 7"),
    ],
)
def test_malformed_programs_are_refused_with_an_actionable_message(data, message):
    with pytest.raises(ProgramError, match=message):
        TaskProgram.from_dict(data)


def test_invalid_json_text_names_the_position():
    with pytest.raises(ProgramError, match="line 1 column"):
        TaskProgram.from_json("{steps: ")


def test_source_coverage():
    assert Source.SURFACE.covers(Zone.RIGHT) and not Source.SURFACE.covers(Plate.RED)
    assert Source.STACKS.covers(Plate.BLUE) and not Source.STACKS.covers(Plate.STORAGE)
    assert Source.PLATES.covers(Plate.STORAGE) and not Source.PLATES.covers(Zone.CENTER)
    assert Source.CENTER.covers(Zone.CENTER) and not Source.CENTER.covers(Zone.LEFT)
    assert Source.STORAGE.covers(Plate.STORAGE)


def test_published_schema_file_is_up_to_date():
    result = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "export_program_schema.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr


def test_groups_goals_and_unmoved_round_trip():
    data = {
        "steps": [
            {
                "op": "move",
                "count": 1,
                "cubes": {"colors": ["red"]},
                "to": "storage area",
                "bind": "r",
            },
            {
                "op": "move",
                "count": 1,
                "cubes": {"colors": ["blue"]},
                "to": "storage area",
                "bind": "b",
            },
            {"op": "group", "steps": [{"op": "return", "ref": "r"}, {"op": "return", "ref": "b"}]},
            {"op": "sort", "cubes": {"unmoved": True}},
        ],
        "goals": [{"at": "red plane", "count": 2, "colors": ["red"]}],
    }
    program = TaskProgram.from_dict(data)
    assert program.goals == (CountGoal(Plate.RED, 2, (Color.RED,)),)
    assert isinstance(program.steps[2], GroupStep) and not program.steps[2].ordered
    assert program.steps[3] == SortStep(CubeSet(unmoved=True))
    jsonschema.validate(program.to_dict(), program_schema())
    assert TaskProgram.from_dict(program.to_dict()) == program


def test_a_reference_bound_inside_an_unordered_group_cannot_be_used_in_it():
    steps = [{"op": "sort", "bind": "x"}, {"op": "return", "ref": "x"}]
    with pytest.raises(ProgramError, match="same unordered group"):
        TaskProgram.from_dict({"steps": [{"op": "group", "steps": steps}]})
    ordered = TaskProgram.from_dict({"steps": [{"op": "group", "steps": steps, "ordered": True}]})
    assert isinstance(ordered.steps[0], GroupStep)
    with pytest.raises(ProgramError, match="do not nest"):
        TaskProgram.from_dict(
            {"steps": [{"op": "group", "steps": [{"op": "group", "steps": steps}]}]}
        )


def test_describe_reads_as_one_line_per_step_constraint_and_goal():
    program = TaskProgram.from_dict(
        {
            "steps": [
                {
                    "op": "unstack",
                    "from": ["red plane"],
                    "to": "storage area",
                    "colors": ["red"],
                    "bind": "r",
                },
                {
                    "op": "group",
                    "steps": [
                        {"op": "return", "ref": "r"},
                        {"op": "sort", "cubes": {"colors": ["blue"]}},
                    ],
                },
            ],
            "constraints": [
                {
                    "kind": "order",
                    "groups": [{"colors": ["green"]}, {"colors": ["red"], "pick": "nth", "n": 2}],
                }
            ],
            "goals": [{"at": "red plane", "count": 2}],
        }
    )
    assert program.describe().splitlines() == [
        "1. take the top cube off the red plane to storage area (expected: red) [bind 'r']",
        "2. in any order: return every cube of 'r' to matching; sort every blue cube",
        "constraint: order: all green transfers before transfer no. 2 of the red transfers",
        "goal: red plane ends with 2 cube(s)",
    ]


def test_registry_words_are_accepted_as_synonyms():
    program = TaskProgram.from_dict(
        {
            "steps": [
                {"op": "move", "cubes": {"from": ["any"]}, "to": "sort_planes"},
                {"op": "move", "cubes": {"from": ["stack"]}, "to": "surface", "bind": "it"},
                {"op": "return", "ref": "it", "to": "back"},
            ]
        }
    )
    first, second, third = program.steps
    assert first.cubes.sources == (Source.SURFACE,) and first.to == Target.MATCHING
    assert second.cubes.sources == (Source.STACKS,) and second.to == Target.RANDOM
    assert third.to == Target.ORIGIN
    assert program.to_dict()["steps"][0]["to"] == "matching"  # written back canonically


def test_schema_is_generated_from_the_dataclasses():
    """Every field of every step and constraint is a property, under its JSON name, with
    its docstring; the ones without a default are required."""
    defs = program_schema()["$defs"]
    classes = {
        "sort_step": SortStep,
        "move_step": MoveStep,
        "stack_step": StackStep,
        "unstack_step": UnstackStep,
        "return_step": ReturnStep,
        "group_step": GroupStep,
        "order_constraint": OrderConstraint,
        "starts_with_constraint": StartsWithConstraint,
        "contiguous_constraint": ContiguousConstraint,
        "alternate_constraint": AlternateConstraint,
        "count_goal": CountGoal,
        "cube_set": CubeSet,
        "move_set": MoveSet,
    }
    for name, cls in classes.items():
        props = defs[name]["properties"]
        fields = dataclasses.fields(cls)
        assert set(props) == {f.metadata.get("json", f.name) for f in fields}, name
        docs = field_docs(cls)
        for f in fields:
            if f.name in docs:
                assert props[f.metadata.get("json", f.name)]["description"] == docs[f.name]
        required = {
            f.metadata.get("json", f.name)
            for f in fields
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        }
        assert required <= set(defs[name].get("required", [])), name
    assert defs["unstack_step"]["properties"]["from"]["items"] == {"$ref": "#/$defs/plate"}
    assert defs["move_step"]["properties"]["count"]["oneOf"][0]["minimum"] == 1
    assert defs["target"]["enum"] == [t.value for t in Target]


def test_every_written_key_is_in_the_schema():
    """to_dict writes only keys the schema declares (the JSON forms and the schema agree)."""
    defs = program_schema()["$defs"]
    for step in FULL.steps:
        data = step_to_dict(step)
        name = {
            "sort": "sort_step",
            "move": "move_step",
            "stack": "stack_step",
            "unstack": "unstack_step",
            "return": "return_step",
            "group": "group_step",
        }[data["op"]]
        assert set(data) <= set(defs[name]["properties"]), data
