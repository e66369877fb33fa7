"""One ``langrobot bench`` run from start to end.

1. load the suite and make the jobs (task x seed x noise level);
2. queue them in Redis (:mod:`.queue`) and start ``workers`` local worker processes
   (``langrobot worker``); workers on other machines may join at any time;
3. read the results as they come, judge each record (:mod:`.judge`), write
   ``DIR/<key>.json`` and advance the progress bar;
4. write ``DIR/summary.json``, the plots and ``DIR/report.md`` (after Ctrl-C or
   SIGTERM too: the run is cancelled and the files cover the runs that finished).

A worker process that dies leaves its job pending; another worker claims it and
runs it (:class:`.queue.BenchWorker`). If every local worker has exited and no
worker is alive while jobs remain, the run stops with an error that quotes the
workers' last log lines.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import platform
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, TextIO

import langrobot
from langrobot.bus.connection import Connection
from langrobot.bus.messages import new_id
from langrobot.eval.bench.asking import choice_records
from langrobot.eval.bench.jobs import BenchError, BenchJob, PlannerKind, make_jobs
from langrobot.eval.bench.judge import Outcome, judge
from langrobot.eval.bench.plots import write_plots
from langrobot.eval.bench.queue import (
    RunStatus,
    coordinator_beat,
    end_run,
    live_workers,
    read_results,
    submit_run,
)
from langrobot.eval.bench.report import write_report
from langrobot.eval.bench.runner import CellRunner, LLMOptions
from langrobot.eval.bench.summary import RunResult, build_summary
from langrobot.eval.suite import SUITES_DIR, Suite, load_suite
from langrobot.runtime import JSON
from langrobot.world.scene import DEFAULT_SCENE

log = logging.getLogger(__name__)


SUMMARY_JSON = "summary.json"
WORKER_GRACE_S = 10.0
"""How long local workers get to exit after the run, before they are killed."""


@dataclass
class BenchOptions:
    """What ``langrobot bench`` was asked to do."""

    suite: Suite | str | Path
    """A loaded suite, a shipped suite's name or a suite file (YAML or JSON)."""
    out: Path
    planner: PlannerKind = PlannerKind.RULES
    seeds: list[int] | None = None
    """None: each task's own scene seed (one record per task)."""
    noise_levels: list[float] = field(default_factory=lambda: [0.0])
    workers: int = 1
    """Local worker processes to start (0: only workers started elsewhere)."""
    command: str | None = None
    """The command line, quoted in the report."""
    progress: bool = True
    """Show the progress bar on stderr."""
    llm: LLMOptions = field(default_factory=LLMOptions)
    """Where the local workers find the LLM configuration (``--planner llm|auto``)."""


@dataclass
class BenchOutcome:
    """What a finished bench run returns."""

    summary: JSON
    out: Path
    files: list[str]
    complete: bool = True
    """False when the run was interrupted: the files cover the runs that finished."""


def is_thesis_suite(suite: Suite) -> bool:
    """Only the shipped thesis suite is compared with the thesis's figures."""
    return suite.path is not None and suite.path.resolve() == (SUITES_DIR / "thesis.yaml").resolve()


def _machine() -> str:
    return f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}"


class _Progress:
    """The bar on stderr: runs done, failures so far, time left (tqdm's estimate)."""

    def __init__(self, total: int, enabled: bool, desc: str, stream: TextIO | None = None) -> None:
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(
                total=total, desc=desc, unit="run", file=stream or sys.stderr, dynamic_ncols=True
            )
        self.not_correct = 0
        self.wrong = 0

    def update(self, outcome: Outcome) -> None:
        if outcome not in (Outcome.CORRECT, Outcome.UNJUDGED):
            self.not_correct += 1
        if outcome is Outcome.WRONG:
            self.wrong += 1
        if self.bar is not None:
            self.bar.set_postfix(failures=self.not_correct, wrong=self.wrong, refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class LocalWorkers:
    """``langrobot worker`` processes started by the bench, with their logs."""

    def __init__(self, conn: Connection, count: int, extra_args: Sequence[str] = ()) -> None:
        self.procs: list[subprocess.Popen[bytes]] = []
        self.logs: list[Path] = []
        self._dir = tempfile.TemporaryDirectory(prefix="langrobot-bench-")
        env = dict(os.environ)
        env.setdefault("MUJOCO_GL", "egl")
        for i in range(count):
            log_path = Path(self._dir.name) / f"worker-{i + 1}.log"
            cmd = [
                sys.executable, "-m", "langrobot", "worker",
                "--redis-url", conn.url, "--prefix", conn.prefix, *extra_args,
            ]  # fmt: skip
            with open(log_path, "wb") as fh:
                self.procs.append(
                    subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=fh, stderr=fh, env=env)
                )
            self.logs.append(log_path)

    def running(self) -> int:
        return sum(1 for p in self.procs if p.poll() is None)

    def tails(self, lines: int = 8) -> str:
        out = []
        for i, path in enumerate(self.logs, start=1):
            try:
                text = path.read_text(errors="replace").strip().splitlines()[-lines:]
            except OSError:
                text = []
            code = self.procs[i - 1].poll()
            out.append(f"worker {i} (exit {code}):\n  " + "\n  ".join(text or ["(no output)"]))
        return "\n".join(out)

    def stop(self) -> None:
        """SIGTERM every worker (each finishes its job at hand), kill the ones that hang."""
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + WORKER_GRACE_S
        for p in self.procs:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self._dir.cleanup()


