"""``summary.json``: every run's outcome and figures, totals, per class, per seed.

The summary is plain JSON built from the run records and their verdicts; the
report and the plots are made from it alone, so ``report.md`` can be rebuilt
from ``summary.json`` (``langrobot.eval.bench.report.write_report``).
"""

from __future__ import annotations

import statistics
from collections import Counter, defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from langrobot.eval.bench.jobs import BenchJob
from langrobot.eval.bench.judge import JUDGED, Outcome, Phase, Verdict
from langrobot.eval.bench.thesis import (
    THESIS_CLASSES,
    THESIS_EXECUTION_FAILURES,
    THESIS_PLANNING_FAILURES,
    THESIS_TOTAL,
    THESIS_TYPICAL_PLANNING,
)
from langrobot.record import PlanningRecord, RunRecord
from langrobot.runtime import JSON

SUMMARY_VERSION = 1
"""Bumped when a field of summary.json changes meaning."""
WORST_SEEDS = 3
"""How many of the worst (seed, noise) cells the summary lists."""
NO_CLASS = "-"
"""The class of a task that names none."""


@dataclass(frozen=True)
class RunResult:
    """One finished job: its record, the verdict on it, and who ran it."""

    job: BenchJob
    record: JSON
    verdict: Verdict
    worker: str
    seconds: float
    """Wall time of plan + execute on the worker."""


def run_row(r: RunResult) -> JSON:
    """One run as a row of ``summary.json`` ``runs``."""
    rec = RunRecord.from_json(r.record)
    planning = rec.planning or PlanningRecord(attempts=1)
    execution = rec.execution
    prompt, completion = planning.prompt_tokens, planning.completion_tokens
    return {
        "key": r.job.key,
        "task": r.job.task_id,
        "class": r.job.task_class or NO_CLASS,
        "seed": r.job.seed,
        "noise_mm": r.job.noise_mm,
        "status": rec.status,
        **r.verdict.to_json(),
        "moves": len(rec.moves) if rec.moves is not None else None,
        "bt_steps": execution.bt_steps,
        "planning_seconds": planning.seconds,
        "attempts": planning.attempts,
        "prompt_tokens": prompt,
        "completion_tokens": completion,
        "tokens": prompt + completion,
        "sim_seconds": execution.sim_seconds,
        "worker_seconds": round(r.seconds, 4),
        "worker": r.worker,
        "record": f"{r.job.key}.json",
    }


def _mean(values: Sequence[float]) -> float | None:
    return round(statistics.fmean(values), 4) if values else None


def _counts(rows: Sequence[JSON]) -> JSON:
    c = Counter(row["outcome"] for row in rows)
    judged = sum(c[o.value] for o in JUDGED)
    out: JSON = {"runs": len(rows), "judged": judged}
    out.update({o.value: c[o.value] for o in Outcome})
    out["success_rate"] = round(c[Outcome.CORRECT.value] / judged, 4) if judged else None
    out["statuses"] = dict(sorted(Counter(str(row["status"]) for row in rows).items()))
    return out


def _figures(rows: Sequence[JSON]) -> JSON:
    executed = [r for r in rows if r["status"] in ("succeeded", "failed") and r["bt_steps"]]
    out = _counts(rows)
    out.update(
        {
            "bt_steps_mean": _mean([r["bt_steps"] for r in executed]),
            "planning_seconds_mean": _mean([r["planning_seconds"] for r in rows]),
            "planning_seconds_max": max((r["planning_seconds"] for r in rows), default=None),
            "tokens_mean": _mean([r["tokens"] for r in rows]),
            "prompt_tokens_mean": _mean([r["prompt_tokens"] for r in rows]),
            "completion_tokens_mean": _mean([r["completion_tokens"] for r in rows]),
            "attempts_mean": _mean([r["attempts"] for r in rows]),
            "retried": sum(1 for r in rows if r["attempts"] > 1),
        }
    )
    return out


