"""The JSON Schema of a task program, generated from the dataclasses.

Nothing here restates the language: each dataclass of :mod:`.selections`, :mod:`.steps`,
:mod:`.constraints`, :mod:`.goals` and :mod:`.task` becomes one object in ``$defs``, each enum of
:mod:`.vocabulary` one string enumeration, each field one property, typed from its
annotation, described by its docstring, named and bounded by its :func:`json_field`
metadata. A field without a default is required; ``op`` and ``kind`` (``Literal``
fields) are the discriminators. scripts/export_program_schema.py publishes the
result as docs/task-program.schema.json.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
import textwrap
import types
from enum import Enum
from functools import cache
from typing import Any, Literal, Union, get_args, get_origin, get_type_hints

from langrobot.planning.program.constraints import Constraint, CountGoal
from langrobot.planning.program.goals import GoalCondition
from langrobot.planning.program.steps import SimpleStep, Step
from langrobot.planning.program.task import TaskProgram
from langrobot.planning.program.vocabulary import PROGRAM_VERSION

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

_UNIONS: dict[Any, str] = {
    Step: "step",
    SimpleStep: "simple_step",
    Constraint: "constraint",
    GoalCondition: "goal_condition",
}
"""Union aliases that get a named definition (``oneOf`` their members)."""


def _snake(name: str) -> str:
    out = [name[0].lower()]
    for ch in name[1:]:
        out.append("_" + ch.lower() if ch.isupper() else ch)
    return "".join(out)


def _first_paragraph(doc: str | None) -> str | None:
    if not doc:
        return None
    return " ".join(inspect.cleandoc(doc).split("\n\n")[0].split())


@cache
def field_docs(cls: type) -> dict[str, str]:
    """The docstring written under each attribute of a class (``x: int`` then ``\"\"\"...\"\"\"``)."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
    body = tree.body[0].body  # type: ignore[attr-defined]
    docs: dict[str, str] = {}
    for here, after in zip(body, body[1:], strict=False):
        if (
            isinstance(here, ast.AnnAssign)
            and isinstance(here.target, ast.Name)
            and isinstance(after, ast.Expr)
            and isinstance(after.value, ast.Constant)
            and isinstance(after.value.value, str)
        ):
            docs[here.target.id] = " ".join(inspect.cleandoc(after.value.value).split())
    return docs


class _Builder:
    """Collects ``$defs`` while translating annotations."""

    def __init__(self) -> None:
        self.defs: dict[str, dict[str, Any]] = {}

    def ref(self, name: str) -> dict[str, Any]:
        return {"$ref": f"#/$defs/{name}"}

    def enum(self, cls: type[Enum]) -> dict[str, Any]:
        name = _snake(cls.__name__)
        if name not in self.defs:
            self.defs[name] = {"type": "string", "enum": [m.value for m in cls]}
            doc = _first_paragraph(cls.__doc__)
            if doc:
                self.defs[name]["description"] = doc
        return self.ref(name)

    def union(self, hint: Any) -> dict[str, Any]:
        name = _UNIONS[hint]
        if name not in self.defs:
            self.defs[name] = {}  # reserve the name before recursing
            members = [self.type(arg, {}) for arg in get_args(hint)]
            self.defs[name] = {"oneOf": members}
        return self.ref(name)

    def dataclass(self, cls: type) -> dict[str, Any]:
        name = _snake(cls.__name__)
        if name not in self.defs:
            self.defs[name] = {}  # reserve the name before recursing
            self.defs[name] = self.object(cls)
        return self.ref(name)

    def object(self, cls: type) -> dict[str, Any]:
        hints = get_type_hints(cls)
        docs = field_docs(cls)
        props: dict[str, Any] = {}
        required: list[str] = []
        for f in dataclasses.fields(cls):
            key = f.metadata.get("json", f.name)
            hint = hints[f.name]
            schema = self.type(hint, dict(f.metadata))
            if f.name in docs:
                schema = {**schema, "description": docs[f.name]}
            default = _json_default(f)
            if default is not None:
                schema["default"] = default
            props[key] = schema
            no_default = (
                f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
            )
            if no_default or get_origin(hint) is Literal:
                required.append(key)
        # the discriminator first, as the JSON form writes it
        first = [k for k in props if k in ("op", "kind")]
        props = {k: props[k] for k in first + [k for k in props if k not in first]}
        required = [k for k in required if k in first] + [k for k in required if k not in first]
        out: dict[str, Any] = {"type": "object"}
        doc = _first_paragraph(cls.__doc__)
        if doc:
            out["description"] = doc
        out["properties"] = props
        if required:
            out["required"] = required
        out["additionalProperties"] = False
        return out

    def type(self, hint: Any, meta: dict[str, Any]) -> dict[str, Any]:
        if hint in _UNIONS:
            return self.union(hint)
        origin = get_origin(hint)
        if origin is Literal:
            values = get_args(hint)
            return {"const": values[0]} if len(values) == 1 else {"enum": list(values)}
        if origin in (Union, types.UnionType):
            args = [a for a in get_args(hint) if a is not type(None)]
            if len(args) == 1:  # X | None: optional, null is not written
                return self.type(args[0], meta)
            if all(isinstance(a, type) and issubclass(a, Enum) for a in args):
                return {"type": "string", "enum": [m.value for a in args for m in a]}
            return {"oneOf": [self.type(a, meta) for a in args]}
        if origin is tuple:
            item = get_args(hint)[0]
            out: dict[str, Any] = {"type": "array", "items": self.type(item, {})}
            if "min_items" in meta:
                out["minItems"] = meta["min_items"]
            return out
        if hint is bool:
            return {"type": "boolean"}
        if hint is int:
            out = {"type": "integer"}
            if "minimum" in meta:
                out["minimum"] = meta["minimum"]
            return out
        if hint is str:
            length = meta.get("min_length", 1)
            return {"type": "string", "minLength": length} if length else {"type": "string"}
        if isinstance(hint, type) and issubclass(hint, Enum):
            return self.enum(hint)
        if dataclasses.is_dataclass(hint):
            return self.dataclass(hint)  # type: ignore[arg-type]
        raise TypeError(f"no JSON Schema for the annotation {hint!r}")  # a new field type


def _json_default(f: dataclasses.Field[Any]) -> Any:
    """The field's default in JSON when it is a plain value worth telling a writer, else None."""
    value = f.default
    if value is dataclasses.MISSING or value is None or value is False or f.name in ("op", "kind"):
        return None
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, tuple):
        return [v.value if isinstance(v, Enum) else v for v in value] or None
    if isinstance(value, bool | int | str):
        return value
    return None


def program_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a task program's JSON form."""
    builder = _Builder()
    top = builder.object(TaskProgram)
    builder.dataclass(CountGoal)
    props = {"version": {"const": PROGRAM_VERSION, "description": "the JSON form's version"}}
    props.update(top["properties"])
    return {
        "$schema": SCHEMA_DIALECT,
        "title": "langrobot task program",
        "description": top.get("description", ""),
        "type": "object",
        "properties": props,
        "required": top.get("required", []),
        "additionalProperties": False,
        "$defs": dict(sorted(builder.defs.items())),
    }
