"""Outcomes under perception noise: correct, failed with a reason, silently wrong.

Plans T05 and T03 of the thesis suite and the plain sort ("Sort all cubes by
color") with the offline planner, executes each on the MuJoCo cell at every
seed and noise level, and judges the outcome by itself from the cube poses
(physical support, :func:`langrobot.cell.support.support_truth`), not from the
run record:

- **correct**: the record says ``succeeded``, the cubes physically ended as the
  validator predicted (no cube loose or held) and the prediction meets the
  task's expectation in the suite;
- **failed**: the record says ``failed`` (or ``rejected``), with its reason;
- **silently wrong**: the record says ``succeeded`` but the cubes did not end
  as predicted. This must be 0.

Prints a Markdown table (docs/execution.md quotes it) and, with ``--json``,
writes every run's outcome.

    python benchmarks/noise_benchmark.py [--seeds 0-9] [--noise 0,3,6,10,15] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections import Counter, defaultdict
from concurrent.futures import ProcessPoolExecutor
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

TASKS: dict[str, str | None] = {"T05": "T05", "T03": "T03", "sort": None}
"""Row label -> thesis task id (None: the plain sort on the thesis scene)."""
SORT_TEXT = "Sort all cubes by color"
LOCATIONS = (
    "red plane",
    "green plane",
    "blue plane",
    "storage area",
    "left",
    "right",
    "top",
    "bottom",
    "center",
)
PLATES = LOCATIONS[:4]

_CELL: Any = None


def physical_difference(actual: dict[str, list[str]], predicted: dict[str, list[str]]) -> list[str]:
    """Where the physical ``final`` differs from the prediction (plates exact, zones as multisets)."""
    out = []
    for loc in LOCATIONS:
        a, p = actual.get(loc, []), predicted.get(loc, [])
        if (a != p) if loc in PLATES else (sorted(a) != sorted(p)):
            out.append(f"{loc} {a} vs {p}")
    out += [f"{k} {v}" for k, v in actual.items() if k not in LOCATIONS and v]
    return out


def run_one(label: str, seed: int, noise_mm: float) -> dict[str, Any]:
    """One planned and executed run, judged from the cube poses."""
    global _CELL
    from langrobot.bt.executor import SimExecutor
    from langrobot.cell.sim import MujocoCell
    from langrobot.cell.support import support_truth
    from langrobot.eval.checker import check
    from langrobot.eval.suite import load_suite
    from langrobot.planning.rules import RulesPlanner
    from langrobot.world.scene import DEFAULT_SCENE

    task_id = TASKS[label]
    task = load_suite("thesis").task(task_id) if task_id else None
    scene = (task.scene if task else DEFAULT_SCENE).with_seed(seed)
    text = task.text if task else SORT_TEXT
    if _CELL is None:
        _CELL = MujocoCell(scene)
    else:
        _CELL.reset(scene)
    ex = SimExecutor(scene, cell=_CELL, noise_mm=noise_mm)
    result = RulesPlanner(scene).plan(text, ex.scene_map())
    t0 = time.perf_counter()
    record = ex.execute(result.plan, instruction=text, planning=result)
    wall = time.perf_counter() - t0
    cell = _CELL
    truth = support_truth(cell.cube_poses(), cell.cube_colors(), cell.attached_cube(), cell.layout)
    physical = truth.final()
    validation = record.get("validation") or {}
    predicted = validation.get("predicted_final")
    diff = physical_difference(physical, predicted) if predicted is not None else ["no prediction"]
    meets = True
    if task is not None and task.expect is not None and predicted is not None:
        judged = {"final": physical, "moves": validation.get("predicted_moves", [])}
        meets = check(task.expect, {**judged, "plan": record["plan"]}).ok
    right = not diff and meets
    status = record["status"]
    outcome = ("correct" if right else "silently wrong") if status == "succeeded" else "failed"
    recoveries = Counter(r["kind"] for r in record["execution"].get("recoveries", []))
    return {
        "task": label,
        "seed": seed,
        "noise_mm": noise_mm,
        "outcome": outcome,
        "status": status,
        "reason": record["execution"].get("failure_reason"),
        "message": record["message"],
        "physically_right": right,
        "differences": diff,
        "recoveries": dict(recoveries),
        "sim_seconds": record["execution"]["sim_seconds"],
        "wall_seconds": round(wall, 2),
    }


def _seeds(text: str) -> list[int]:
    if "-" in text:
        a, b = text.split("-", 1)
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0-9", help="A-B or a comma list (default 0-9)")
    parser.add_argument("--noise", default="0,3,6,10,15", help="noise levels in mm, comma list")
    parser.add_argument("--tasks", default=",".join(TASKS), help="rows: " + ", ".join(TASKS))
    parser.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    parser.add_argument("--json", metavar="FILE", help="write every run's outcome there")
    args = parser.parse_args(argv)
    seeds = _seeds(args.seeds)
    levels = [float(n) for n in args.noise.split(",")]
    labels = [t.strip() for t in args.tasks.split(",")]
    jobs = [(label, seed, noise) for noise in levels for label in labels for seed in seeds]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=max(1, args.workers)) as pool:
        results = list(pool.map(run_one, *zip(*jobs, strict=True)))
    wall = time.perf_counter() - t0
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=2)
    print(f"# {len(results)} runs, seeds {args.seeds}, {wall:.0f} s wall, {args.workers} workers")
    print()
    print("| noise (mm) | task | correct | failed (reasons) | silently wrong | recoveries |")
    print("|---:|---|---:|---|---:|---|")
    table: dict[tuple[float, str], list[dict]] = defaultdict(list)
    for r in results:
        table[(r["noise_mm"], r["task"])].append(r)
    for noise in levels:
        for label in labels:
            rows = table[(noise, label)]
            n = Counter(r["outcome"] for r in rows)
            reasons = Counter(r["reason"] or r["status"] for r in rows if r["outcome"] == "failed")
            why = ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))
            rec = Counter()
            for r in rows:
                rec.update(r["recoveries"])
            recs = ", ".join(f"{k} {v}" for k, v in sorted(rec.items())) or "-"
            print(
                f"| {noise:g} | {label} | {n['correct']}/{len(rows)} | {n['failed']}"
                f"{f' ({why})' if why else ''} | {n['silently wrong']} | {recs} |"
            )
    print()
    for noise in levels:
        pair = [r for r in results if r["noise_mm"] == noise and r["task"] in ("T05", "T03")]
        if pair:
            ok = sum(r["outcome"] == "correct" for r in pair)
            print(f"- {noise:g} mm: T05 + T03 correct {ok} of {len(pair)}")
    wrong = [r for r in results if r["outcome"] == "silently wrong"]
    for r in wrong:
        print(
            f"  silently wrong: {r['task']} seed {r['seed']} {r['noise_mm']:g} mm: {r['differences']}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
