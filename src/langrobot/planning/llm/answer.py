"""The model's answer as data: the JSON Schema it is held to, and the JSON taken from its text.

Nothing here runs the answer: it is parsed as JSON and handed to the compiler or the
validator like any other plan. Two schemas are derived from the published ones:

- :func:`answer_schema`: what the model may answer in a mode, a task program (or a skill
  plan) or a refusal ``{"warning": ...}``, as one object;
- :func:`strict_schema`: the same in the subset that strict structured output accepts
  (every property required, optional ones nullable, no ``oneOf``/``const``/bounds).
  :func:`drop_nulls` turns such an answer back into the published form.
"""

from __future__ import annotations

import copy
import json
import math
import re
from typing import Any

from langrobot.planning.llm.config import LLMMode
from langrobot.planning.program import CubeSet, MoveStep, program_schema, step_to_dict
from langrobot.planning.program.vocabulary import RefOrder, Source, Target
from langrobot.plans.refusal import REFUSAL_PREFIX
from langrobot.plans.registry import Registry
from langrobot.plans.validator import MAX_PLAN_STEPS
from langrobot.runtime import JSON
from langrobot.world.locations import Color
from langrobot.world.state import WorldState

WARNING_SCHEMA: JSON = {
    "type": "string",
    "description": f'a refusal: "{REFUSAL_PREFIX}<reason>"',
}


MAX_QUESTION_CHOICES = 9
"""At most this many choices in a question of the model (as the offline planner's)."""


def question_schema(program: JSON) -> JSON:
    """A question of the model instead of a program: what it asks, and 2 to
    :data:`MAX_QUESTION_CHOICES` choices, each a label and the task ``program`` (a
    ``$ref`` to the program's definition) that choice means."""
    choice = {
        "type": "object",
        "description": "one reading of the instruction: a label for the person, and its program",
        "properties": {
            "label": {"type": "string", "description": "the choice in a few words"},
            "program": program,
        },
        "required": ["label", "program"],
        "additionalProperties": False,
    }
    return {
        "type": "object",
        "description": (
            "a question instead of a program, when the instruction can be read in several "
            "ways with different results, or leaves out what must be known; every choice's "
            "program is compiled and validated like an answer"
        ),
        "properties": {
            "question": {"type": "string", "description": "the question for the person"},
            "choices": {
                "type": "array",
                "items": choice,
                "minItems": 2,
                "maxItems": MAX_QUESTION_CHOICES,
            },
        },
        "required": ["question", "choices"],
        "additionalProperties": False,
    }


def answer_schema(mode: LLMMode, registry: Registry) -> JSON:
    """The JSON Schema of an answer: a program (or plan) object, or ``{"warning": str}``;
    in ``program`` mode also a question whose choices are programs (:func:`question_schema`)."""
    if mode is LLMMode.PROGRAM:
        body = program_schema()
    else:
        body = registry.plan_schema()["oneOf"][0]
        body = {**body, "title": "langrobot skill plan"}
    refusal = {
        "type": "object",
        "properties": {"warning": WARNING_SCHEMA},
        "required": ["warning"],
        "additionalProperties": False,
    }
    defs = body.pop("$defs", None) if "$defs" in body else None
    body = {k: v for k, v in body.items() if k not in ("$schema",)}
    options: list[JSON] = [body, refusal]
    if mode is LLMMode.PROGRAM:  # the program is named once: an answer, or each choice
        defs = {"program": {k: v for k, v in body.items() if k != "title"}, **(defs or {})}
        program = {"$ref": "#/$defs/program"}
        options = [program, refusal, question_schema(program)]
    schema: JSON = {"anyOf": options}
    if defs:
        schema["$defs"] = defs
    return schema


_DROP = {
    "$schema",
    "title",
    "default",
    "minItems",
    "maxItems",
    "minLength",
    "maxLength",
    "minimum",
    "maximum",
}


def strict_schema(schema: JSON) -> JSON:
    """``schema`` in the strict structured-output subset, with an object at the root.

    The root's alternatives (program or refusal) are merged into one object whose
    properties are all nullable: ``drop_nulls`` of a valid answer is then one of them.
    Bounds and ``oneOf`` exclusivity are left to langrobot's own checks.
    """
    schema = copy.deepcopy(schema)
    defs = schema.pop("$defs", {})
    root = schema
    options = [
        defs.get(o["$ref"].rsplit("/", 1)[-1], o) if isinstance(o, dict) and "$ref" in o else o
        for o in root.get("anyOf") or ()
    ]
    if options and all(isinstance(o, dict) and "properties" in o for o in options):
        props: JSON = {}
        for option in options:
            props.update(option["properties"])
        root = {
            "type": "object",
            "properties": props,
            "required": [],
            "additionalProperties": False,
        }
    out = _strict(root)
    if defs:
        out["$defs"] = {name: _strict(d) for name, d in defs.items()}
    return out


