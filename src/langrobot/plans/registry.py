"""Load the skill registry (``registry.yaml``) and answer questions about it.

Importable without py_trees or MuJoCo: the planning layer derives the plan JSON
Schema and the LLM prompt from it, the bt layer builds trees from it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cache, lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from langrobot.errors import RegistryError, choices
from langrobot.shipped import shipped_yaml


@lru_cache(maxsize=256)
def _checker(schema_json: str) -> Any:
    """A compiled JSON Schema validator (``jsonschema.validate`` re-checks the schema each call)."""
    schema = json.loads(schema_json)
    return jsonschema.validators.validator_for(schema)(schema)


def schema_error(instance: Any, schema: dict[str, Any]) -> str | None:
    """The best-matching JSON Schema error message for ``instance``, or None when it is valid."""
    error = jsonschema.exceptions.best_match(
        _checker(json.dumps(schema, sort_keys=True)).iter_errors(instance)
    )
    return None if error is None else error.message


@dataclass(frozen=True)
class ParamSpec:
    """One skill parameter: its type string, whether it is required, its allowed values."""

    name: str
    type: str
    required: bool
    allowed_values: tuple[str, ...]
    description: str = ""

    @property
    def is_list(self) -> bool:
        return self.type.startswith("list[")

    @property
    def nullable(self) -> bool:
        return "null" in self.type.split("|")

    def allows(self, value: Any) -> bool:
        """Whether ``value`` matches :meth:`json_schema`, decided without a schema
        validator (a plan's every parameter is checked, several times while it is
        planned): an allowed string, a non-empty list of them, or null, as the type says.
        The whole plan's schema is still checked by the validator."""
        for part in self.type.split("|"):
            if part.startswith("list["):
                if isinstance(value, list) and value and all(self._allowed(v) for v in value):
                    return True
            elif part == "string":
                if self._allowed(value):
                    return True
            elif part == "null" and value is None:
                return True
        return False

    def _allowed(self, value: Any) -> bool:
        return isinstance(value, str) and value in self.allowed_values

    def json_schema(self) -> dict[str, Any]:
        """The JSON Schema of this parameter's value."""
        item = {"type": "string", "enum": list(self.allowed_values)}
        options: list[dict[str, Any]] = []
        parts = self.type.split("|")
        for part in parts:
            if part.startswith("list["):
                options.append({"type": "array", "items": item, "minItems": 1})
            elif part == "string":
                options.append(item)
            elif part == "null":
                options.append({"type": "null"})
        return options[0] if len(options) == 1 else {"anyOf": options}


@dataclass(frozen=True)
class SkillSpec:
    """One skill of the registry."""

    name: str
    class_path: str
    description: str
    params: dict[str, ParamSpec]
    reads: tuple[str, ...]
    writes: tuple[str, ...]
    time_limit_s: float

    def step_problems(self, step: dict[str, Any]) -> list[str]:
        """What is wrong with a step's parameters by the registry (empty when nothing is)."""
        problems: list[str] = []
        for key in step:
            if key != "behaviour" and key not in self.params:
                allowed = ", ".join(self.params) or "none"
                problems.append(f"unknown parameter {key!r}; {self.name} takes: {allowed}")
        for pname, pspec in self.params.items():
            if pname not in step:
                if pspec.required:
                    problems.append(f"missing required parameter {pname!r}")
                continue
            if not pspec.allows(step[pname]):
                problems.append(
                    f"{pname}={step[pname]!r} is not allowed; allowed values: "
                    f"{', '.join(pspec.allowed_values)} (type {pspec.type})"
                )
        return problems

    def json_schema(self) -> dict[str, Any]:
        """The JSON Schema of one plan step calling this skill."""
        props: dict[str, Any] = {"behaviour": {"const": self.name}}
        props.update({p.name: p.json_schema() for p in self.params.values()})
        return {
            "type": "object",
            "properties": props,
            "required": ["behaviour", *[p.name for p in self.params.values() if p.required]],
            "additionalProperties": False,
        }


@dataclass(frozen=True)
class Registry:
    """The loaded registry: skills by name, in file order."""

    skills: dict[str, SkillSpec]
    version: int = 1
    source: str = field(default="", compare=False)
    text: str = field(default="", compare=False, repr=False)

    def skill(self, name: str) -> SkillSpec:
        """The skill called ``name``; raises :class:`RegistryError` listing the skills."""
        try:
            return self.skills[name]
        except KeyError:
            raise RegistryError(
                f"unknown behaviour {name!r}; allowed: {choices(self.skills)}"
            ) from None

    @property
    def names(self) -> list[str]:
        return list(self.skills)

    def plan_schema(self) -> dict[str, Any]:
        """JSON Schema of a plan: ``{"children": [step, ...]}`` or ``{"warning": str}``."""
        steps = [s.json_schema() for s in self.skills.values()]
        return {
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": "langrobot skill plan",
            "oneOf": [
                {
                    "type": "object",
                    "properties": {
                        "children": {"type": "array", "items": {"oneOf": steps}, "minItems": 1}
                    },
                    "required": ["children"],
                    "additionalProperties": False,
                },
                {
                    "type": "object",
                    "properties": {"warning": {"type": "string", "minLength": 1}},
                    "required": ["warning"],
                    "additionalProperties": False,
                },
            ],
        }


def _parse(data: Any, source: str, text: str) -> Registry:
    if not isinstance(data, dict) or not isinstance(data.get("skills"), list):
        raise RegistryError(f"{source}: a registry is a mapping with a 'skills' list")
    skills: dict[str, SkillSpec] = {}
    for i, raw in enumerate(data["skills"]):
        try:
            name = raw["name"]
            params = {
                pname: ParamSpec(
                    name=pname,
                    type=str(p.get("type", "string")),
                    required=bool(p.get("required", False)),
                    allowed_values=tuple(
                        str(v) for v in p.get("allowed_values", p.get("enum", []))
                    ),
                    description=str(p.get("description", "")),
                )
                for pname, p in (raw.get("params") or {}).items()
            }
            bb = raw.get("blackboard") or {}
            skills[name] = SkillSpec(
                name=name,
                class_path=raw["class"],
                description=str(raw.get("description", "")),
                params=params,
                reads=tuple(bb.get("reads", [])),
                writes=tuple(bb.get("writes", [])),
                time_limit_s=float(raw.get("time_limit_s", 30.0)),
            )
        except (KeyError, TypeError, AttributeError) as exc:
            raise RegistryError(f"{source}: skill #{i + 1} is malformed ({exc})") from None
    return Registry(skills=skills, version=int(data.get("version", 1)), source=source, text=text)


def load_registry(path: str | Path | None = None) -> Registry:
    """Load a registry file; with no path, the one shipped in the package (cached)."""
    if path is None:
        return _default_registry()
    p = Path(path)
    text = p.read_text()
    return _parse(yaml.safe_load(text), str(p), text)


@cache
def _default_registry() -> Registry:
    text = resources.files("langrobot.plans").joinpath("registry.yaml").read_text()
    return _parse(shipped_yaml(text), "langrobot/plans/registry.yaml", text)
