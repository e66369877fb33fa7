"""Running bench jobs directly on one process's cell: plan, execute, return the record.

A :class:`CellRunner` owns one simulated cell for its lifetime and resets it to each
job's scene (cubes and seed), so a worker builds MuJoCo once and runs any number of
jobs. The planner is made per job (its scene is the job's), by a planner factory.
Nothing here touches Redis: :mod:`.queue` moves jobs and records, this runs them.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from langrobot.bt.executor import SimExecutor
from langrobot.bus.messages import bus_record
from langrobot.errors import PlanningError
from langrobot.eval.bench.asking import answer_questions
from langrobot.eval.bench.jobs import BenchError, BenchJob, PlannerKind
from langrobot.pipeline import default_executor
from langrobot.pipeline import make_planner as pipeline_planner
from langrobot.record import RunRecord
from langrobot.runtime import JSON, InstructionPlanner, PlanResult
from langrobot.world.scene import SceneSpec

if TYPE_CHECKING:
    from langrobot.planning.llm import LLMConfig

log = logging.getLogger(__name__)

ERROR_REASON = "error"
"""``execution.failure_reason`` of a run that raised (a bug, not a robot failure)."""
PlannerFactory = Callable[[PlannerKind, SceneSpec], InstructionPlanner]
"""``(kind, scene) -> planner`` for one job."""


@dataclass(frozen=True)
class LLMOptions:
    """Where a worker finds its LLM configuration (``--llm-config``, ``--llm-cache``,
    ``--llm-mode``; None: the file and environment defaults of docs/llm.md). The
    configuration itself (it may hold a key) never travels through Redis."""

    config_file: str | None = None
    cache_dir: str | None = None
    mode: str | None = None

    def load(self) -> LLMConfig:
        """The configuration; ``LLMError`` when none is usable."""
        from langrobot.planning.llm import load_config

        return load_config(self.config_file, cache_dir=self.cache_dir, mode=self.mode)

    def worker_args(self) -> list[str]:
        """The same options for a ``langrobot worker`` command line."""
        out: list[str] = []
        for flag, value in (
            ("--llm-config", self.config_file),
            ("--llm-cache", self.cache_dir),
            ("--llm-mode", self.mode),
        ):
            if value is not None:
                out += [flag, value]
        return out


def make_planner(
    kind: PlannerKind, scene: SceneSpec, llm_config: LLMConfig | None = None
) -> InstructionPlanner:
    """The planner ``--planner`` names, for a task on ``scene`` (``langrobot.pipeline``)."""
    return pipeline_planner(kind, scene, llm_config=llm_config)


def _planner_failure(kind: PlannerKind, reason: str, started: float) -> PlanResult:
    return PlanResult.refusal(reason, planner=kind.value, seconds=time.perf_counter() - started)


def error_record(job: BenchJob, message: str, *, plan: Any = None) -> JSON:
    """The record of a job whose run raised: ``failed``, ``failure_reason`` "error",
    the cell's state unknown (``scene``, ``moves``, ``final`` null)."""
    return RunRecord.unknown_outcome(
        instruction=job.text,
        plan=plan,
        message=message,
        failure_reason=ERROR_REASON,
        planner={"name": job.planner.value, "model": None},
    ).to_json()


class CellRunner:
    """One cell running bench jobs one after another (no Redis).

    Args:
        planner_factory: makes the planner of each job (default: :func:`make_planner`,
            with the LLM configuration of ``llm``, loaded at the first job that needs it).
        llm: where the LLM configuration comes from.
        recovery: allow the executor's recoveries (docs/execution.md).
    """

    def __init__(
        self,
        *,
        planner_factory: PlannerFactory | None = None,
        llm: LLMOptions | None = None,
        recovery: bool = True,
    ) -> None:
        self.planner_factory = planner_factory or self.planner_for
        self.llm = llm or LLMOptions()
        self._llm_config: LLMConfig | None = None
        self.recovery = recovery
        self._cell: Any = None
        self.runs = 0

    def planner_for(self, kind: PlannerKind, scene: SceneSpec) -> InstructionPlanner:
        """The default planner of a job: ``kind`` on ``scene``, with this runner's LLM
        configuration (``LLMError`` when the LLM is asked for and not configured)."""
        if kind is PlannerKind.RULES:
            return make_planner(kind, scene)
        if self._llm_config is None:
            self._llm_config = self.llm.load()
        return make_planner(kind, scene, self._llm_config)

    def _executor(self, scene: SceneSpec, noise_mm: float) -> SimExecutor:
        if self._cell is None:
            executor = default_executor(scene, noise_mm=noise_mm, recovery=self.recovery)
            self._cell = executor.cell
            return executor
        self._cell.reset(scene)
        return SimExecutor(scene, cell=self._cell, noise_mm=noise_mm, recovery=self.recovery)

    def run(self, job: BenchJob, *, planner: InstructionPlanner | None = None) -> JSON:
        """Plan and execute ``job`` on the cell, reset to its scene; the run record.

        ``planner`` replaces the factory's planner for this job.

        A planner that raises is recorded as a refusal with the error as its reason
        (nothing moves); an executor that raises as ``failed`` with
        ``failure_reason`` "error" and no ground truth (``moves``/``final`` null).
        """
        scene = job.scene_spec()
        executor = self._executor(scene, job.noise_mm)
        self.runs += 1
        started = time.perf_counter()
        try:
            if planner is None:
                planner = self.planner_factory(job.planner, scene)
            scene_map, history = executor.scene_map(), [dict(m) for m in job.history]
            result = planner.plan(job.text, scene_map, history)
            if job.answers and result.question is not None:
                result = answer_questions(planner, scene, result, job.answers, scene_map, history)
        except (BenchError, PlanningError) as exc:  # no such planner here, or it refused
            result = _planner_failure(job.planner, str(exc), started)
        except Exception as exc:  # a planner bug is this run's outcome, not the bench's end
            log.exception("planner raised on %s", job.key)
            reason = f"the planner failed: {type(exc).__name__}: {exc}"
            result = _planner_failure(job.planner, reason, started)
        try:
            return executor.execute(result.plan, instruction=job.text, planning=result)
        except Exception as exc:
            log.exception("executor raised on %s", job.key)
            message = f"the executor raised {type(exc).__name__}: {exc}"
            try:
                return bus_record(
                    instruction=job.text,
                    result=result,
                    plan=result.plan,
                    message=message,
                    failure_reason=ERROR_REASON,
                )
            except Exception:  # the planner's figures do not fit the record either
                return error_record(job, message, plan=result.plan)

    def close(self) -> None:
        """Release the cell (its renderer and GL context)."""
        cell, self._cell = self._cell, None
        if cell is not None:
            cell.close()

    def __enter__(self) -> CellRunner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def run_direct(
    jobs: Iterable[BenchJob], *, planner_factory: PlannerFactory | None = None
) -> Iterator[tuple[BenchJob, JSON, float]]:
    """Run ``jobs`` in this process, one cell, no Redis: ``(job, record, seconds)`` each.

    The baseline the workers are measured against (benchmarks/bench_benchmark.py),
    and the way tests run a suite with a planner of their own.
    """
    with CellRunner(planner_factory=planner_factory) as runner:
        for job in jobs:
            t0 = time.perf_counter()
            record = runner.run(job)
            yield job, record, time.perf_counter() - t0