def _failure_reasons(rows: Sequence[JSON]) -> JSON:
    out: JSON = {}
    for phase in Phase:
        c = Counter(r["reason"] for r in rows if r["phase"] == phase.value)
        out[phase.value] = dict(c.most_common())
    return out


def _matrix(rows: Sequence[JSON], seeds: list[int], levels: list[float]) -> list[JSON]:
    cells: dict[tuple[int, float], list[JSON]] = defaultdict(list)
    for r in rows:
        cells[(r["seed"], r["noise_mm"])].append(r)
    out = []
    for seed in seeds:
        for noise in levels:
            group = cells.get((seed, noise), [])
            by_class: dict[str, list[JSON]] = defaultdict(list)
            for r in group:
                by_class[r["class"]].append(r)
            counts = _counts(group)
            out.append(
                {
                    "seed": seed,
                    "noise_mm": noise,
                    **{k: counts[k] for k in ("judged", "correct", "wrong", "success_rate")},
                    "by_class": {
                        name: {
                            "correct": sum(1 for r in rs if r["outcome"] == Outcome.CORRECT),
                            "judged": sum(1 for r in rs if r["outcome"] in JUDGED),
                        }
                        for name, rs in sorted(by_class.items())
                    },
                    "not_correct": [
                        r["task"]
                        for r in group
                        if r["outcome"] in JUDGED and r["outcome"] != Outcome.CORRECT
                    ],
                }
            )
    return out


def thesis_figures() -> JSON:
    """The thesis's figures in summary form."""
    return {
        "total": {"succeeded": THESIS_TOTAL[0], "tasks": THESIS_TOTAL[1]},
        "classes": {
            name: {
                "title": c.title,
                "tasks": c.tasks,
                "succeeded": c.succeeded,
                "success_rate": round(c.success_rate, 4),
                "bt_steps_mean": c.bt_steps,
                "tokens_mean": c.tokens,
                "planning_seconds_max": c.max_planning_seconds,
                "attempts_mean": c.attempts,
                "retried": c.retried,
            }
            for name, c in THESIS_CLASSES.items()
        },
        "typical_planning": THESIS_TYPICAL_PLANNING,
        "failure_reasons": {
            "planning": dict(THESIS_PLANNING_FAILURES),
            "execution": dict(THESIS_EXECUTION_FAILURES),
        },
    }


def build_summary(
    results: Iterable[RunResult],
    *,
    meta: Mapping[str, Any],
    seeds: list[int] | None,
    noise_levels: list[float],
    compare_thesis: bool,
) -> JSON:
    """The whole ``summary.json``. ``meta`` holds the run's settings (suite, planner,
    workers, command, wall time, ...), copied in as is."""
    rows = sorted((run_row(r) for r in results), key=lambda r: r["key"])
    classes: dict[str, list[JSON]] = defaultdict(list)
    for r in rows:
        classes[r["class"]].append(r)
    summary: JSON = {
        "version": SUMMARY_VERSION,
        **dict(meta),
        "seeds": seeds,
        "noise_mm": noise_levels,
        "totals": _figures(rows),
        "classes": {name: _figures(rs) for name, rs in sorted(classes.items())},
        "failure_reasons": _failure_reasons(rows),
        "refusals_moved_nothing": all(not r["moves"] for r in rows if r["status"] == "rejected"),
    }
    several = (seeds is not None and len(seeds) > 1) or len(noise_levels) > 1
    if several:
        cells = _matrix(rows, seeds or sorted({r["seed"] for r in rows}), noise_levels)
        summary["matrix"] = cells
        judged = [c for c in cells if c["judged"] and c["not_correct"]]
        worst = sorted(judged, key=lambda c: (c["success_rate"], -c["wrong"], c["seed"]))
        summary["worst_seeds"] = worst[:WORST_SEEDS]
    if compare_thesis:
        summary["thesis"] = thesis_figures()
    summary["runs"] = rows
    return summary
