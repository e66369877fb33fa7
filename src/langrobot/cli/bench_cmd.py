"""``langrobot bench --suite NAME|FILE``: run a suite, judge every run, write a report.

Jobs go through Redis (the embedded server unless ``--redis-url``) to ``--workers``
local worker processes and any ``langrobot worker`` started elsewhere. See
docs/bench.md.
"""

from __future__ import annotations

import argparse
import shlex
import signal
import sys
from pathlib import Path

from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.common import ExitCode, add_parser
from langrobot.cli.planner_args import add_planner_arguments
from langrobot.errors import BusError
from langrobot.eval.bench.jobs import BenchError, mm_text, parse_noise, parse_seeds
from langrobot.pipeline import planner_kind


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub,
        "bench",
        help="run a task suite over seeds and noise levels, judge every run, write a report",
        description="Run every task of a suite (a shipped name: thesis, paraphrases, "
        "refusals; or a YAML/JSON file), judge each run record with the checker and "
        "write DIR/<id>.json (DIR/<id>-s<seed>.json with several seeds), "
        "DIR/summary.json, DIR/report.md and PNG plots. Exit 0 when every judged "
        "run is correct, 1 otherwise.",
    )
    p.add_argument("--suite", required=True, metavar="NAME|FILE", help="suite name or file")
    add_planner_arguments(p)
    p.add_argument(
        "--seeds", metavar="SEEDS", help="seeds to run every task on: N, A-B or a list "
        "(0-9, 0,3,7); default: each task's own scene seed"
    )  # fmt: skip
    p.add_argument(
        "--noise-mm", default="0", metavar="MM",
        help="perception noise (std dev, mm); a list (0,3) runs each level (default 0)",
    )  # fmt: skip
    p.add_argument(
        "--workers", type=int, default=1, metavar="N",
        help="local worker processes, each with its own cell (default 1; 0: only "
        "workers started elsewhere with `langrobot worker`)",
    )  # fmt: skip
    p.add_argument("--out", default="bench-out", metavar="DIR", help="output directory")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    add_arguments(p)
    p.set_defaults(handler=run)


def _interrupt(signum: int, _frame: object) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)


def run(args: argparse.Namespace) -> int:
    previous = signal.signal(signal.SIGTERM, _interrupt)  # cancel the run, stop the workers
    try:
        return _run(args)
    except KeyboardInterrupt:
        print("langrobot bench: interrupted; the run was cancelled", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)


def _run(args: argparse.Namespace) -> int:
    from langrobot.eval.bench.coordinator import BenchOptions, run_bench
    from langrobot.eval.bench.runner import LLMOptions
    from langrobot.eval.suite import load_suite

    if args.workers < 0:
        raise BenchError(f"--workers {args.workers}: use 0 or more")
    options = BenchOptions(
        suite=load_suite(args.suite),
        out=Path(args.out),
        planner=planner_kind(args.planner),
        seeds=parse_seeds(args.seeds) if args.seeds is not None else None,
        noise_levels=parse_noise(args.noise_mm),
        workers=args.workers,
        command="langrobot " + shlex.join(sys.argv[1:]) if sys.argv[1:2] == ["bench"]
        else None,
        progress=not args.no_progress,
        llm=LLMOptions(args.llm_config, args.llm_cache, args.llm_mode),
    )  # fmt: skip
    try:
        conn = from_args(args, role="bench")
    except BusError as exc:
        print(f"langrobot bench: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    try:
        with conn:
            result = run_bench(conn, options)
    except BusError as exc:
        print(f"langrobot bench: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    s = result.summary
    t = s["totals"]
    if not result.complete:
        print(
            f"langrobot bench: interrupted after {t['runs']} of {s['runs_expected']} runs; the "
            f"run was cancelled; partial report: {result.out / 'report.md'}",
            file=sys.stderr,
        )
        return 130
    noise = ", ".join(f"{mm_text(n)} mm" for n in options.noise_levels)
    print(
        f"{s['suite']}: {t['runs']} runs (planner {s['planner']}, noise {noise}, "
        f"{s['workers']} workers) in {s['wall_seconds']:.1f} s"
    )
    print(
        f"correct {t['correct']}, asked {t.get('asked', 0)}, refused {t['refused']}, "
        f"failed {t['failed']}, "
        f"wrong {t['wrong']}, not judged {t['unjudged']}"
        + (f"; success {100 * t['success_rate']:.1f}%" if t["success_rate"] is not None else "")
    )
    print(f"report: {result.out / 'report.md'}")
    judged_ok = t["correct"] == t["judged"]
    return ExitCode.OK if judged_ok else ExitCode.FAILED