_ROLE = re.compile(r":[a-z]+:`~?([^`]+)`")
_LITERAL = re.compile(r"``([^`]+)``")


def plain(text: str) -> str:
    """A docstring-style description without reStructuredText markup (for the model)."""
    return _LITERAL.sub(r"\1", _ROLE.sub(lambda m: m.group(1).rsplit(".", 1)[-1], text))


def _strict(node: Any) -> Any:
    if isinstance(node, list):
        return [_strict(n) for n in node]
    if not isinstance(node, dict):
        return node
    if "$ref" in node:  # strict mode allows no keywords beside a reference
        return {"$ref": node["$ref"]}
    node = {k: v for k, v in node.items() if k not in _DROP}
    if isinstance(node.get("description"), str):
        node["description"] = plain(node["description"])
    if "oneOf" in node:
        node["anyOf"] = node.pop("oneOf")
    if "const" in node:
        value = node.pop("const")
        node["enum"] = [value]
        if "type" not in node:
            node["type"] = _json_type(value)
    out = {k: (_strict(v) if k != "properties" else v) for k, v in node.items()}
    if "properties" in node:
        required = set(node.get("required", []))
        props = {}
        for name, sub in node["properties"].items():
            sub = _strict(sub)
            props[name] = sub if name in required else _nullable(sub)
        out["properties"] = props
        out["required"] = list(props)
        out["additionalProperties"] = False
        out["type"] = "object"
    return out


def _nullable(node: JSON) -> JSON:
    if node.get("type") == "null":
        return node
    options = node.get("anyOf")
    if options is not None and len(node) == 1:
        if any(o.get("type") == "null" for o in options):
            return node
        return {"anyOf": [*options, {"type": "null"}]}
    return {"anyOf": [node, {"type": "null"}]}


def _json_type(value: Any) -> str:
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "number"
    return "string"


