"""Plan JSON -> Behaviour Tree (thesis section 2.6).

The thesis's plan ``{"children": [step, ...]}`` becomes a root
``py_trees.composites.Sequence(memory=True)`` whose children are the steps, one
skill behaviour per step, in order. The behaviour class of each step is the one
the registry names (``class:``), so the registry stays the single list of skills.
"""

from __future__ import annotations

import importlib
from typing import Any

import py_trees

from langrobot.errors import PlanError, RegistryError
from langrobot.skills.context import SkillContext
from langrobot.skills.skill import Skill

ROOT_NAME = "plan"
"""Name of the root Sequence."""


def skill_class(class_path: str) -> type[Skill]:
    """Import the behaviour class a registry entry names (``module.Class``)."""
    module_name, _, cls_name = class_path.rpartition(".")
    try:
        cls = getattr(importlib.import_module(module_name), cls_name)
    except (ImportError, AttributeError):
        raise RegistryError(f"registry class {class_path!r} cannot be imported") from None
    if not (isinstance(cls, type) and issubclass(cls, Skill)):
        raise RegistryError(f"registry class {class_path!r} is not a langrobot skill behaviour")
    return cls


def build_tree(plan: dict[str, Any], ctx: SkillContext) -> py_trees.composites.Sequence:
    """The tree of a (validated) plan; ``setup()`` of every node checks its parameters.

    Raises :class:`PlanError` naming the step when a step is not in the registry
    or its parameters are not allowed.
    """
    children = plan.get("children") if isinstance(plan, dict) else None
    if not isinstance(children, list) or not children:
        raise PlanError("a plan to execute needs a non-empty 'children' list")
    root = py_trees.composites.Sequence(name=ROOT_NAME, memory=True)
    for index, step in enumerate(children, start=1):
        name = step.get("behaviour") if isinstance(step, dict) else None
        try:
            spec = ctx.registry.skill(str(name))
        except RegistryError as exc:
            raise PlanError(f"step {index} {name}: {exc}") from None
        cls = skill_class(spec.class_path)
        root.add_child(cls(step, index=index, ctx=ctx))
    for node in root.iterate():
        node.setup()
    return root


def skills_of(root: py_trees.behaviour.Behaviour) -> list[Skill]:
    """The skill nodes of a tree, in plan order."""
    return [node for node in root.iterate() if isinstance(node, Skill)]


def shutdown_tree(root: py_trees.behaviour.Behaviour) -> None:
    """Release every node's resources (blackboard clients)."""
    for node in root.iterate():
        node.shutdown()
