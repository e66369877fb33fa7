"""The plan validator: structure against the registry's schema, meaning by a dry run.

Every plan passes through :func:`validate_plan` before anything moves. The dry run
applies each step to a copy of the world state with the world model's effects, so
the predicted final state and moves are exactly what the model says the plan does.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from langrobot.plans.limits import DEFAULT_LIMITS, InputLimitError, JsonLimits, loads_json
from langrobot.plans.registry import Registry, load_registry, schema_error
from langrobot.world.effects import FailureReason, SkillFailure, apply_step
from langrobot.world.state import WorldState

MAX_PLAN_STEPS = 500
"""The most steps a plan may have. The longest thesis plan has 31 (sorting six cubes
with stacking sequences); a plan longer than this is rejected before it runs."""


@dataclass(frozen=True)
class StepError:
    """One problem with a plan, tied to a step when it has one (1-based, as people count)."""

    step: int | None
    behaviour: str | None
    message: str
    reason: FailureReason = FailureReason.INVALID_PLAN

    def __str__(self) -> str:
        if self.step is None:
            return self.message
        return f"step {self.step} {self.behaviour or '?'}: {self.message}"

    def to_dict(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "behaviour": self.behaviour,
            "message": self.message,
            "reason": self.reason.value,
        }


@dataclass
class ValidationResult:
    """The verdict on a plan, and what the world model predicts it does."""

    ok: bool
    errors: list[StepError] = field(default_factory=list)
    refusal: str | None = None
    """The planner's warning text when the plan is a refusal (``{"warning": ...}``)."""
    predicted: WorldState | None = None
    """The state after the dry run (None when the structure is invalid)."""

    @property
    def message(self) -> str:
        if self.refusal is not None:
            return f"refused: {self.refusal}"
        return "; ".join(str(e) for e in self.errors) if self.errors else "valid"

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "ok": self.ok,
            "errors": [e.to_dict() for e in self.errors],
            "refusal": self.refusal,
        }
        if self.predicted is not None:
            out["predicted_final"] = self.predicted.final()
            out["predicted_moves"] = [m.to_dict() for m in self.predicted.moves]
        return out


def parse_plan(text: str | bytes | dict, limits: JsonLimits = DEFAULT_LIMITS) -> dict[str, Any]:
    """Parse a plan's JSON text (or pass a dict through) under ``limits`` (size, nesting
    depth, number length; see :mod:`langrobot.plans.limits`); raises ValueError
    (:class:`~langrobot.plans.limits.InputLimitError`) with a clear message."""
    if isinstance(text, dict):
        return text
    data = loads_json(text, limits, what="the plan")
    if not isinstance(data, dict):
        raise InputLimitError('a plan is a JSON object: {"children": [...]} or {"warning": "..."}')
    return data


def _structure_errors(plan: Any, registry: Registry) -> list[StepError]:
    if not isinstance(plan, dict):
        return [
            StepError(
                None, None, 'a plan is a JSON object: {"children": [...]} or {"warning": "..."}'
            )
        ]
    keys = set(plan)
    if keys not in ({"children"}, {"warning"}):
        return [
            StepError(
                None,
                None,
                f"a plan has exactly one key, 'children' or 'warning'; got {sorted(keys)}",
            )
        ]
    if "warning" in plan:
        if not isinstance(plan["warning"], str) or not plan["warning"].strip():
            return [StepError(None, None, "'warning' must be a non-empty string")]
        return []
    children = plan["children"]
    if not isinstance(children, list) or not children:
        return [StepError(None, None, "'children' must be a non-empty list of steps")]
    if len(children) > MAX_PLAN_STEPS:
        return [
            StepError(
                None,
                None,
                f"the plan has {len(children):,} steps; at most {MAX_PLAN_STEPS} are allowed",
            )
        ]
    errors: list[StepError] = []
    for i, step in enumerate(children, start=1):
        if not isinstance(step, dict) or "behaviour" not in step:
            errors.append(StepError(i, None, 'each step is an object with a "behaviour" key'))
            continue
        name = step["behaviour"]
        if name not in registry.skills:
            errors.append(
                StepError(
                    i,
                    str(name),
                    f"unknown behaviour {name!r}; allowed: {', '.join(registry.names)}",
                )
            )
            continue
        spec = registry.skills[name]
        errors.extend(StepError(i, name, problem) for problem in spec.step_problems(step))
    if not errors:
        # the per-step checks above mirror the derived schema; the schema is the final word
        problem = schema_error(plan, registry.plan_schema())
        if problem is not None:  # pragma: no cover - defensive
            errors.append(
                StepError(None, None, f"plan does not match the registry schema: {problem}")
            )
    return errors


def validate_plan(
    plan: Any, state: WorldState, registry: Registry | None = None
) -> ValidationResult:
    """Check a plan's structure and dry-run it on a copy of ``state``.

    ``state`` is not changed. A refusal plan is reported with ``ok=False`` and
    :attr:`ValidationResult.refusal` set.
    """
    registry = registry or load_registry()
    errors = _structure_errors(plan, registry)
    if errors:
        return ValidationResult(ok=False, errors=errors)
    if "warning" in plan:
        return ValidationResult(ok=False, refusal=plan["warning"], predicted=state.copy())
    sim = state.copy()
    for i, step in enumerate(plan["children"], start=1):
        try:
            apply_step(sim, step)
        except SkillFailure as exc:
            return ValidationResult(
                ok=False,
                errors=[StepError(i, step["behaviour"], str(exc), exc.reason)],
                predicted=sim,
            )
    if sim.held is not None:
        return ValidationResult(
            ok=False,
            errors=[
                StepError(
                    None,
                    None,
                    f"the plan ends with {sim.held} still on the suction cup; end every pick with a PlaceCube",
                    FailureReason.PLACE_INVALID,
                )
            ],
            predicted=sim,
        )
    return ValidationResult(ok=True, predicted=sim)