def drop_nulls(value: Any) -> Any:
    """Remove every ``"key": null`` member, recursively (strict output's "not given")."""
    if isinstance(value, dict):
        return {k: drop_nulls(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [drop_nulls(v) for v in value]
    return value


# --- how large an answer may be ---------------------------------------------------------------

SKILLS_PER_CUBE = 3
"""A cube moved by a plan costs at least a search, a pick and a place."""
MAX_PROGRAM_STEPS = MAX_PLAN_STEPS // SKILLS_PER_CUBE
"""The most steps (group sub-steps counted) an LLM's task program may have: a plan of at
most ``MAX_PLAN_STEPS`` skills moves at most this many cubes. Checked before compiling
(the compiler's search goes one level deeper per step)."""
CHARS_PER_TOKEN = 3.0
"""Characters of answer JSON per token, on the safe side (BPE tokenizers of current
models give 3.5 to 4 on such JSON)."""
TOKEN_MARGIN = 1.5
"""The budget over the estimate, for spacing, key order and a model's own wording."""
TOKEN_FLOOR = 256
"""Tokens added on top: a refusal, a sentence before the JSON, a reasoning preamble."""


def program_size_problem(data: JSON) -> str | None:
    """Why an answer's task program is too large to compile, or None (a linear count)."""
    steps = data.get("steps")
    if not isinstance(steps, list):
        return None
    count = len(steps) + sum(
        len(s["steps"]) for s in steps if isinstance(s, dict) and isinstance(s.get("steps"), list)
    )
    if count <= MAX_PROGRAM_STEPS:
        return None
    return (
        f"the task program has {count:,} steps (group sub-steps counted); at most "
        f"{MAX_PROGRAM_STEPS} are allowed (a plan of at most {MAX_PLAN_STEPS} skills moves at "
        f"most {MAX_PROGRAM_STEPS} cubes); one step can move many cubes, such as "
        '{"op": "sort"} or {"op": "move", "count": "all", ...}'
    )


def _longest(values: Any) -> str:
    return max((str(v) for v in values), key=len)


def longest_step_chars(mode: LLMMode, registry: Registry) -> int:
    """Characters of the longest one-cube step an answer in ``mode`` can hold: a move
    step with every field at its longest value, or the registry's longest skill call."""
    if mode is LLMMode.PROGRAM:
        step = MoveStep(
            to=Target(_longest(Target)),
            cubes=CubeSet(colors=(Color(_longest(Color)),), sources=(Source(_longest(Source)),)),
            order=RefOrder(_longest(RefOrder)),
            id=f"s{MAX_PROGRAM_STEPS}",
            bind=f"b{MAX_PROGRAM_STEPS}",
        )
        return len(json.dumps(step_to_dict(step)))
    longest = 0
    for skill in registry.skills.values():
        call: JSON = {"behaviour": skill.name}
        for name, param in skill.params.items():
            value = _longest(param.allowed_values) if param.allowed_values else "x" * 16
            call[name] = [value] if param.is_list else value
        longest = max(longest, len(json.dumps(call)))
    return longest


def answer_token_budget(mode: LLMMode, state: WorldState, registry: Registry) -> int:
    """``max_tokens`` for an answer on ``state``: the largest answer that moves every
    cube of the scene once, each in the longest one-cube step
    (:func:`longest_step_chars`), at :data:`CHARS_PER_TOKEN`, times
    :data:`TOKEN_MARGIN`, plus :data:`TOKEN_FLOOR`. (A program needs one step per
    cube at most for that; a skill plan a scan and three skills per cube.)"""
    cubes = max(len(state.cubes), 1)
    steps = cubes + 1 if mode is LLMMode.PROGRAM else 1 + SKILLS_PER_CUBE * cubes
    chars = 40 + steps * (longest_step_chars(mode, registry) + 2)
    return TOKEN_FLOOR + math.ceil(chars / CHARS_PER_TOKEN * TOKEN_MARGIN)


# --- JSON from text --------------------------------------------------------------------------

_THINK = re.compile(r"<think>.*?</think>", re.DOTALL | re.IGNORECASE)
_FENCE = re.compile(r"```[a-zA-Z0-9_-]*[ \t]*\n(.*?)```", re.DOTALL)


class AnswerError(ValueError):
    """The answer holds no usable JSON object; the message says what was found."""


def extract_json(text: str) -> JSON:
    """The JSON object in a model's text: the whole text, a markdown fence, or the first
    balanced ``{...}`` that parses. Reasoning blocks (``<think>...</think>``) are skipped."""
    if not text or not text.strip():
        raise AnswerError("the answer is empty")
    body = _THINK.sub("", text).strip()
    candidates = [body, *(m.group(1).strip() for m in _FENCE.finditer(body))]
    first_error: str | None = None
    for candidate in candidates:
        try:
            value = json.loads(candidate)
        except RecursionError:
            raise AnswerError("the answer's JSON nests too deeply") from None
        except json.JSONDecodeError as exc:
            first_error = first_error or f"{exc.msg} at line {exc.lineno} column {exc.colno}"
            continue
        if isinstance(value, dict):
            return value
        raise AnswerError(f"the answer is JSON but not an object (it is a {type(value).__name__})")
    decoder = json.JSONDecoder()
    for match in re.finditer(r"\{", body):
        try:
            value, _ = decoder.raw_decode(body, match.start())
        except RecursionError:
            raise AnswerError("the answer's JSON nests too deeply") from None
        except json.JSONDecodeError:
            continue
        if isinstance(value, dict):
            return value
    if "{" in body:
        raise AnswerError(f"the answer's JSON is not valid ({first_error}); it may be cut off")
    raise AnswerError("the answer holds no JSON object")


# --- the schema in words (for the prompt) --------------------------------------------------


def describe_schema(schema: JSON) -> str:
    """A compact, line-per-definition rendering of a JSON Schema for the prompt.

    ``{"op": "move", "to": target, "count"?: count}`` reads: ``op`` and ``to`` are
    required, ``count`` optional; names refer to definitions listed below.
    """
    defs = schema.get("$defs", {})
    lines = [f"answer: {_type_text(schema, defs)}"]
    for name, node in defs.items():
        text = _type_text(node, defs, top=True)
        desc = plain(node.get("description") or "")
        lines.append(f"{name}: {text}" + (f"  -- {desc}" if desc and "enum" in node else ""))
    return "\n".join(lines)


def _type_text(node: Any, defs: JSON, top: bool = False) -> str:
    if not isinstance(node, dict):
        return "any"
    if "$ref" in node:
        return node["$ref"].rsplit("/", 1)[-1]
    for key in ("oneOf", "anyOf"):
        if key in node:
            parts = [_type_text(o, defs) for o in node[key]]
            if top and any(len(p) > 40 for p in parts):
                return "one of\n" + "\n".join(f"  {p}" for p in parts)
            return " | ".join(parts)
    if "const" in node:
        return json.dumps(node["const"])
    if "enum" in node:
        return " | ".join(json.dumps(v) for v in node["enum"])
    kind = node.get("type")
    if kind == "array":
        return f"[{_type_text(node.get('items', {}), defs)}, ...]"
    if kind == "object" or "properties" in node:
        required = set(node.get("required", []))
        fields = [
            f'"{name}"{"" if name in required else "?"}: {_type_text(sub, defs)}'
            for name, sub in node.get("properties", {}).items()
        ]
        text = "{" + ", ".join(fields) + "}"
        if node.get("description"):
            text += f"  -- {plain(node['description'])}"
        return text
    if kind == "integer" and "minimum" in node:
        return f"integer >= {node['minimum']}"
    return str(kind or "any")
