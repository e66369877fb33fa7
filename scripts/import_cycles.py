"""Import cycles of more than one module inside a package: ``python scripts/import_cycles.py
[package]`` (default ``langrobot.planning``) prints each cycle and exits 1 when there is one.

A cycle is a set of modules each of which reaches every other by direct imports (a
strongly connected component of the import graph). Imports under ``TYPE_CHECKING`` and
function-local imports count too: a cycle held together by them is still a cycle. The graph
is built by grimp, the library import-linter is built on.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Mapping

import grimp

__all__ = ["cycles", "import_cycles"]


def cycles(edges: Mapping[str, Iterable[str]]) -> list[list[str]]:
    """The strongly connected components of more than one node of a directed graph
    (``edges``: node -> the nodes it points to), each sorted, sorted by their first node
    (Tarjan's algorithm, without recursion)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []
    targets = {node: sorted(set(out)) for node, out in edges.items()}
    for root in sorted(targets):
        if root in index:
            continue
        work: list[tuple[str, int]] = [(root, 0)]
        while work:
            node, k = work.pop()
            if k == 0:
                index[node] = low[node] = len(index)
                stack.append(node)
                on_stack.add(node)
            nexts = targets.get(node, [])
            if k < len(nexts):
                work.append((node, k + 1))
                succ = nexts[k]
                if succ not in index:
                    work.append((succ, 0))
                elif succ in on_stack:
                    low[node] = min(low[node], index[succ])
                continue
            if low[node] == index[node]:
                component: list[str] = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
    return sorted(found)


def import_cycles(package: str) -> list[list[str]]:
    """The import cycles of more than one module among the modules of ``package``."""
    graph = grimp.build_graph(package.split(".")[0])
    inside = {m for m in graph.modules if m == package or m.startswith(package + ".")}
    edges = {m: graph.find_modules_directly_imported_by(m) & inside for m in inside}
    return cycles(edges)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("package", nargs="?", default="langrobot.planning")
    args = parser.parse_args(argv)
    found = import_cycles(args.package)
    for cycle in found:
        print(f"cycle of {len(cycle)} modules: " + ", ".join(cycle))
    if not found:
        print(f"{args.package}: no import cycle of more than one module")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
