"""Pictures of a plan's Behaviour Tree: py_trees' own dot rendering, to .dot, .svg or .png.

The tree drawn is the one the executor would build: a root
``Sequence("plan", memory=True)`` with one node per step, named as the executor
names them (``3 PlaceCube(target_loc=red plane)``), so a picture and a run's
tree view read the same. The nodes are plain py_trees behaviours: drawing needs
no cell. ``.dot`` is text and always works; ``.svg`` and ``.png`` need
Graphviz's ``dot`` program (py_trees draws through pydot, which calls it).
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any, Literal

import py_trees

from langrobot.bt.builder import ROOT_NAME
from langrobot.errors import PlanError
from langrobot.skills.skill import node_name

PictureFormat = Literal["dot", "svg", "png"]
FORMATS: tuple[PictureFormat, ...] = ("dot", "svg", "png")

GRAPHVIZ_HINT = (
    "Graphviz is not installed, so only the .dot file was written. Install it "
    "(Debian/Ubuntu: sudo apt-get install graphviz; macOS: brew install graphviz; "
    "conda: conda install graphviz) or convert the file with: dot -T{fmt} {dot} -o {out}"
)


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


def graphviz_available() -> bool:
    """Whether Graphviz's ``dot`` program is on the PATH."""
    return shutil.which("dot") is not None


def write_tree(plan: dict[str, Any], path: str | Path) -> tuple[Path, str | None]:
    """Draw ``plan``'s tree into ``path``; returns ``(written file, hint or None)``.

    Without Graphviz an .svg or .png request writes ``<path>.dot`` instead, and the
    hint says how to install Graphviz or convert the file.
    """
    out = Path(path)
    fmt = picture_format(out)
    graph = py_trees.display.dot_tree(plan_tree(plan))
    if fmt == "dot":
        out.write_text(graph.to_string())
        return out, None
    if not graphviz_available():
        dot = out.with_suffix(".dot")
        dot.write_text(graph.to_string())
        return dot, GRAPHVIZ_HINT.format(fmt=fmt, dot=dot, out=out)
    graph.write(str(out), format=fmt)
    return out, None
