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
import re
from typing import Any

from langrobot.planning.llm.config import LLMMode
from langrobot.planning.program import program_schema
from langrobot.plans.refusal import REFUSAL_PREFIX
from langrobot.plans.registry import Registry

JSON = dict[str, Any]

WARNING_SCHEMA: JSON = {
    "type": "string",
    "description": f'a refusal: "{REFUSAL_PREFIX}<reason>"',
}


def answer_schema(mode: LLMMode, registry: Registry) -> JSON:
    """The JSON Schema of an answer: a program (or plan) object, or ``{"warning": str}``."""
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
    schema: JSON = {"anyOf": [body, refusal]}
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
    if "anyOf" in root and all(isinstance(o, dict) and "properties" in o for o in root["anyOf"]):
        props: JSON = {}
        for option in root["anyOf"]:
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
