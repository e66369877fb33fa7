"""PNG plots of a bench summary (matplotlib, Agg backend: no display needed).

Each function takes ``summary.json``'s data and writes one file; :func:`write_plots`
writes all of them and returns their names, which ``report.md`` links.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

from langrobot.runtime import JSON

SUCCESS_PNG = "success_by_class.png"
PLANNING_PNG = "planning_per_task.png"
FAILURES_PNG = "failure_reasons.png"

LANGROBOT_COLOR = "#1f77b4"
THESIS_COLOR = "#bbbbbb"


def _save(fig: Any, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def success_by_class(summary: JSON, path: Path) -> None:
    """Success rate per class, langrobot beside the thesis (when compared)."""
    classes = summary["classes"]
    thesis = (summary.get("thesis") or {}).get("classes", {})
    names = list(classes) + ["all"]
    ours = [100 * (classes[n]["success_rate"] or 0) for n in classes]
    ours.append(100 * (summary["totals"]["success_rate"] or 0))
    fig, ax = plt.subplots(figsize=(max(5, 1.2 * len(names) + 2), 3.6))
    width = 0.38 if thesis else 0.6
    xs = range(len(names))
    if thesis:
        total = summary["thesis"]["total"]
        theirs = [100 * thesis[n]["success_rate"] if n in thesis else 0 for n in classes]
        theirs.append(100 * total["succeeded"] / total["tasks"])
        ax.bar([x - width / 2 for x in xs], theirs, width, label="thesis", color=THESIS_COLOR)
        ax.bar([x + width / 2 for x in xs], ours, width, label="langrobot", color=LANGROBOT_COLOR)
        ax.legend(loc="lower right")
    else:
        ax.bar(list(xs), ours, width, color=LANGROBOT_COLOR)
    ax.set_xticks(list(xs), names)
    ax.set_ylim(0, 105)
    ax.set_ylabel("correct (%)")
    ax.set_title(f"Success per class: {summary.get('suite')}")
    _save(fig, path)


def planning_per_task(summary: JSON, path: Path) -> None:
    """Planning time and tokens per task (means over seeds and noise levels)."""
    per_task: dict[str, list[JSON]] = defaultdict(list)
    for row in summary["runs"]:
        per_task[row["task"]].append(row)
    tasks = list(per_task)
    ms = [1000 * sum(r["planning_seconds"] for r in rs) / len(rs) for rs in per_task.values()]
    prompt = [sum(r["prompt_tokens"] for r in rs) / len(rs) for rs in per_task.values()]
    completion = [sum(r["completion_tokens"] for r in rs) / len(rs) for rs in per_task.values()]
    fig, (top, bottom) = plt.subplots(
        2, 1, figsize=(max(6, 0.12 * len(tasks) + 3), 5.5), sharex=True
    )
    xs = list(range(len(tasks)))
    top.bar(xs, ms, color=LANGROBOT_COLOR)
    top.set_ylabel("planning time (ms)")
    top.set_title(f"Planning per task: {summary.get('suite')}, planner {summary.get('planner')}")
    bottom.bar(xs, prompt, color=LANGROBOT_COLOR, label="prompt")
    bottom.bar(xs, completion, bottom=prompt, color="#ff7f0e", label="completion")
    bottom.set_ylabel("tokens")
    if not any(prompt) and not any(completion):
        bottom.set_ylim(0, 1)
        bottom.set_yticks([0])
        bottom.text(
            0.5, 0.5, "no tokens: the planner uses no LLM", ha="center", va="center",
            transform=bottom.transAxes,
        )  # fmt: skip
    else:
        bottom.legend(loc="upper right")
    step = max(1, len(tasks) // 30)
    bottom.set_xticks(xs[::step], tasks[::step], rotation=90, fontsize=7)
    _save(fig, path)


def failure_reasons(summary: JSON, path: Path) -> None:
    """Why runs were not correct, split into planning and execution (and the thesis's)."""
    ours = summary["failure_reasons"]
    thesis = (summary.get("thesis") or {}).get("failure_reasons")
    panels = [("langrobot", ours)] + ([("thesis", thesis)] if thesis else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 3.4), squeeze=False)
    for ax, (title, reasons) in zip(axes[0], panels, strict=True):
        labels, values, colors = [], [], []
        for phase, color in (("planning", "#d62728"), ("execution", "#9467bd")):
            for reason, n in (reasons.get(phase) or {}).items():
                labels.append(f"{phase}: {reason}")
                values.append(n)
                colors.append(color)
        if values:
            ys = list(range(len(values)))
            ax.barh(ys, values, color=colors)
            ax.set_yticks(ys, labels, fontsize=8)
            ax.invert_yaxis()
            ax.set_xlabel("runs")
        else:
            ax.text(0.5, 0.5, "no failures", ha="center", va="center", transform=ax.transAxes)
            ax.set_xticks([])
            ax.set_yticks([])
        ax.set_title(f"Failure reasons: {title}")
    _save(fig, path)


def write_plots(summary: JSON, out: Path) -> list[str]:
    """Write every plot into ``out``; their file names."""
    success_by_class(summary, out / SUCCESS_PNG)
    planning_per_task(summary, out / PLANNING_PNG)
    failure_reasons(summary, out / FAILURES_PNG)
    return [SUCCESS_PNG, PLANNING_PNG, FAILURES_PNG]