def _model(record: JSON) -> str | None:
    planner = record.get("planner")
    return planner.get("model") if isinstance(planner, dict) else None


def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    tmp.replace(path)


def run_bench(
    conn: Connection,
    options: BenchOptions,
    *,
    on_result: Callable[[RunResult], None] | None = None,
    idle_timeout_s: float | None = None,
) -> BenchOutcome:
    """Run a whole bench through Redis on ``conn`` and write its files into ``options.out``.

    ``idle_timeout_s``: give up when no result arrives for this long while jobs remain
    (None: wait as long as some worker is alive, or forever with ``workers=0``).
    """
    suite = options.suite if isinstance(options.suite, Suite) else load_suite(options.suite)
    run = new_id()
    jobs = make_jobs(
        suite, run, seeds=options.seeds, noise_levels=options.noise_levels,
        planner=options.planner,
    )  # fmt: skip
    if options.workers > 0:  # a missing LLM configuration fails now, not in every worker
        CellRunner(llm=options.llm).planner_for(options.planner, DEFAULT_SCENE)
    out = options.out
    out.mkdir(parents=True, exist_ok=True)
    by_key: dict[str, BenchJob] = {job.key: job for job in jobs}
    expect = {task.id: task.expect for task in suite.tasks}
    meta: JSON = {
        "suite": suite.name,
        "suite_file": str(suite.path) if suite.path else None,
        "planner": options.planner.value,
        "workers": options.workers,
        "redis": "embedded" if conn.embedded else "external",
        "command": options.command,
        "langrobot_version": langrobot.__version__,
        "machine": _machine(),
        "started_at": datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S UTC"),
    }
    started = time.perf_counter()
    submit_run(conn, run, jobs, {"suite": suite.name, "total": len(jobs)})
    workers = (
        LocalWorkers(conn, options.workers, options.llm.worker_args()) if options.workers else None
    )
    progress = _Progress(len(jobs), options.progress, suite.name)
    results: dict[str, RunResult] = {}
    last_id, last_progress = "0-0", time.monotonic()
    finished = False
    try:
        if not workers:
            print(
                f"waiting for workers: langrobot worker --redis-url URL --prefix {conn.prefix}",
                file=sys.stderr,
            )
        while len(results) < len(jobs):
            coordinator_beat(conn, run)
            last_id, got = read_results(conn, run, last_id, block_ms=500)
            for res in got:
                job = by_key.get(res.key)
                if job is None or res.key in results:
                    continue
                verdict = judge(
                    expect.get(job.task_id), res.record, choice_records(job, res.record)
                )
                rr = RunResult(job, res.record, verdict, res.worker, res.seconds)
                results[res.key] = rr
                _write_json(out / f"{res.key}.json", res.record)
                progress.update(verdict.outcome)
                if on_result is not None:
                    on_result(rr)
                last_progress = time.monotonic()
            if got:
                continue
            if workers and workers.running() == 0 and not live_workers(conn):
                raise BenchError(
                    f"every worker has exited with {len(jobs) - len(results)} of {len(jobs)} "
                    f"runs left:\n{workers.tails()}"
                )
            if idle_timeout_s is not None and time.monotonic() - last_progress > idle_timeout_s:
                raise BenchError(
                    f"no result for {idle_timeout_s:.0f} s with {len(jobs) - len(results)} runs "
                    "left; are any workers running?"
                )
        finished = True
    except KeyboardInterrupt:  # Ctrl-C or SIGTERM: cancel, and report what has run
        log.warning("bench interrupted after %d of %d runs", len(results), len(jobs))
    finally:
        wall = time.perf_counter() - started
        progress.close()
        with contextlib.suppress(Exception):
            end_run(conn, run, RunStatus.DONE if finished else RunStatus.CANCELLED)
        if workers:
            workers.stop()
    meta["run"] = run
    models = sorted({str(m) for m in (_model(r.record) for r in results.values()) if m})
    meta["model"] = ", ".join(models) or None
    meta["wall_seconds"] = round(wall, 3)
    busy = sum(r.seconds for r in results.values())
    meta["worker_seconds"] = round(busy, 3)
    meta["parallelism"] = round(busy / wall, 3) if wall > 0 else None
    meta["complete"] = finished
    meta["runs_expected"] = len(jobs)
    summary = build_summary(
        results.values(), meta=meta, seeds=options.seeds, noise_levels=options.noise_levels,
        compare_thesis=is_thesis_suite(suite),
    )  # fmt: skip
    _write_json(out / SUMMARY_JSON, summary)
    plots = write_plots(summary, out)
    write_report(summary, out, plots)
    files = sorted(f"{k}.json" for k in results) + [SUMMARY_JSON, "report.md", *plots]
    return BenchOutcome(summary, out, files, complete=finished)
