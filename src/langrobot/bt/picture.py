"""Pictures of a plan's Behaviour Tree, to .svg, .png or .dot.

The tree drawn is the one the executor would build: a root
``Sequence("plan", memory=True)`` with one node per step, named as the executor
names them (``3 PlaceCube(target_loc=red plane)``), so a picture and a run's
tree view read the same. The nodes are plain py_trees behaviours: drawing needs
no cell. ``.svg`` and ``.png`` are drawn top-down by :mod:`langrobot.bt.drawing`
(the steps in rows that wrap at 1,400 px, the dashboard's layout), with no
Graphviz; ``.dot`` is py_trees' own Graphviz text, for those who want to lay it
out themselves.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import py_trees

from langrobot.bt import drawing
from langrobot.bt.builder import ROOT_NAME
from langrobot.errors import PlanError
from langrobot.skills.skill import node_name

PictureFormat = Literal["dot", "svg", "png"]
FORMATS: tuple[PictureFormat, ...] = ("dot", "svg", "png")


def plan_tree(plan: dict[str, Any]) -> py_trees.composites.Sequence:
    """The tree of a plan's steps, for drawing (not for ticking)."""
    children = plan.get("children") if isinstance(plan, dict) else None
    if not isinstance(children, list) or not children:
        raise PlanError("only a plan with steps has a tree to draw (a refusal has none)")
    root = py_trees.composites.Sequence(name=ROOT_NAME, memory=True)
    for index, step in enumerate(children, start=1):
        root.add_child(py_trees.behaviours.Dummy(name=node_name(index, step)))
    return root


def picture_format(path: str | Path) -> PictureFormat:
    """The format a file name asks for, or :class:`PlanError` naming the choices."""
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise PlanError(f"cannot draw the tree to {str(path)!r}: use a .svg, .png or .dot file")
    return suffix  # type: ignore[return-value]


def tree_layout(plan: dict[str, Any], *, max_width: int = drawing.MAX_WIDTH) -> drawing.Layout:
    """The top-down layout of ``plan``'s tree (every box idle)."""
    root = plan_tree(plan)
    steps = [child.name for child in root.children]
    return drawing.layout(root_label(root.name, len(steps)), steps, max_width=max_width)


def root_label(name: str, steps: int) -> str:
    """The root's box: its name and what it is (a sequence that remembers its place)."""
    return f"{name}: sequence of {steps} step{'s' if steps != 1 else ''}"


def write_tree(plan: dict[str, Any], path: str | Path) -> tuple[Path, str | None]:
    """Draw ``plan``'s tree into ``path``; returns ``(written file, None)``.

    (The second value once carried a hint for a missing Graphviz; nothing needs it now.)
    """
    out = Path(path)
    fmt = picture_format(out)
    if fmt == "dot":
        out.write_text(py_trees.display.dot_tree(plan_tree(plan)).to_string())
        return out, None
    lay = tree_layout(plan)
    if fmt == "svg":
        out.write_text(drawing.to_svg(lay, title="plan"))
    else:
        drawing.to_png(lay, out)
    return out, None
