"""No import cycle of more than one module inside ``planning`` (issue 18): the check of
``scripts/import_cycles.py``, and the cycle finder it is built on."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "import_cycles.py"


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("import_cycles", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_cycle_finder_names_every_module_of_a_cycle_and_nothing_else():
    cycles = _script().cycles
    edges = {
        "a": ["b"],
        "b": ["c", "d"],
        "c": ["a"],
        "d": ["d", "e"],  # a module that imports itself is no cycle of more than one
        "e": [],
        "x": ["y"],
        "y": ["x"],
    }
    assert cycles(edges) == [["a", "b", "c"], ["x", "y"]]
    assert cycles({"a": ["b"], "b": ["c"], "c": []}) == []


def test_a_long_chain_is_walked_without_recursion():
    n = 5000
    edges = {f"m{k}": [f"m{k + 1}"] for k in range(n)}
    edges[f"m{n}"] = ["m0"]
    [cycle] = _script().cycles(edges)
    assert len(cycle) == n + 1


def test_planning_has_no_import_cycle_of_more_than_one_module():
    assert _script().import_cycles("langrobot.planning") == []
