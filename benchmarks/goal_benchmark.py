"""The goal solver against an independent optimum, over the goal tasks of goal_tasks.yaml.

Each task is a starting scene and a goal (the task program's goal form). The solver's plan
(``compile_goal``: solved, written as skills, validated) is checked here by a goal test of
this file's own, and its length is compared with the optimum found by an exhaustive
breadth-first search written separately from the solver (its own state, moves and goal
test; it shares only the JSON of the goal). On tasks too large for the search within
``--max-states``, the search still proves a lower bound: no plan shorter than the depth it
completed. Prints refused, wrong, the moves-to-optimum ratio and planning time.

    python benchmarks/goal_benchmark.py [--tasks benchmarks/goal_tasks.yaml] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

import yaml

from langrobot.planning.compiling.goal_compile import compile_goal
from langrobot.planning.program.goals import Goal
from langrobot.world.effects import pick, targeted_search
from langrobot.world.scene import scene_from_dict
from langrobot.world.state import WorldState

HERE = Path(__file__).parent
PLATES = ("red plane", "green plane", "blue plane", "storage area")
ZONES = ("left", "right", "top", "bottom", "center")
SHORT = {"r": "red", "g": "green", "b": "blue"}
TABLE = "table"


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    pos = (len(ordered) - 1) * q
    lo = int(pos)
    hi = min(lo + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (pos - lo)


def start_state(task: dict[str, Any]) -> WorldState:
    cubes = {loc: [SHORT.get(c, c) for c in cols] for loc, cols in task["scene"].items()}
    held = task.get("held")
    if held:
        cubes.setdefault("top", []).append(SHORT.get(held, held))
    state = WorldState.from_scene(scene_from_dict({"seed": 5, "cubes": cubes}))
    if held:
        targeted_search(state, SHORT.get(held, held), "top")
        pick(state)
    return state


# --- the independent search ------------------------------------------------------------------


def colour(label: str) -> str:
    return label.split("-")[0]


class Oracle:
    """Breadth-first search over (places -> labels); its own rules and goal test."""

    def __init__(self, goal: list[dict[str, Any]], state: WorldState) -> None:
        self.goal = goal
        self.ids = {i for c in goal for i in c.get("cubes", []) if "-" in i}
        self.kept_cubes = {i for c in goal if c["kind"] == "keep" for i in c.get("cubes", [])}
        self.kept_places = {p for c in goal if c["kind"] == "keep" for p in c.get("places", [])}
        named = {c["at"] for c in goal if "at" in c}
        for c in goal:
            if c["kind"] == "sorted":
                named.update(PLATES)  # a sorted goal may use every plate on the way
        self.zones = [z for z in ZONES if z in named or z in self.kept_places]
        self.places = [*PLATES, *self.zones, TABLE]
        self.receives = {
            p: (p in named or p not in PLATES) and p not in self.kept_places for p in self.places
        }
        self.capacity = {p: 6 for p in self.places}
        self.capacity[TABLE] = 6 * (len(ZONES) - len(self.zones))
        self.start = self.abstract(state)
        self.held = self.label(state.held) if state.held else None

    def label(self, cube: str) -> str:
        return cube if cube in self.ids else colour(cube)

    def abstract(self, state: WorldState) -> tuple[tuple[str, ...], ...]:
        out: dict[str, list[str]] = {p: [] for p in self.places}
        for p in PLATES:
            out[p] = [self.label(c) for c in state.stack(p)]  # type: ignore[arg-type]
        for z in ZONES:
            key = z if z in self.zones else TABLE
            out[key].extend(self.label(c) for c in state.stack(z))  # type: ignore[arg-type]
        return tuple(tuple(out[p]) if p in PLATES else tuple(sorted(out[p])) for p in self.places)

    def met(self, s: tuple[tuple[str, ...], ...]) -> bool:
        at = dict(zip(self.places, s, strict=True))
        for c in self.goal:
            kind = c["kind"]
            here = list(at.get(c.get("at", ""), ()))
            if kind == "stack":
                if len(here) != len(c["cubes"]) or any(
                    lb != it and ("-" in it or colour(lb) != it)
                    for lb, it in zip(here, c["cubes"], strict=True)
                ):
                    return False
            elif kind == "contents":
                rest = list(here)
                for it in c["cubes"]:
                    if "-" in it:
                        if it not in rest:
                            return False
                        rest.remove(it)
                want = sorted(it for it in c["cubes"] if "-" not in it)
                if sorted(colour(lb) for lb in rest) != want:
                    return False
            elif kind == "only":
                if any(colour(lb) not in c["colors"] for lb in here):
                    return False
                if c.get("at_least_one") and not here:
                    return False
            elif kind == "count":
                n = sum(1 for lb in here if c.get("color") in (None, colour(lb)))
                if n != c["count"]:
                    return False
            elif kind == "sorted" and not self.sorted_ok(c, at):
                return False
        return True

    def sorted_ok(self, c: dict[str, Any], at: dict[str, tuple[str, ...]]) -> bool:
        for place, labels in at.items():
            for lb in labels:
                chosen = (
                    (not c.get("colors") and not c.get("cubes"))
                    or colour(lb) in c.get("colors", [])
                    or lb in c.get("cubes", [])
                )
                if not chosen:
                    continue
                own = f"{colour(lb)} plane"
                ok = (place in PLATES and place != own) if c.get("mismatched") else place == own
                if not ok:
                    return False
        return True

    def moves(self, s: tuple[tuple[str, ...], ...]):
        for i, src in enumerate(self.places):
            if src in self.kept_places or not s[i]:
                continue
            tops = [s[i][-1]] if src in PLATES else sorted(set(s[i]))
            for lb in tops:
                if lb in self.kept_cubes:
                    continue
                for j, dst in enumerate(self.places):
                    if j == i or not self.receives[dst] or len(s[j]) >= self.capacity[dst]:
                        continue
                    yield self.put(self.take(s, i, lb), j, lb)

    def take(self, s, i, lb):
        out = list(s)
        if self.places[i] in PLATES:
            out[i] = s[i][:-1]
        else:
            rest = list(s[i])
            rest.remove(lb)
            out[i] = tuple(rest)
        return out

    def put(self, out, j, lb):
        out[j] = (*out[j], lb) if self.places[j] in PLATES else tuple(sorted((*out[j], lb)))
        return tuple(out)

    def unique_goal(self) -> tuple[tuple[str, ...], ...] | None:
        """The one final state a plain "sort every cube" goal allows (else None)."""
        if self.held is not None or self.goal != [{"kind": "sorted"}]:
            return None
        every = [lb for entry in self.start for lb in entry]
        out = []
        for p in self.places:
            here = sorted(lb for lb in every if p == f"{colour(lb)} plane")
            out.append(tuple(here))
        return tuple(out)

    def back_moves(self, s: tuple[tuple[str, ...], ...]):
        """Moves that lead to ``s``: a forward move from place i to j, run backwards."""
        for j, dst in enumerate(self.places):
            if not s[j] or not self.receives[dst]:
                continue
            tops = [s[j][-1]] if dst in PLATES else sorted(set(s[j]))
            for lb in tops:
                if lb in self.kept_cubes:
                    continue
                for i, src in enumerate(self.places):
                    if i == j or src in self.kept_places or len(s[i]) >= self.capacity[src]:
                        continue
                    yield self.put(self.take(s, j, lb), i, lb)

    def meet_in_the_middle(self, goal_state, max_states: int) -> int | None:
        """Bidirectional breadth-first search between the start and the one goal state."""
        sides = [
            ({self.start: 0}, {self.start}, self.moves),
            ({goal_state: 0}, {goal_state}, self.back_moves),
        ]
        best = None
        while sides[0][1] and sides[1][1]:
            if len(sides[0][0]) + len(sides[1][0]) > max_states:
                return None
            k = 0 if len(sides[0][1]) <= len(sides[1][1]) else 1
            dist, frontier, step = sides[k]
            other = sides[1 - k][0]
            nxt = set()
            for s in frontier:
                if s in other:
                    total = dist[s] + other[s]
                    best = total if best is None else min(best, total)
                for t in step(s):
                    if t not in dist:
                        dist[t] = dist[s] + 1
                        nxt.add(t)
                        if t in other:
                            total = dist[t] + other[t]
                            best = total if best is None else min(best, total)
            if best is not None:
                return best
            sides[k] = (dist, nxt, step)
        return None

    def optimum(self, max_states: int) -> tuple[int | None, int]:
        """(the optimum, or None when the search stopped; the depth proven too short + 1)."""
        if self.held is not None:
            layer = {
                self.put(list(self.start), j, self.held)
                for j, p in enumerate(self.places)
                if self.receives[p] and len(self.start[j]) < self.capacity[p]
            }
            depth = 1
        else:
            layer, depth = {self.start}, 0
        seen = set(layer)
        while layer:
            if any(self.met(s) for s in layer):
                return depth, depth
            if len(seen) > max_states:
                return None, depth + 1
            nxt = set()
            for s in layer:
                for t in self.moves(s):
                    if t not in seen:
                        seen.add(t)
                        nxt.add(t)
            layer, depth = nxt, depth + 1
        return None, -1  # unreachable: every state tried


# --- the benchmark ---------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default=str(HERE / "goal_tasks.yaml"))
    parser.add_argument("--repeat", type=int, default=3, help="plans per task (the best is kept)")
    parser.add_argument("--max-states", type=int, default=600_000, help="oracle search limit")
    parser.add_argument(
        "--no-oracle", action="store_true", help="time the solver only (no optimum, no ratio)"
    )
    args = parser.parse_args(argv)
    tasks = yaml.safe_load(Path(args.tasks).read_text())["tasks"]
    refused = wrong = unrefused = 0
    moves = optimum = 0
    times: list[float] = []
    cpu_times: list[float] = []
    statuses: Counter[str] = Counter()
    rows = []
    for task in tasks:
        state = start_state(task)
        for c in task["goal"]:
            if "cubes" in c:
                c["cubes"] = [SHORT.get(x, x) for x in c["cubes"]]
        goal = Goal.from_dict({"conditions": task["goal"]})
        reachable = task.get("reachable", True)
        runs = []
        for _ in range(args.repeat):
            cpu = time.process_time()
            runs.append((compile_goal(goal, state), time.process_time() - cpu))
        result, cpu_s = min(runs, key=lambda r: r[0].seconds)
        oracle = Oracle(task["goal"], state)
        if not reachable:
            unrefused += int(result.ok)
            rows.append(
                (task["id"], "refused" if not result.ok else "NOT REFUSED", "", "", result.reason)
            )
            continue
        times.append(result.seconds)
        cpu_times.append(min(c for _, c in runs))
        if not result.ok:
            refused += 1
            rows.append((task["id"], "REFUSED", "", "", result.reason))
            continue
        statuses[result.status.value] += 1
        if not oracle.met(oracle.abstract(result.predicted)):
            wrong += 1
        best, lower = (None, 0) if args.no_oracle else oracle.optimum(args.max_states)
        goal_state = oracle.unique_goal()
        if best is None and goal_state is not None and not args.no_oracle:
            best = oracle.meet_in_the_middle(goal_state, 4 * args.max_states)
        n = len(result.transfers)
        ref = best if best is not None else lower
        moves += n
        optimum += ref
        opt = f"{best}" if best is not None else f">={lower}"
        rows.append(
            (task["id"], result.status.value, str(n), opt, f"{result.seconds * 1000:.1f} ms")
        )
    print(
        f"goal benchmark: {len(tasks)} tasks ({sum(1 for t in tasks if t.get('reachable', True))} reachable), "
        f"python {platform.python_version()}, best of {args.repeat}"
    )
    print()
    print("| task | solver | moves | optimum | time / reason |")
    print("|---|---|---|---|---|")
    for row in rows:
        print("| " + " | ".join(str(x) for x in row) + " |")
    print()
    print(
        f"refused among reachable: {refused}; unreachable not refused: {unrefused}; wrong: {wrong}"
    )
    print(
        f"moves {moves} against optimum {optimum} (a lower bound where the oracle stopped): "
        f"ratio {moves / optimum:.3f}"
        if optimum
        else "no optimum (--no-oracle)"
    )
    print(f"status: {dict(statuses)}")
    print(
        f"planning time: p50 {statistics.median(times) * 1000:.1f} ms, "
        f"p95 {percentile(times, 0.95) * 1000:.1f} ms, max {max(times) * 1000:.1f} ms "
        f"(CPU time of the process: p50 {statistics.median(cpu_times) * 1000:.1f} ms, "
        f"p95 {percentile(cpu_times, 0.95) * 1000:.1f} ms, max {max(cpu_times) * 1000:.1f} ms; load average now "
        f"{os.getloadavg()[0]:.1f})"
    )
    return 0 if refused == 0 and wrong == 0 and unrefused == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
