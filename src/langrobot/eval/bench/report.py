"""``report.md``: a bench summary as a page a person reads, beside the thesis.

Everything comes from the summary (``summary.json``), so the report can be
rebuilt from that file alone: ``write_report(json.load(open("summary.json")), DIR)``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from langrobot.eval.bench.jobs import mm_text
from langrobot.eval.bench.judge import Outcome
from langrobot.eval.bench.plots import FAILURES_PNG, PLANNING_PNG, SUCCESS_PNG
from langrobot.runtime import JSON

REPORT_MD = "report.md"
MAX_LISTED = 60
"""At most this many not-correct runs are listed one by one."""


def _table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return out


def _pct(rate: float | None) -> str:
    return "-" if rate is None else f"{100 * rate:.1f}%"


def _frac(correct: int, judged: int) -> str:
    return f"{correct}/{judged}" if judged else "-"


def _f(value: float | None, fmt: str = ".1f") -> str:
    return "-" if value is None else format(value, fmt)


def _ms(seconds: float | None) -> str:
    return "-" if seconds is None else f"{1000 * seconds:.1f} ms"


def _settings(s: JSON) -> list[str]:
    seeds = s.get("seeds")
    seed_text = "each task's own" if seeds is None else ", ".join(map(str, seeds))
    noise = ", ".join(f"{mm_text(n)} mm" for n in s.get("noise_mm") or [0.0])
    lines = [
        f"# langrobot bench: {s.get('suite')}",
        "",
        f"Produced by `{s.get('command')}`" if s.get("command") else "",
        "",
        f"- planner: {s.get('planner')}" + (f" (model {s['model']})" if s.get("model") else ""),
        f"- seeds: {seed_text}; perception noise: {noise}",
        f"- workers: {s.get('workers')} ({s.get('redis')} Redis)"
        + (
            f"; busy {s['worker_seconds']:.1f} s in all, {s['parallelism']:.2f} runs at a time"
            if s.get("parallelism") is not None
            else ""
        ),
        f"- runs: {s['totals']['runs']}; wall time {_f(s.get('wall_seconds'))} s"
        + (f"; started {s['started_at']}" if s.get("started_at") else ""),
        f"- langrobot {s.get('langrobot_version')}, {s.get('machine', '')}".rstrip(", "),
    ]
    if s.get("complete") is False:
        lines += [
            "",
            f"**Interrupted after {s['totals']['runs']} of {s.get('runs_expected')} runs: "
            "the figures below cover only the runs that finished.**",
        ]
    return [line for line in lines if line is not None]


def _outcomes(s: JSON) -> list[str]:
    t = s["totals"]
    lines = ["", "## Outcomes", ""]
    lines += _table(
        ["runs", "correct", "asked", "refused", "failed", "wrong", "not judged", "success"],
        [
            [
                t["runs"],
                t["correct"],
                t.get("asked", 0),  # a summary written before the outcome existed has none
                t["refused"],
                t["failed"],
                t["wrong"],
                t["unjudged"],
                _pct(t["success_rate"]),
            ]
        ],
    )
    lines += [
        "",
        "correct: the checker accepts the ground truth; asked: nothing moved, the planner "
        "asked a question and one of its choices is what the task asks; refused: nothing "
        "moved though the task asked for a plan; failed: the robot ran the plan and reported "
        "failure; **wrong: the run reported success but did not do what was asked**.",
        "",
        f"**Wrong runs: {t['wrong']}.** Record statuses: "
        + ", ".join(f"{n} {status}" for status, n in (t.get("statuses") or {}).items())
        + f". Refusals moved nothing: {'yes' if s.get('refusals_moved_nothing') else 'NO'}.",
    ]
    return lines


def _classes(s: JSON) -> list[str]:
    classes, thesis = s["classes"], (s.get("thesis") or {}).get("classes")
    lines = ["", "## Per class" + (", beside the thesis" if thesis else ""), ""]
    if thesis:
        lines += [
            "Thesis: gpt-4o-mini in CoppeliaSim, one run per task, judged by hand "
            "(section 3.2). Its planning time is the slowest task of the class "
            f"(typical: {s['thesis']['typical_planning']}); langrobot's is mean / slowest.",
            "",
        ]
        rows = []
        for name, c in classes.items():
            th = thesis.get(name)
            rows.append(
                [
                    name,
                    c["judged"],
                    _pct(th["success_rate"]) if th else "-",
                    f"{_pct(c['success_rate'])} ({_frac(c['correct'], c['judged'])})",
                    _f(th["bt_steps_mean"]) if th else "-",
                    _f(c["bt_steps_mean"]),
                    _f(th["tokens_mean"], ".0f") if th else "-",
                    _f(c["tokens_mean"], ".0f"),
                    f"{th['planning_seconds_max']:.1f} s" if th else "-",
                    f"{_ms(c['planning_seconds_mean'])} / {_ms(c['planning_seconds_max'])}",
                    f"{th['attempts_mean']:.2f} ({th['retried']} retried)" if th else "-",
                    f"{_f(c['attempts_mean'], '.2f')} ({c['retried']} retried)",
                ]
            )
        t, total = s["totals"], s["thesis"]["total"]
        rows.append(
            [
                "all",
                t["judged"],
                f"{100 * total['succeeded'] / total['tasks']:.2f}% "
                f"({total['succeeded']}/{total['tasks']})",
                f"{_pct(t['success_rate'])} ({_frac(t['correct'], t['judged'])})",
                "",
                _f(t["bt_steps_mean"]),
                "",
                _f(t["tokens_mean"], ".0f"),
                "",
                f"{_ms(t['planning_seconds_mean'])} / {_ms(t['planning_seconds_max'])}",
                "",
                f"{_f(t['attempts_mean'], '.2f')} ({t['retried']} retried)",
            ]
        )
        lines += _table(
            [
                "class",
                "runs",
                "success thesis",
                "success langrobot",
                "BT steps thesis",
                "BT steps langrobot",
                "tokens thesis",
                "tokens langrobot",
                "planning thesis (slowest)",
                "planning langrobot",
                "attempts thesis",
                "attempts langrobot",
            ],
            rows,
        )
        return lines
    lines += _table(
        [
            "class",
            "runs",
            "correct",
            "asked",
            "refused",
            "failed",
            "wrong",
            "success",
            "BT steps",
            "planning (mean / slowest)",
            "tokens",
            "attempts",
        ],
        [
            [
                name,
                c["runs"],
                c["correct"],
                c.get("asked", 0),
                c["refused"],
                c["failed"],
                c["wrong"],
                _pct(c["success_rate"]),
                _f(c["bt_steps_mean"]),
                f"{_ms(c['planning_seconds_mean'])} / {_ms(c['planning_seconds_max'])}",
                _f(c["tokens_mean"], ".0f"),
                _f(c["attempts_mean"], ".2f"),
            ]
            for name, c in classes.items()
        ],
    )
    return lines


def _reasons(s: JSON) -> list[str]:
    ours = s["failure_reasons"]
    thesis = (s.get("thesis") or {}).get("failure_reasons")
    lines = ["", "## Failure reasons, planning and execution", ""]
    rows = [
        [phase, reason, n]
        for phase in ("planning", "execution")
        for reason, n in (ours.get(phase) or {}).items()
    ]
    lines += _table(["phase", "reason (langrobot)", "runs"], rows or [["-", "none", 0]])
    if thesis:
        lines += ["", "The thesis (Figs. 36 and 37; a task can have several):", ""]
        lines += _table(
            ["phase", "reason (thesis)", "tasks"],
            [
                [phase, reason, n]
                for phase in ("planning", "execution")
                for reason, n in thesis[phase].items()
            ],
        )
    return lines


def _matrix(s: JSON) -> list[str]:
    cells = s.get("matrix")
    if not cells:
        return []
    levels = s.get("noise_mm") or [0.0]
    seeds = sorted({c["seed"] for c in cells})
    by_key = {(c["seed"], c["noise_mm"]): c for c in cells}
    class_names = sorted({name for c in cells for name in c["by_class"]})
    lines = ["", "## Success matrix", ""]
    if len(levels) == 1:
        lines.append(f"Correct runs per seed and class at {mm_text(levels[0])} mm of noise.")
        lines.append("")
        rows = []
        for seed in seeds:
            c = by_key[(seed, levels[0])]
            rows.append(
                [seed]
                + [
                    _frac(
                        c["by_class"].get(n, {}).get("correct", 0),
                        c["by_class"].get(n, {}).get("judged", 0),
                    )
                    for n in class_names
                ]
                + [_frac(c["correct"], c["judged"]), c["wrong"]]
            )
        lines += _table(["seed", *class_names, "all", "wrong"], rows)
    else:
        lines.append("Correct runs per seed (rows) and noise level (columns).")
        lines.append("")
        rows = [
            [seed]
            + [
                _frac(by_key[(seed, n)]["correct"], by_key[(seed, n)]["judged"])
                + (f", {by_key[(seed, n)]['wrong']} wrong" if by_key[(seed, n)]["wrong"] else "")
                for n in levels
            ]
            for seed in seeds
        ]
        lines += _table(["seed", *(f"{mm_text(n)} mm" for n in levels)], rows)
    worst = s.get("worst_seeds") or []
    lines += ["", "### Worst seeds", ""]
    if not worst:
        lines.append("None: every run on every seed was correct.")
    else:
        for c in worst:
            missed = ", ".join(c["not_correct"])
            lines.append(
                f"- seed {c['seed']} at {mm_text(c['noise_mm'])} mm: "
                f"{_frac(c['correct'], c['judged'])} correct; not correct: {missed}"
            )
    return lines


def _not_correct(s: JSON) -> list[str]:
    bad = [r for r in s["runs"] if r["outcome"] not in (Outcome.CORRECT, Outcome.UNJUDGED)]
    lines = ["", "## Runs not correct", ""]
    if not bad:
        return [*lines, "None."]
    # the worst first: wrong, then failed, then refused, then asked
    order = {Outcome.WRONG: 0, Outcome.FAILED: 1, Outcome.REFUSED: 2, Outcome.ASKED: 3}
    bad.sort(key=lambda r: (order.get(Outcome(r["outcome"]), 4), r["key"]))
    rows = [
        [
            f"[{r['key']}]({r['record']})",
            r["outcome"],
            r["phase"] or "-",
            " ".join("; ".join(r["failures"]).split())[:300].replace("|", "\\|"),
        ]
        for r in bad[:MAX_LISTED]
    ]
    lines += _table(["run", "outcome", "phase", "the expectation that failed"], rows)
    if len(bad) > MAX_LISTED:
        lines.append(f"\n... and {len(bad) - MAX_LISTED} more (summary.json `runs`).")
    return lines


def _plots(plots: Sequence[str]) -> list[str]:
    if not plots:
        return []
    titles = {
        SUCCESS_PNG: "Success per class",
        PLANNING_PNG: "Planning time and tokens per task",
        FAILURES_PNG: "Failure reasons",
    }
    lines = ["", "## Plots", ""]
    for name in plots:
        lines += [f"![{titles.get(name, name)}]({name})", ""]
    return lines


def render_report(summary: JSON, plots: Sequence[str] = ()) -> str:
    """The report's Markdown text."""
    lines = _settings(summary) + _outcomes(summary) + _classes(summary) + _reasons(summary)
    lines += _matrix(summary) + _not_correct(summary) + _plots(plots)
    text = "\n".join(lines)
    while "\n\n\n" in text:
        text = text.replace("\n\n\n", "\n\n")
    return text.strip() + "\n"


def write_report(summary: JSON, out: Path, plots: Sequence[str] = ()) -> Path:
    """Write ``out/report.md``; its path."""
    path = out / REPORT_MD
    path.write_text(render_report(summary, plots))
    return path
